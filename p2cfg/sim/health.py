"""Health faults of a simulated robot: the SIP, CONFIG and IOpac fields ``p2cfg doctor`` reads.

Each option is a ``sim://`` query option (``sim://p3dx-sh?battery=10.4&estop=1``) and a
``p2cfg sim`` option of the same name (``--battery 10.4 --estop``; ``_`` becomes ``-``).
A robot without any of them is healthy.  Fields, bits and scaling follow
``diagnostics.md`` (P3 manual, ARIA ``ArRobot``, ARCOS README):

=================  ===========================================================================
option             what the robot sends
=================  ===========================================================================
``battery=VOLTS``  BATTERYX10 = volts x 10; BATTERY = the same on a 12 V scale (halved on
                   24 V robots, the PowerBots); below the working ShutdownVoltage (on the
                   12 V scale) FAULTFLAGS bit 3.  Healthy: 13.0 V (26.0 V on 24 V robots)
``estop=1``        FLAGS bits 5 and 6 (the e-stop button); ENABLE 1 is refused (motors off)
``stall=WHEEL``    STALL AND BUMPERS bit 0 (``left``), bit 8 (``right``) or both (``both``)
``bumpers=HEX``    these bits of STALL AND BUMPERS held, as sent (bits 1-7 rear, 9-15 front)
``invert_bumps=1`` the FLASH InvertBumps is wrong for the bumpers: every bumper bit of the SIP
                   reads triggered at rest; the IOpac's raw bits still read idle
``sonar_dead=N,..`` those sonar discs never fire (no readings)
``sonar_stuck=N``  that disc always reports the same range
``open_space=1``   nothing within range: every disc reads 5000 mm (AMRISim without a map);
                   by default each disc sees a wall of its own, a few mm of noise on it
``gyro_fault=1``   FAULTFLAGS bit 4; no gyro packets, and a firmware gyro stays off
``temperature=C``  TEMPERATURE (s8); above the working HighTemperatureShutdown FLAGS bit 11
                   and FAULTFLAGS bit 1.  Default -127 (no sensor, as AMRISim sends)
``encoder_dead=W`` the ENCODERpac count of that wheel (``left``, ``right``) never changes
``faultflags=HEX`` these FAULTFLAGS bits, held
``big_packets=0``  the CONFIG packet is cut before 128 bytes (older firmware); the default,
                   the whole CONFIG, has a count of 128 or more, as ARCOS 2.x sends
``stale_close=1``  after a client left without CLOSE (and at start) the robot answers no
                   SYNC until it has received CLOSE and :data:`STALE_CLOSE_WAIT` has passed,
                   or until the next link (a TCP reconnect): the first reconnect fails
=================  ===========================================================================

Where the sources disagree, the reading used:

* Bumper and stall order: ARIA (``ArRobot.h``, ``isFrontBumperTriggered``) and ROS p2os: bit 0
  left stall, bit 8 right stall, bits 9-15 the front bumpers, 1-7 the rear; the IOpac's
  FRONTBUMPS byte goes with bits 9-15.  (ArModes' help says 1-7 front; a lab bridge calls the
  high byte's stall left.)
* E-stop: ArModes names bits 5-6 STOP, ARIA tests bit 5: both are set, so either reading sees it.
* BATTERY on 24 V robots: normalised to a 12 V scale (ARIA ``getBatteryVoltage``), by integer
  halving of BATTERYX10; which subclasses are 24 V is not in CONFIG (BattConv is FLASH-only):
  the PowerBots here.  ShutdownVoltage is compared on the same 12 V scale.
* No temperature sensor: AMRISim sends -127 (kept, so the SIP matches an AMRISim capture byte
  for byte); ARIA reports -128 when the field is absent.  Both mean "not reported".
* The IOpac's raw bumper bytes use the SIP's bit positions (1-7), bit 0 reading 1; the manual
  gives the byte order, not the bit positions.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass, field

from p2cfg.errors import SettingError

#: option name -> (value help, description); drives the URL options and ``p2cfg sim``
OPTIONS: dict[str, tuple[str, str]] = {
    "battery": ("VOLTS", "battery voltage (BATTERYX10; BATTERY on a 12 V scale; FAULTFLAGS bit 3 "
                         "below ShutdownVoltage)"),
    "estop": ("", "e-stop pressed: FLAGS bits 5-6, ENABLE refused"),
    "stall": ("WHEEL", "stall bit of this wheel (left, right or both) held in STALL AND BUMPERS"),
    "bumpers": ("HEX", "STALL AND BUMPERS bumper bits held, as sent (e.g. 1000)"),
    "invert_bumps": ("", "InvertBumps wrong: every SIP bumper bit reads triggered"),
    "sonar_dead": ("N[,N...]", "these sonar discs never fire"),
    "sonar_stuck": ("N", "this sonar disc always reports the same range"),
    "open_space": ("", "every sonar disc reads its maximum range (5000 mm)"),
    "gyro_fault": ("", "gyro fault: FAULTFLAGS bit 4, no gyro packets"),
    "temperature": ("C", "TEMPERATURE; above HighTemperatureShutdown FLAGS bit 11 and FAULTFLAGS bit 1"),
    "encoder_dead": ("WHEEL", "this wheel's (left or right) ENCODERpac count never changes"),
    "faultflags": ("HEX", "FAULTFLAGS bits held"),
    "big_packets": ("1|0", "0: CONFIG cut below 128 bytes (default 1: the whole CONFIG, 128+)"),
    "stale_close": ("", "refuses the first reconnect after a client left without CLOSE"),
}
#: the options that are on/off (``estop=1``; ``--estop`` for ``p2cfg sim``)
FLAGS_OPTIONS = frozenset(name for name, (meta, _) in OPTIONS.items() if not meta)

#: FLAGS bits 5-6: the e-stop button is pressed
ESTOP_BUTTON = 0x60
#: FLAGS bit 11: high temperature
FLAGS_HOT = 0x0800
#: FAULTFLAGS bits: 1 high temperature, 3 low-battery shutdown, 4 gyro fault
FAULT_HOT = 0x0002
FAULT_LOW_BATTERY = 0x0008
FAULT_GYRO = 0x0010
#: STALL AND BUMPERS: the stall bit of each wheel, and every bumper bit
WHEEL_STALL = {"left": 0x0001, "right": 0x0100}
BUMPER_BITS = 0xFEFE
#: healthy battery on a 12 V scale (0.1 V)
HEALTHY_BATTERY = 130
#: TEMPERATURE when there is no sensor (AMRISim's -127; ARIA reads -128 as absent)
NO_TEMPERATURE = -127
SONAR_MAX = 5000
#: seconds after a CLOSE before a stale robot answers syncs again (its close loop)
STALE_CLOSE_WAIT = 0.5
#: subclasses whose battery system is 24 V (BattConv 1): the PowerBots
_24V_PREFIX = "powerbot"


def battery_system(subclass: str) -> int:
    """12 or 24: the battery system of a robot subclass (BattConv 0 or 1)."""
    return 24 if subclass.lower().startswith(_24V_PREFIX) else 12


@dataclass
class Health:
    """The health faults of one robot (all off: a healthy robot)."""

    battery: float | None = None
    estop: bool = False
    stall: int = 0
    bumpers: int | None = None
    invert_bumps: bool = False
    sonar_dead: frozenset[int] = field(default_factory=frozenset)
    sonar_stuck: int | None = None
    open_space: bool = False
    gyro_fault: bool = False
    temperature: int | None = None
    encoder_dead: frozenset[str] = field(default_factory=frozenset)
    faultflags: int = 0
    big_packets: bool = True
    stale_close: bool = False

    def describe(self) -> str:
        """The options that differ from a healthy robot, as ``name=value`` items."""
        healthy = Health()
        parts = []
        for name in OPTIONS:
            value = getattr(self, name)
            if value == getattr(healthy, name):
                continue
            if isinstance(value, bool):
                value = int(value)
            elif isinstance(value, frozenset):
                value = ",".join(str(v) for v in sorted(value))
            elif name in ("bumpers", "faultflags") and isinstance(value, int):
                value = f"{value:04X}"
            elif name == "stall":
                value = {1: "left", 0x100: "right"}.get(value, "both")
            parts.append(f"{name}={value}")
        return " ".join(parts)

    # ------------------------------------------------------------ SIP fields

    def battery_fields(self, subclass: str) -> tuple[int, int]:
        """(BATTERY, BATTERYX10): BATTERY on a 12 V scale (x10 halved on 24 V systems)."""
        system = battery_system(subclass)
        scale = system // 12
        x10 = HEALTHY_BATTERY * scale if self.battery is None else round(self.battery * 10)
        return x10 // scale, x10

    def check_model(self, subclass: str, sonar_num: int) -> None:
        """SettingError when an option does not fit this model."""
        if self.battery is not None:
            top = 25.5 * battery_system(subclass) / 12
            if self.battery > top:
                raise SettingError(
                    f"sim option battery={self.battery:g}: a {battery_system(subclass)} V robot "
                    f"({subclass}) reports at most {top:g} V (BATTERY is one byte, 0.1 V, "
                    "on a 12 V scale)", hint=f"give 0..{top:g}")
        stuck = () if self.sonar_stuck is None else ((self.sonar_stuck, "sonar_stuck"),)
        for disc, name in (*((d, "sonar_dead") for d in sorted(self.sonar_dead)), *stuck):
            if disc >= sonar_num:
                raise SettingError(
                    f"sim option {name}: disc {disc} does not exist on a {subclass} "
                    f"({sonar_num} discs: 0..{sonar_num - 1})" if sonar_num else
                    f"sim option {name}: a {subclass} has no sonar",
                    hint="sonar discs are numbered from 0")


def _truth(name: str, value: str) -> bool:
    text = value.strip().lower()
    if text in ("1", "true", "yes", "on", ""):
        return True
    if text in ("0", "false", "no", "off"):
        return False
    raise SettingError(f"sim option {name}={value!r}: use 1 or 0", hint=f"e.g. {name}=1")


def _hex(name: str, value: str, mask: int) -> int:
    try:
        bits = int(value.strip(), 16)
        if not 0 <= bits <= 0xFFFF:
            raise ValueError
    except ValueError:
        raise SettingError(f"sim option {name}={value!r}: expected 16 bits in hexadecimal "
                           "(0000..FFFF)", hint=f"e.g. {name}=1000") from None
    if bits & ~mask:
        raise SettingError(
            f"sim option {name}={value!r}: bits {bits & ~mask:04X} are not bumper bits "
            "(bits 0 and 8 are the wheel stalls: use stall=left|right)", hint=f"e.g. {name}=1000")
    return bits


def _number(name: str, value: str, lo: float, hi: float, example: str) -> float:
    try:
        number = float(value)
        if not (math.isfinite(number) and lo <= number <= hi):
            raise ValueError
    except ValueError:
        raise SettingError(f"sim option {name}={value!r}: expected a number {lo:g}..{hi:g}",
                           hint=f"e.g. {name}={example}") from None
    return number


def _discs(name: str, value: str) -> frozenset[int]:
    try:
        discs = frozenset(int(part) for part in value.split(",") if part.strip())
        if not discs or any(not 0 <= d <= 255 for d in discs):
            raise ValueError
    except ValueError:
        raise SettingError(f"sim option {name}={value!r}: expected sonar disc numbers "
                           "(0..255, comma-separated)", hint=f"e.g. {name}=3,7") from None
    return discs


def _wheels(name: str, value: str, *, both: bool) -> frozenset[str]:
    text = value.strip().lower()
    wheels = frozenset(("left", "right")) if both and text == "both" else frozenset((text,))
    if not wheels <= {"left", "right"}:
        choices = "left, right or both" if both else "left or right"
        raise SettingError(f"sim option {name}={value!r}: use {choices}", hint=f"e.g. {name}=left")
    return wheels


def parse_health(options: Iterable[tuple[str, str]], into: Health | None = None) -> Health:
    """Health from ``(name, value)`` pairs (names as in :data:`OPTIONS`).  SettingError on junk."""
    health = into if into is not None else Health()
    for name, value in options:
        if name not in OPTIONS:
            raise SettingError(f"unknown sim option {name!r}; health options: {', '.join(OPTIONS)}")
        if name in FLAGS_OPTIONS or name == "big_packets":
            setattr(health, name, _truth(name, value))
        elif name == "battery":
            health.battery = _number(name, value, 0.0, 51.0, "12.6")
        elif name == "temperature":
            health.temperature = int(round(_number(name, value, -127, 127, "45")))
        elif name == "stall":
            health.stall = sum(WHEEL_STALL[w] for w in _wheels(name, value, both=True))
        elif name == "encoder_dead":
            health.encoder_dead = _wheels(name, value, both=False)
        elif name == "bumpers":
            health.bumpers = _hex(name, value, BUMPER_BITS)
        elif name == "faultflags":
            health.faultflags = _hex(name, value, 0xFFFF)
        elif name == "sonar_dead":
            health.sonar_dead = _discs(name, value)
        elif name == "sonar_stuck":
            (health.sonar_stuck,) = _discs(name, value) if "," not in value else (None,)
            if health.sonar_stuck is None:
                raise SettingError(f"sim option sonar_stuck={value!r}: one disc number",
                                   hint="e.g. sonar_stuck=4")
    return health


def healthy_range(disc: int, reading: int) -> int:
    """The range (mm) a healthy disc reports at its ``reading``-th firing: a wall of its own
    (600..3999 mm) and a few millimetres of noise, so no disc is stuck or at maximum range."""
    base = 600 + (disc * 1237) % 3400
    return base + (reading * 37 + disc * 11) % 9 - 4
