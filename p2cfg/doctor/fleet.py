"""``p2cfg fleet doctor``: the doctor's checks on every robot of a fleet file, concurrently.

Each robot runs on its own link and thread through the fleet runner
(:func:`p2cfg.fleet.run.run_all`: a silent robot never holds up the others,
Ctrl-C closes every link); its FLASH image (when the file exists) and its
parameter directory come from the fleet file.  A robot's state is the worst
verdict of its checks (``ok``, ``warn``, ``fail``), or the fleet's own states
(``unreachable``, ``different``, ``simulator``, ``invalid``, ``interrupted``).
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

from p2cfg.doctor.model import FAIL, OK, WARN, Report
from p2cfg.fleet.model import FleetLike, FleetRobot, as_fleet
from p2cfg.fleet.ops import (
    DIFFERENT,
    INTERRUPTED,
    INVALID,
    ROBOT_FAILURES,
    SIMULATOR,
    UNREACHABLE,
    FleetResult,
    RobotResult,
    Settings,
    identity_state,
)
from p2cfg.fleet.run import StopClock, run_all

OK_STATES = (OK, WARN)
#: robots checked at once by default: the watch is waiting, not working
DOCTOR_JOBS = 64


def _warm() -> None:
    """Import what every robot's thread needs once, here, before the threads start: otherwise
    they queue on the import lock behind the first one and start hundreds of ms late."""
    import serial  # noqa: F401
    import serial.urlhandler.protocol_socket  # noqa: F401

    import p2cfg.doctor.collect  # noqa: F401
    import p2cfg.flash.push  # noqa: F401
    import p2cfg.link  # noqa: F401
    import p2cfg.params.lookup  # noqa: F401
    import p2cfg.sim  # noqa: F401


@dataclass
class DoctorResult(RobotResult):
    report: Report | None = None

    def as_dict(self) -> dict[str, Any]:
        out = super().as_dict()
        out["doctor"] = self.report.as_dict() if self.report is not None else None
        return out


@dataclass
class DoctorFleetResult(FleetResult[DoctorResult]):
    @property
    def ok_states(self) -> tuple[str, ...]:
        return OK_STATES


def _work(settings: Settings, seconds: float | None) -> Any:
    from p2cfg.doctor import examine
    from p2cfg.errors import Interrupted, P2cfgError, PortURLError

    def work(robot: FleetRobot, clock: StopClock) -> DoctorResult:
        res = DoctorResult(robot)
        image = str(robot.image) if robot.image is not None and robot.image.is_file() else None
        params = str(robot.params) if robot.params is not None else None
        try:
            with _doctor_session(robot, settings, clock) as (link, info, stale):
                res.info = info
                res.report = examine(link, info, seconds=seconds, image=image, params_dir=params,
                                     stale=stale)
        except ROBOT_FAILURES as exc:  # as the other fleet commands: the robot's state
            res.state = (INTERRUPTED if isinstance(exc, Interrupted) else
                         INVALID if isinstance(exc, PortURLError) else UNREACHABLE)
            res.error, res.hint = str(exc), exc.hint
            return res
        except P2cfgError as exc:  # an image that does not read: this robot's failure
            res.state, res.error, res.hint = FAIL, str(exc), exc.hint
            return res
        state, res.problems = identity_state(robot, res.info)
        res.state = state if state in (DIFFERENT, SIMULATOR) else res.report.worst
        return res

    return work


@contextlib.contextmanager
def _doctor_session(robot: FleetRobot, settings: Settings,
                    clock: StopClock) -> Iterator[tuple[Any, Any, str]]:
    """A connected link to ``robot`` as ``p2cfg doctor`` opens one (a stale session is
    closed, waited for and retried: :func:`p2cfg.doctor.collect.open_link`), its RobotInfo
    with CONFIG (its serial, for :func:`identity_state`) and the stale retry's first error."""
    from p2cfg.doctor.collect import open_link
    from p2cfg.errors import LinkTimeout
    from p2cfg.flash.push import with_config
    from p2cfg.fleet.model import check_blank

    check_blank(robot.url)
    timeout = settings.timeout_for(robot)
    link, info, stale = open_link(robot.url, baud_rates=settings.baud_rates_for(robot),
                                  timeout=timeout, clock=clock)
    with link:
        try:
            info, _config = with_config(link, info, min(timeout, 2.0))
        except LinkTimeout:  # old firmware: its CONFIG checks say not reported
            pass
        yield link, info, stale


def fleet_doctor(fleet: FleetLike, settings: Settings | None = None, *,
                 seconds: float | None = None) -> DoctorFleetResult:
    """Run the doctor on every robot of ``fleet`` at once; one result per robot, in order."""
    import time

    from p2cfg.doctor import _check_seconds
    from p2cfg.errors import SettingError

    seconds = _check_seconds(seconds)  # a usage error before any robot, not a "fail" per robot
    if settings is None:
        settings = Settings(jobs=DOCTOR_JOBS)
    elif not isinstance(settings, Settings):
        raise SettingError(f"settings must be a p2cfg.fleet.Settings (or None), not {settings!r:.60}")
    fleet_obj = as_fleet(fleet)
    _warm()
    start = time.monotonic()
    outcomes, interrupted = run_all(fleet_obj.robots, _work(settings, seconds),
                                    jobs=settings.jobs, progress=settings.progress)
    robots = []
    for robot, out in zip(fleet_obj.robots, outcomes, strict=True):
        res = out.result if out.result is not None else DoctorResult(robot)
        res.seconds = out.seconds
        robots.append(res)
    return DoctorFleetResult("doctor", str(fleet_obj.path), robots, interrupted,
                             time.monotonic() - start)


def table_rows(result: DoctorFleetResult) -> list[list[str]]:
    """The summary table: one row per robot, one column per check."""
    from p2cfg.doctor.model import CHECKS
    from p2cfg.text import safe

    short = {OK: "ok", WARN: "warn", FAIL: "FAIL", "not reported": "-"}
    rows = [["robot", "state", *CHECKS]]
    for res in result.robots:
        verdicts = ({c.name: short.get(c.verdict, c.verdict) for c in res.report.checks}
                    if res.report is not None else {})
        rows.append([safe(res.robot.name), res.state, *(verdicts.get(n, "") for n in CHECKS)])
    return rows


def notes(res: DoctorResult) -> list[str]:
    """What a robot that is not ok shows under the table."""
    from p2cfg.text import safe

    out = [f"  {safe(p)}" for p in res.problems]
    if res.report is not None:
        out += [f"  {c.name}: {c.verdict}: {safe(c.summary)}" for c in res.report.checks
                if c.verdict in (WARN, FAIL)]
    if res.error:
        out.append(f"  {safe(res.error)}")
        if res.hint:
            out.append(f"  hint: {safe(res.hint)}")
    return out
