"""Calibration in the Python API: :func:`p2cfg.calibrate_robot` and its report.

:func:`calibrate_robot` runs the session ``p2cfg calibrate`` runs
(:func:`p2cfg.calibrate.calibrate`), with the measurements from the caller's
``measure``, and translates the session's :class:`~p2cfg.calibrate.Report` into the
frozen :class:`CalibrationReport` (steps, runs, the values to keep) documented in
docs/api.md.  The names are exported from :mod:`p2cfg`, lazily.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from p2cfg import argcheck
from p2cfg.calibrate.report import Report, Run
from p2cfg.calibrate.run import calibrate
from p2cfg.calibrate.settings import QUANTITY_UNITS, Settings
from p2cfg.errors import SettingError
from p2cfg.identity import Identity, identity_of

if TYPE_CHECKING:
    from p2cfg.calibrate.measure import MeasurementRequest

__all__ = ["CalibrationReport", "CalibrationRun", "CalibrationStep", "calibrate_robot"]

PathLike = str | os.PathLike[str]
TraceFn = Callable[[str], None]


@dataclass(frozen=True)
class CalibrationRun:
    """One run of a calibration step: what the robot's odometry said, and what was measured."""

    #: what was measured: ``distance``, ``lateral offset`` (drift runs) or ``turn``
    quantity: str
    #: ``mm`` or ``degrees``
    unit: str
    #: what the robot's odometry says about ``quantity`` (the request's ``reported``)
    reported: float
    #: what ``measure`` returned for the run
    measured: float
    #: the lateral offset the odometry reports at the end of a straight run (mm, left positive)
    reported_lateral: float

    def as_dict(self) -> dict[str, Any]:
        return {"quantity": self.quantity, "unit": self.unit, "reported": round(self.reported, 3),
                "measured": self.measured, "reported_lateral": round(self.reported_lateral, 3)}


@dataclass(frozen=True)
class CalibrationStep:
    """One step of a calibration (drift, ticks, revcount, gyro or check) and what it changed."""

    step: str
    #: what the robot did, e.g. ``2000 mm straight``
    what: str
    runs: tuple[CalibrationRun, ...]
    #: the working values set, verified by read-back: field -> (old, new); empty for check
    values: dict[str, tuple[int, int]]
    #: how the new values were computed (empty for check)
    formula: str
    #: the one-line diffs written to ``image``
    image_diff: tuple[str, ...]

    def as_dict(self) -> dict[str, Any]:
        return {"step": self.step, "what": self.what, "runs": [r.as_dict() for r in self.runs],
                "values": {k: {"old": o, "new": n} for k, (o, n) in self.values.items()},
                "formula": self.formula, "pushed": bool(self.values),
                "image_diff": list(self.image_diff)}


@dataclass(frozen=True)
class CalibrationReport:
    """The outcome of :func:`calibrate_robot`: the steps in order and the values to keep."""

    identity: Identity
    steps: tuple[CalibrationStep, ...]
    #: the new FLASH values (the last one of each field calibrated): working values until
    #: entered with ``vendor_step``
    flash_values: dict[str, int]
    #: how to make them permanent (the vendor tool; p2cfg never writes a controller's FLASH)
    vendor_step: str
    #: the FLASH image the values were written to, if any
    image: str | None
    #: the image's values that differed from the robot's and were pushed first (``TicksMM 128 -> 124``)
    image_start: tuple[str, ...]
    #: for a ``.rop`` image: the vendor step that applies it ("" otherwise)
    image_vendor_step: str
    #: DistConvFactor, AngleConvFactor, DiffConvFactor of the robot's parameter file
    client_factors: dict[str, float]
    #: what those factors mean for the new values
    factor_notes: tuple[str, ...]
    #: whether the robot is a simulator (the values then go into ``sim://MODEL?flash=IMAGE``)
    simulator: bool

    def as_dict(self) -> dict[str, Any]:
        """JSON-ready, by the names of ``p2cfg calibrate -o json``'s document (without ``ok``):
        ``robot`` is the identity's fields, and each run names its ``quantity`` and ``unit``
        too (a drift run's ``reported`` is then the lateral offset, where the CLI gives the
        distance)."""
        import dataclasses

        return {"robot": dataclasses.asdict(self.identity),
                "steps": [s.as_dict() for s in self.steps],
                "flash_values": dict(self.flash_values), "vendor_step": self.vendor_step,
                "client_factors": dict(self.client_factors),
                "factor_notes": list(self.factor_notes), "image": self.image,
                "image_start": list(self.image_start), "simulator": self.simulator,
                "image_vendor_step": self.image_vendor_step or None}


def calibrate_robot(
    url: str,
    steps: str | Sequence[str],
    *,
    measure: Callable[[MeasurementRequest], float],
    allow_motion: bool = False,
    distance: int = 3000,
    turns: int = 1,
    runs: int = 1,
    check_turn: bool = False,
    max_speed: int = 250,
    max_turn_speed: int = 40,
    image: PathLike | None = None,
    track: float | None = None,
    drift_sign: int = 1,
    timeout: float = 5.0,
    baud: int | Sequence[int] | None = None,
    say: TraceFn | None = None,
    trace: TraceFn | None = None,
) -> CalibrationReport:
    """Calibrate odometry as ``p2cfg calibrate`` does, with the measurements from ``measure``.

    Connects to ``url``, runs ``steps`` (``drift``, ``ticks``, ``revcount``, ``gyro``,
    ``check``; one name or several, in order) in one connection and closes it.  At the
    end of every run, with the robot at rest, ``measure(request)`` gets a
    :class:`~p2cfg.MeasurementRequest` (the step, the run, the quantity, its unit and what
    the odometry reports) and returns the measured number; check runs are measured too.
    Each new value is range-checked, pushed as a working value and verified by reading
    CONFIG back, and written to ``image`` (whose values are pushed first) when given.

    Nothing moves unless ``allow_motion`` is ``True`` (``False``:
    :class:`~p2cfg.errors.RefusedCommand`; any other value: a ``SettingError``; both
    before anything connects).  ``distance``, ``turns``, ``runs``, ``max_speed``,
    ``max_turn_speed`` and ``track`` out of range (0, negative, NaN, infinity) are a
    ``SettingError`` (exit code 2) before anything connects; a speed above the robot's
    TransVelMax or RotVelMax is said (``say``), and the robot's limit applies.  A stall, a bumper hit, a lost link, Ctrl-C or an exception
    raised by ``measure`` sends E_STOP then STOP at once and restores the working values
    from before the step; ``measure``'s exception and KeyboardInterrupt then propagate
    unchanged, everything else as a :class:`~p2cfg.errors.P2cfgError` saying what was done.
    ``distance`` (mm), ``turns``, ``runs``, ``check_turn`` (check turns instead of driving),
    ``max_speed``, ``max_turn_speed``, ``track`` and ``drift_sign`` are the CLI's options;
    ``say`` gets the narration the CLI prints to stderr, ``trace`` one line per packet.
    When a step fails after others finished, the exception's ``partial_report`` is the
    :class:`CalibrationReport` of those (their values stay pushed and written).
    """
    if not callable(measure):
        raise SettingError(f"measure must be a callable taking a MeasurementRequest, not {measure!r}")
    names = [steps] if isinstance(steps, str) else list(steps)
    settings = Settings.checked(
        names, api=True, distance=distance, turns=turns, runs=runs, max_speed=max_speed,
        max_turn_speed=max_turn_speed, drift_sign=drift_sign, track=track,
        image=os.fspath(image) if image is not None else None, allow_motion=allow_motion,
        check_turn=check_turn, measure_check=True,
    )
    try:
        report = calibrate(url, names, settings, measure=measure, say=say or _quiet,
                           baud_rates=argcheck.baud_rates(baud), timeout=timeout, trace=trace, api=True)
    except BaseException as exc:
        partial = getattr(exc, "partial_report", None)
        if partial is not None:
            exc.partial_report = _calibration_report(partial)  # type: ignore[attr-defined]
        raise
    return _calibration_report(report)


def _quiet(_text: str) -> None:
    pass


def _calibration_report(report: Report) -> CalibrationReport:
    """The session's :class:`~p2cfg.calibrate.Report` as the API's frozen :class:`CalibrationReport`."""

    def run_result(run: Run) -> CalibrationRun:
        assert run.measured is not None  # the API measures every run (measure_check)
        return CalibrationRun(run.quantity, QUANTITY_UNITS[run.quantity], run.odometry,
                              run.measured, run.lateral)

    identity = identity_of(report.robot)
    steps = tuple(
        CalibrationStep(
            step=s.step, what=s.what,
            runs=tuple(run_result(run) for run in s.runs),
            values=dict(s.values), formula=s.formula, image_diff=tuple(s.image_diff),
        )
        for s in report.steps
    )
    return CalibrationReport(
        identity=identity, steps=steps, flash_values=dict(report.flash_values),
        vendor_step=report.vendor_step, image=report.image, image_start=tuple(report.image_start),
        image_vendor_step=report.image_vendor_step, client_factors=dict(report.client_factors),
        factor_notes=tuple(report.factor_notes), simulator=report.simulator,
    )
