"""Measurements and formulas: what a run asks to be measured (:class:`MeasurementRequest`),
how a typed or returned number is read, and the proportional and drift updates (pure)."""

from __future__ import annotations

import math
import numbers
import re
from collections.abc import Callable
from dataclasses import dataclass

from p2cfg.calibrate.settings import DRIFT_UNIT, QUANTITY_UNITS, Ask, Say
from p2cfg.errors import SettingError


@dataclass(frozen=True)
class MeasurementRequest:
    """What a calibration run asks to be measured, once the robot is at rest after it.

    ``measure(request)`` returns the measured number in ``unit``.  A run starts where
    the one before it ended (the first where the robot stood when the call began).
    """

    #: the step: drift, ticks, revcount, gyro or check
    step: str
    #: ``distance`` (mm from the start to the end), ``lateral offset`` (mm the end lies
    #: left of the start line, left positive) or ``turn`` (degrees turned, positive)
    quantity: str
    #: ``mm`` or ``degrees``
    unit: str
    #: which run of the step this is (1-based; the gyro step counts each direction apart)
    run: int
    #: how many runs the step makes (in this direction)
    runs: int
    #: what the robot's odometry says about the same quantity
    reported: float
    #: what the robot was told to do: mm straight, or degrees (counter-clockwise positive)
    commanded: int
    #: ``forward``, ``counter-clockwise`` or ``clockwise``
    direction: str
    #: the question the CLI puts to a person with a tape measure
    prompt: str


Measure = Callable[[MeasurementRequest], float]


def proportional(old: int, reported: float, measured: float) -> int:
    """``old x reported / measured``, rounded (TicksMM, RevCount, GyroCW/GyroCCW)."""
    return round(old * reported / measured)


def drift_update(old: int, lateral: float, distance: float, track: float, sign: int = 1) -> int:
    """The DriftFactor that straightens a run ``distance`` mm long that ended ``lateral`` mm left."""
    excess = -2.0 * track * lateral / (distance * distance)
    return round(DRIFT_UNIT * ((1.0 + old / DRIFT_UNIT) * (1.0 + sign * excess) - 1.0))


#: how a unit may be typed after the number (every other word after it is refused)
UNIT_SPELLINGS = {"mm": ("mm",), "degrees": ("degrees", "degree", "deg", "\u00b0")}
_MEASUREMENT = re.compile(r"([+-]?[0-9.,]*[0-9.](?:e[+-]?[0-9]+)?)\s*(.*)")
#: a comma that can only be a thousands separator: 2,043 or 12,345.5 (not 6,1, 0,500, 1,5)
_THOUSANDS = re.compile(r"[+-]?[1-9][0-9]{0,2}(?:,[0-9]{3})+(?:\.[0-9]*)?")


def parse_measurement(text: str, what: str) -> float:
    """A number typed by a person, of ``what`` (a key of :data:`QUANTITY_UNITS`).

    ``2,043`` is read as 2043 (a comma is only ever a thousands separator); a
    decimal comma (``6,1``) and a unit other than the quantity's (``2059 deg`` for
    a distance) are refused, with how to write it.
    """
    typed = text.strip()
    unit = QUANTITY_UNITS.get(what, "")
    example = {"lateral offset": "-12.5", "turn": "361"}.get(what, "2043")
    match = _MEASUREMENT.fullmatch(typed.lower())
    if match is None:
        raise SettingError(f"{what}: {typed[:40]!r} is not a number",
                           hint=f"type the {what} in {unit}, the number only, e.g. {example}")
    number, rest = match.groups()
    if rest and rest not in UNIT_SPELLINGS.get(unit, ()):
        raise SettingError(f"{what}: {typed[:40]!r}: the {what} is measured in {unit}, "
                           f"not {rest[:20]!r}",
                           hint=f"type the {what} in {unit}, the number only, e.g. {example}")
    if "," in number:
        if not _THOUSANDS.fullmatch(number):
            how = (f"write {number.replace(',', '.')} with a decimal point"
                   if number.count(",") == 1 and "." not in number
                   else "it cannot be read: write the number without commas, decimals with a point")
            raise SettingError(f"{what}: {typed[:40]!r} has a decimal comma (or a misplaced "
                               f"thousands separator); {how}",
                               hint="a comma is read only as a thousands separator (2,043 is "
                                    "2043); decimals take a point: 6.1")
        number = number.replace(",", "")
    try:
        value = float(number)
    except ValueError:
        raise SettingError(f"{what}: {typed[:40]!r} is not a number",
                           hint=f"type the {what} in {unit}, the number only, e.g. {example}") from None
    if not math.isfinite(value):
        raise SettingError(f"{what}: {value} is not a measurement")
    return value


def ask_person(ask: Ask, *, tries: int = 1, say: Say | None = None) -> Measure:
    """``measure`` for a person: ``ask(prompt)`` returns the line typed ("" at end of input).

    An empty or blank line is no measurement; up to ``tries`` answers are read for one
    run (a terminal: a typo asks again, said through ``say``); a pipe gives one try.
    """

    def measure(request: MeasurementRequest) -> float:
        what = request.quantity
        for attempt in range(1, tries + 1):
            text = ask(request.prompt)
            try:
                if text is None or text == "":
                    raise SettingError(f"no {what} measured (standard input ended)",
                                       hint="type the measurement and Enter, or pipe one number "
                                            "per line")
                if not text.strip():
                    raise SettingError(f"no {what} measured (an empty line)",
                                       hint=f"type the {what} in {request.unit} and Enter")
                return parse_measurement(text, what)
            except SettingError as exc:
                if text is None or text == "" or attempt == tries:
                    raise
                if say is not None:
                    say(f"{exc}; {exc.hint} (try {attempt + 1} of {tries})")
        raise AssertionError("unreachable")  # pragma: no cover

    return measure


def checked_measurement(value: object, request: MeasurementRequest) -> float:
    """A number ``measure`` returned, as a float (a bool, text, NaN or infinity is refused)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise SettingError(f"{request.step}: measure returned {type(value).__name__} "
                           f"{str(value)[:40]!r} for the {request.quantity}, not a number",
                           hint=f"return the measured {request.quantity} in {request.unit}")
    try:
        number = float(value)
    except (OverflowError, ValueError, TypeError):
        number = math.inf  # 10**400, a huge Fraction: no float holds it
    if not math.isfinite(number):
        shown = str(value) if len(str(value)) <= 40 else f"{str(value)[:20]}... ({len(str(value))} digits)"
        raise SettingError(f"{request.step}: {shown} is not a measurement of the {request.quantity}",
                           hint=f"return the measured {request.quantity} in {request.unit}")
    return number


def _mean(values: list[float]) -> float:
    return sum(values) / len(values)
