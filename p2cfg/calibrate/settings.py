"""What a calibration may be asked to do: the steps, the limits, the settings, and the one
check that refuses a request before anything connects (:func:`check_request`)."""

from __future__ import annotations

import math
import numbers
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from p2cfg.errors import EXIT_UNREACHABLE, EXIT_USAGE, P2cfgError, RefusedCommand, SettingError

STEPS = ("ticks", "drift", "revcount", "gyro", "check")
#: the order the manual gives (the gyro last, only where there is one)
ORDER = ("drift", "ticks", "revcount", "gyro")
#: FLASH fields the steps calibrate
CAL_FIELDS = ("TicksMM", "DriftFactor", "RevCount", "GyroCW", "GyroCCW")
#: working values a step may change and restores on a fault
RESTORE_FIELDS = (*CAL_FIELDS, "TransVelMax", "RotVelMax")
DRIFT_UNIT = 8192.0
#: GyroType values whose firmware integrates the gyro (README-ARCOS: 2, 3, 4)
FIRMWARE_GYROS = (2, 3, 4)
#: SIP FLAGS: motors enabled (bit 0), e-stop (bit 5)
MOTORS_FLAG, ESTOP_FLAG = 0x01, 0x20
#: SIP STALL/BUMPERS: the wheel stall bits (low byte bit 0 left, high byte bit 0 right)
STALL_MASK = 0x0101
BUMPER_MASK = 0xFEFE
#: largest straight run: MOVE takes a signed 16-bit argument
MAX_DISTANCE = 32767
#: the ranges check_request allows (before anything connects): name -> (low, high, unit)
RANGES: dict[str, tuple[float, float, str]] = {
    "distance": (100, MAX_DISTANCE, " mm"), "turns": (1, 10, ""), "runs": (1, 20, ""),
    "max-speed": (1, 32767, " mm/s"), "max-turn-speed": (1, 32767, " deg/s"),
    # 2 / DiffConvFactor of ARIA's parameter files spans 182..625 mm
    "track": (100, 2000, " mm"),
}
#: a measurement further than this factor from what the robot reports is refused
MAX_RATIO = 1.5
#: a drift run implying a wheel difference above this (10 %) is refused
MAX_WHEEL_DIFFERENCE = 0.1
#: the DriftFactors calibrate sets: a left-wheel scale 1 + DriftFactor/8192 of 0.75..1.25
#: (ARCOS takes -32768..32767, where the left wheel's scale can reach 0 or go negative)
DRIFT_LIMIT = 2048
CHUNK_DEG = 90
#: seconds a run may take to show motion in the SIPs
START_WITHIN = 5.0
# command numbers (p2cfg.protocol.Command)
PULSE, ENABLE, SETO, MOVE, DHEAD, STOP, E_STOP, GYRO = 0, 4, 7, 8, 13, 29, 55, 58

Ask = Callable[[str], str]
Say = Callable[[str], None]

#: what a measurement is of, and its unit
QUANTITY_UNITS = {"distance": "mm", "lateral offset": "mm", "turn": "degrees"}


class MotionStopped(P2cfgError):
    """The robot stopped a calibration run by itself (stall, bumper, e-stop, motors off)."""

    exit_code = EXIT_UNREACHABLE


class MotionSettingError(SettingError):
    """A motion setting (distance, turns, speed, track, ...) that cannot be used: a usage
    error, raised before anything connects or moves."""

    exit_code = EXIT_USAGE


@dataclass
class Settings:
    distance: int = 3000
    turns: int = 1
    runs: int = 1
    max_speed: int = 250  # mm/s
    max_turn_speed: int = 40  # deg/s
    drift_sign: int = 1
    #: wheel track (mm) for the drift formula; None: 2 / DiffConvFactor of the robot's file
    track: float | None = None
    image: str | None = None
    allow_motion: bool = False
    #: the check step turns (``turns`` turns) instead of driving ``distance``
    check_turn: bool = False
    #: measure the check step's run too (the API; the CLI's check only reports)
    measure_check: bool = False

    @classmethod
    def checked(cls, steps: list[str], *, api: bool = False, **values: Any) -> Settings:
        """The settings, refused (:func:`check_request`) before anything connects or moves."""
        settings = cls(**values)
        check_request(steps, settings, api=api)
        return settings


def option_name(name: str, api: bool) -> str:
    """How the user gave setting ``name``: ``--max-speed`` (the CLI) or ``max_speed=`` (the API)."""
    return f"{name.replace('-', '_')}=" if api else f"--{name}"


def check_request(steps: list[str], settings: Settings, *, api: bool = False) -> None:
    """Refuse what cannot run before anything connects (``api``: name the API's arguments).

    The one check of the motion settings, for the CLI and the API: a value out of
    :data:`RANGES` (0, negative, NaN, infinity, not a number) is a
    :class:`MotionSettingError` (exit code 2) naming the option, the value and the range.
    """

    def option(name: str, value: object) -> str:
        shown = repr(value) if api else _typed(value)
        if len(shown) > 40:  # 10**400
            shown = f"{shown[:20]}... ({len(shown)} characters)"
        return f"{option_name(name, True)}{shown}" if api else f"--{name} {shown}"

    unknown = [str(s) for s in steps if s not in STEPS]
    if unknown or not steps:
        raise MotionSettingError(f"unknown calibration step(s): {', '.join(unknown) or '(none)'}; "
                                 f"steps: {', '.join(STEPS)}")
    if not isinstance(settings.allow_motion, bool):
        raise MotionSettingError(f"allow_motion={settings.allow_motion!r}: give True to let the "
                                 "robot drive, or False", hint="only True lets anything move")
    if settings.allow_motion is not True:
        if api:
            raise RefusedCommand("calibration drives the robot: nothing moves without "
                                 "allow_motion=True", hint="clear the room the step needs and have "
                                 "someone watch, then pass allow_motion=True")
        raise RefusedCommand("calibration drives the robot: nothing moves without --allow-motion",
                             hint="clear the room the step needs, then add --allow-motion")
    for name, (low, high, unit) in RANGES.items():
        value = getattr(settings, name.replace("-", "_"))
        whole = name != "track"
        if name == "track" and value is None:
            continue
        number = not isinstance(value, bool) and isinstance(value, int if whole else numbers.Real)
        if not number or not _finite(value) or not low <= value <= high:
            kind = "a whole number " if whole and isinstance(value, float) else ""
            raise MotionSettingError(f"{option(name, value)}: give {kind}{low:g}..{high:g}{unit}",
                                     hint="nothing was sent to the robot")
    for flag in ("check_turn", "measure_check"):
        if not isinstance(getattr(settings, flag), bool):
            raise MotionSettingError(f"{flag}={getattr(settings, flag)!r}: give True or False",
                                     hint="nothing was sent to the robot")
    if settings.image is not None and (not isinstance(settings.image, str) or not settings.image):
        raise MotionSettingError(f"{option('image', settings.image) if api else '--image'}: "
                                 "give the path of a FLASH image (YAML or .rop)",
                                 hint="nothing was sent to the robot")
    if settings.drift_sign not in (1, -1) or isinstance(settings.drift_sign, bool):
        raise MotionSettingError(f"{option('drift-sign', settings.drift_sign) if api else '--drift-sign'}: "
                                 "give +1 or -1")


def _finite(value: Any) -> bool:
    """Whether a real number is finite; one too large for a float (10**400) is not."""
    try:
        return math.isfinite(value)
    except (OverflowError, ValueError, TypeError):
        return False


def _typed(value: object) -> str:
    """A CLI option's number as typed: 1e+09, 2000.0001 (never rounded onto a bound)."""
    if isinstance(value, float) and math.isfinite(value) and float(f"{value:g}") != value:
        return repr(value)
    return f"{value:g}" if isinstance(value, float) else str(value)
