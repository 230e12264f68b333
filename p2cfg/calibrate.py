"""Odometry calibration: drive, ask for the tape-measure result, compute, push, record.

One *step* calibrates one value (the manual's order: DriftFactor, TicksMM and
RevCount with the gyro off, then GyroCW/GyroCCW):

========  ==========================  ==================================================
step      drives                       asks for (the prompt contains "measured")
========  ==========================  ==================================================
drift     ``distance`` mm straight     lateral offset at the end, mm, left positive
ticks     ``distance`` mm straight     distance travelled, mm
revcount  ``turns`` turns in place,    turned, degrees
          counter-clockwise
gyro      ``turns`` turns each way     turned, degrees (counter-clockwise, then clockwise)
check     one straight run or one      nothing: reports what the robot believes it did
          turn with the current values
========  ==========================  ==================================================

The new values are a *proportional update*, an engineering choice (no manual
gives a formula; see docs/calibration.md):

* TicksMM: ``old x reported / measured`` distance;
* RevCount: ``old x reported / measured`` turn, over whole turns;
* GyroCCW, GyroCW: ``old x reported / measured`` turn, per direction;
* DriftFactor: a robot whose left wheel travels ``e`` more than its right per
  counted tick drives an arc with lateral offset ``y = -e d^2 / (2 b)`` after
  ``d`` mm on a track of ``b`` mm, so ``e = -2 b y / d^2``; the left wheel's
  count scale ``1 + DriftFactor/8192`` becomes ``(1 + old/8192)(1 + s e)``
  with ``s`` the sign convention (+1 by default: a positive DriftFactor makes
  the left wheel count more; ``drift_sign=-1`` for firmware that does the
  opposite -- ARCOS 2.3 fixed this sign once, so find it by testing).

Each value is pushed as a working value through :mod:`p2cfg.flash`'s push
(range-checked as ``robot push`` checks it, verified by reading CONFIG back)
and, with an image file, written there through the ``params set`` edit.
Nothing moves unless ``allow_motion`` is given.  A Ctrl-C, a lost link, a
stall or a bumper hit sends E_STOP then STOP at once and puts the working
values back to what they were before the step; so does an exception raised by
a callback (``measure``, ``on_sip``), which then propagates unchanged.

The measurements come from one ``measure(request) -> float`` callable, called
once at the end of every measured run with a :class:`MeasurementRequest`: the
CLI's :func:`ask_person` turns it into the prompt a person answers, and
:func:`p2cfg.calibrate_robot` (the Python API) passes the caller's own.
"""

from __future__ import annotations

import contextlib
import functools
import math
import numbers
import re
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

# the domain gives the write guard the document kinds (it lies below them: p2cfg.writeguard)
from p2cfg import kinds as _kinds  # noqa: F401
from p2cfg.errors import (
    EXIT_UNREACHABLE,
    EXIT_USAGE,
    LinkError,
    P2cfgError,
    RefusedCommand,
    SettingError,
    VerificationFailed,
)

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


@dataclass
class Run:
    """One run: what the robot reported and what was measured."""

    reported: float
    measured: float | None = None
    lateral: float = 0.0  # reported lateral offset (mm, left positive), straight runs
    #: what ``measured`` is of (a key of QUANTITY_UNITS): the lateral offset for drift runs
    quantity: str = ""

    @property
    def odometry(self) -> float:
        """What the odometry says about ``quantity`` (``reported`` is the distance or turn)."""
        return self.lateral if self.quantity == "lateral offset" else self.reported

    def as_dict(self) -> dict[str, Any]:
        return {"reported": round(self.reported, 3), "measured": self.measured,
                "reported_lateral": round(self.lateral, 3)}


@dataclass
class StepResult:
    step: str
    what: str
    runs: list[Run] = field(default_factory=list)
    #: field -> (old, new)
    values: dict[str, tuple[Any, Any]] = field(default_factory=dict)
    pushed: bool = False
    image_diff: list[str] = field(default_factory=list)
    formula: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"step": self.step, "what": self.what, "runs": [r.as_dict() for r in self.runs],
                "values": {k: {"old": o, "new": n} for k, (o, n) in self.values.items()},
                "formula": self.formula, "pushed": self.pushed, "image_diff": self.image_diff}


@dataclass
class Report:
    robot: dict[str, Any]
    steps: list[StepResult] = field(default_factory=list)
    flash_values: dict[str, Any] = field(default_factory=dict)
    vendor_step: str = ""
    client_factors: dict[str, Any] = field(default_factory=dict)
    factor_notes: list[str] = field(default_factory=list)
    image: str | None = None
    image_start: list[str] = field(default_factory=list)
    simulator: bool = False
    #: how to apply a written ``.rop`` image with the vendor tool ("" for a YAML image)
    image_vendor_step: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "steps": [s.as_dict() for s in self.steps],
                "flash_values": self.flash_values, "vendor_step": self.vendor_step,
                "client_factors": self.client_factors, "factor_notes": self.factor_notes,
                "image": self.image, "image_start": self.image_start, "simulator": self.simulator,
                "image_vendor_step": self.image_vendor_step or None}


# ---------------------------------------------------------------- formulas (pure)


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


# ---------------------------------------------------------------- odometry from SIPs


class Odometry:
    """The pose a robot reports, unwrapped: XPOS/YPOS low 15 bits, THPOS 4096 per turn."""

    def __init__(self, fields: dict[str, int]) -> None:
        self._raw = (fields.get("x", 0), fields.get("y", 0), fields.get("th", 0))
        self.x = self.y = self.th = 0.0

    def update(self, fields: dict[str, int]) -> None:
        x, y, th = fields.get("x", 0), fields.get("y", 0), fields.get("th", 0)
        px, py, pth = self._raw
        self.x += (x - px + 0x4000) % 0x8000 - 0x4000
        self.y += (y - py + 0x4000) % 0x8000 - 0x4000
        self.th += ((th - pth + 2048) % 4096 - 2048) * 360.0 / 4096
        self._raw = (x, y, th)


# ---------------------------------------------------------------- the session


class Session:
    """One connected robot being calibrated (use :func:`calibrate`)."""

    def __init__(self, link: Any, info: Any, live: dict[str, Any], settings: Settings, *,
                 measure: Measure, say: Say, reconnect: Callable[[], Any],
                 on_sip: Callable[[Any], None] | None = None, ready: Say | None = None,
                 progress: Say | None = None, api: bool = False) -> None:
        self.link = link
        self.info = info
        self.live = live
        self.s = settings
        self.measure = measure
        self.say = say
        self.reconnect = reconnect
        self.on_sip = on_sip
        #: ``ready(what)`` before each drive returns when it may start (the CLI waits for Enter)
        self.ready = ready
        #: ``progress(line)`` while driving (distance and heading so far); "" when a drive ends
        self.progress = progress
        self.api = api
        self.gyro_off_sent = False
        #: the speeds the runs go at: the settings' caps, or the robot's own limit below them
        self.speed, self.turn_speed = settings.max_speed, settings.max_turn_speed

    # ------------------------------------------------------------ before anything moves

    def check_robot(self, steps: list[str], values: dict[str, Any] | None = None) -> None:
        """What needs the robot's CONFIG, checked before the first motion command.

        A speed cap above the robot's own limit does not apply: it is said, and the
        narration gives the limit.  Every step's preconditions (:meth:`precheck`) hold.
        """
        for attr, name, unit in (("max_speed", "TransVelMax", "mm/s"),
                                 ("max_turn_speed", "RotVelMax", "deg/s")):
            wanted, limit = getattr(self.s, attr), self.live.get(name)
            if isinstance(limit, int) and 0 < limit < wanted:
                option = option_name(attr.replace("_", "-"), self.api)
                self.say(f"{option}{'' if self.api else ' '}{wanted} is above the robot's {name} "
                         f"({limit} {unit}), which stays the limit: the runs go at up to "
                         f"{limit} {unit}")
                if attr == "max_speed":
                    self.speed = limit
                else:
                    self.turn_speed = limit
        for step in dict.fromkeys(steps):
            self.precheck(step, values)

    def precheck(self, step: str, values: dict[str, Any] | None = None) -> None:
        """Refuse ``step`` when the robot's values (``values``: those about to be pushed, over
        the working ones) leave nothing to calibrate; at connect, before anything moves."""
        have = {**self.live, **(values or {})}

        def positive(name: str, why: str) -> None:
            value = have.get(name)
            if not isinstance(value, int):
                raise RefusedCommand(f"{step}: the robot does not report {name}; nothing to calibrate")
            if value <= 0:
                raise RefusedCommand(f"{step}: the working {name} is {value}{why}")

        if step == "ticks":
            positive("TicksMM", " (the firmware default): enter the FLASH value first (robot show)")
        elif step == "revcount":
            positive("RevCount", ": nothing to scale")
        elif step == "drift":
            if not isinstance(have.get("DriftFactor"), int):
                raise RefusedCommand("drift: the robot does not report DriftFactor; nothing to calibrate")
            self.track()
        elif step == "gyro":
            if not self.has_gyro:
                raise RefusedCommand(
                    f"gyro: this robot has no firmware gyro (GyroType {self.live.get('GyroType')}); "
                    "GyroCW/GyroCCW are used only with GyroType 2, 3 or 4")
            positive("GyroCCW", ": nothing to scale")
            positive("GyroCW", ": nothing to scale")

    # ------------------------------------------------------------ pushing

    def push(self, wanted: dict[str, Any], why: str) -> None:
        """Set working values with the push machinery; VerificationFailed unless all read back."""
        from p2cfg.flash import plan_push, run_push

        wanted = {k: v for k, v in wanted.items() if self.live.get(k) != v}
        if not wanted:
            return
        plan = plan_push(wanted, self.live)
        # recorded before anything is sent: interrupted on the way (Ctrl-C while the command
        # goes out), a restore still sends the old value back for what may have reached the robot
        self.live.update({step.name: step.wanted for step in plan.to_send})
        report = run_push(self.link, plan, readback_timeout=2.0)
        self._quiet()
        for step in report.steps:
            if step.readback is not None:
                self.live[step.name] = step.readback
        if report.error:
            raise VerificationFailed(f"{why}: {report.error}")
        if any(s.status == "refused" for s in report.steps):
            self._reverify(report.steps)
        bad = [f"{s.name} ({s.status}{': ' + s.note if s.note else ''})"
               for s in report.steps if s.status not in ("changed", "unchanged")]
        if bad:
            raise VerificationFailed(f"{why}: not verified: {', '.join(bad)}")

    def _quiet(self, gap: float = 0.6, most: float = 4.0) -> None:
        """Let CONFIG replies still on the way arrive (until none for ``gap`` s).

        A push re-asks for CONFIG while a slow line (9600 baud, shared with the SIPs)
        still carries the first reply; left queued, the extra replies would delay the
        SIPs a run follows and answer the next push's read-back.
        """
        from p2cfg.protocol import ConfigReply

        end = self.link.clock() + most
        last = self.link.clock()
        while self.link.clock() < min(end, last + gap):
            for event in self.link.events(min(gap, end - self.link.clock())):
                if isinstance(event, ConfigReply):
                    last = self.link.clock()
                    break
                if self.link.clock() >= last + gap:
                    return
            else:
                return

    def _reverify(self, steps: list[Any]) -> None:
        """Read CONFIG once more after the replies still on the way have arrived.

        On a slow line the SIP stream delays CONFIG replies past the push's re-asks,
        so a read-back may be an answer to an earlier request.
        """
        from p2cfg.flash import read_config

        config = read_config(self.link, 2.0)
        self._quiet()
        for step in steps:
            if step.status == "refused" and config.get(step.name) == step.wanted:
                step.status, step.readback, step.note = "changed", step.wanted, ""
                self.live[step.name] = step.wanted

    # ------------------------------------------------------------ driving

    def _sips(self, seconds: float, what: str) -> Iterator[Any]:
        from p2cfg.protocol import SipReceived

        for event in self.link.events(seconds):
            if isinstance(event, SipReceived):
                sip = event.sip
                if self.on_sip is not None:
                    self.on_sip(sip)
                self._check(sip.fields)
                yield sip
        raise MotionStopped(f"{what} did not finish within {seconds:.0f} s",
                            hint="check that nothing blocks the robot and that its motors are on")

    def _check(self, fields: dict[str, int]) -> None:
        bits = fields.get("stall_bumpers", 0)
        flags = fields.get("flags", 0)
        if bits & STALL_MASK:
            wheels = [w for w, b in (("left", 0x0001), ("right", 0x0100)) if bits & b]
            raise MotionStopped(f"the {' and '.join(wheels)} wheel stalled (STALL bits {bits:#06x})",
                                hint="clear the path and check the wheels; then run the step again")
        if bits & BUMPER_MASK:
            raise MotionStopped(f"a bumper was hit (BUMPERS bits {bits:#06x})",
                                hint="clear the path (the run needs the room it said); then run again")
        if flags & ESTOP_FLAG:
            raise MotionStopped("the robot reports an emergency stop",
                                hint="release the e-stop; then run the step again")

    def _settle(self) -> Odometry:
        """Motors on, odometry zeroed (SETO): two SIPs at rest at 0,0,0 are the origin of a run."""
        self.link.send(ENABLE, 1)
        self.link.send(SETO)
        seen = 0
        try:
            for sip in self._sips(3.0, "switching the motors on"):
                f = sip.fields
                zeroed = (f.get("x", 0), f.get("y", 0), f.get("th", 0)) == (0, 0, 0)
                ready = not sip.moving and f.get("flags", 0) & MOTORS_FLAG and zeroed
                seen = seen + 1 if ready else 0
                if seen >= 2:
                    return Odometry(sip.fields)
        except MotionStopped as exc:
            if "did not finish" not in str(exc):
                raise
        raise MotionStopped("the robot did not come to rest with its motors on and its odometry "
                            "zeroed (ENABLE, SETO)",
                            hint="check the motors button and the e-stop; then run the step again")

    def _motion(self, command: int, arg: int, odo: Odometry, seconds: float, what: str) -> None:
        """Send one motion command and follow it until the robot is at rest again."""
        self.link.send(command, arg)
        try:
            self._follow(odo, seconds, what)
        finally:
            if self.progress is not None:
                with contextlib.suppress(Exception):  # a closed stderr must not hide why it ended
                    self.progress("")

    def _follow(self, odo: Odometry, seconds: float, what: str) -> None:
        moved = False
        start = self.link.clock()
        for sip in self._sips(seconds, what):
            odo.update(sip.fields)
            if self.progress is not None:
                self.progress(f"{what}: {math.hypot(odo.x, odo.y):.0f} mm, "
                              f"heading {odo.th:+.0f} degrees so far")
            if not sip.fields.get("flags", 0) & MOTORS_FLAG:
                raise MotionStopped("the motors are off (the motors button?)",
                                    hint="switch the motors on; then run the step again")
            moved = moved or sip.moving
            if moved and not sip.moving:
                return
            if not moved and self.link.clock() - start > START_WITHIN:
                raise MotionStopped(f"{what}: the robot did not start moving")

    def straight(self, mm: int) -> Run:
        if self.ready is not None:
            self.ready(f"drive {mm} mm straight ahead")
        odo = self._settle()
        seconds = abs(mm) / max(self.speed, 1) * 2 + 10
        self._motion(MOVE, mm, odo, seconds, f"the {mm} mm run")
        return Run(reported=math.hypot(odo.x, odo.y), lateral=odo.y)

    def turn(self, degrees: int) -> Run:
        if self.ready is not None:
            way = "counter-clockwise" if degrees > 0 else "clockwise"
            self.ready(f"turn {abs(degrees)} degrees {way} in place")
        odo = self._settle()
        left = degrees
        while left:
            chunk = max(-CHUNK_DEG, min(CHUNK_DEG, left))
            seconds = abs(chunk) / max(self.turn_speed, 1) * 3 + 8
            self._motion(DHEAD, chunk, odo, seconds, f"the {degrees} degree turn")
            left -= chunk
        return Run(reported=abs(odo.th))

    # ------------------------------------------------------------ safety

    def halt(self) -> None:
        """E_STOP, then STOP, at once (best effort: each is tried whatever the other did)."""
        for command in (E_STOP, STOP):
            try:
                self.link.send(command)
            except Exception:  # noqa: BLE001 - the other stop command is tried all the same
                continue

    def abort(self, snapshot: dict[str, Any], exc: BaseException) -> str:
        """Stop, restore the working values of ``snapshot``; what happened, for the message."""
        if isinstance(exc, LinkError):
            return self._recover(snapshot)
        self.halt()
        try:
            self._restore(snapshot)
        except Exception as err:  # noqa: BLE001 - said, and the original error goes on
            return f"stopped (E_STOP, STOP), but the working values could not be restored: {err}"
        return "stopped (E_STOP, STOP) and restored the working values from before the step"

    def _restore(self, snapshot: dict[str, Any]) -> None:
        self.push(snapshot, "restoring the working values")
        if self.gyro_off_sent:
            self.link.send(GYRO, 1)
            self.gyro_off_sent = False

    def _recover(self, snapshot: dict[str, Any]) -> str:
        """The link is gone: connect again to stop the robot and restore its values."""
        try:
            self.link.close()
        except Exception:  # noqa: BLE001 - the old link is dead anyway
            pass
        try:
            self.link, self.info, self.live = self.reconnect()
            self.halt()
            self._restore(snapshot)
        except (P2cfgError, OSError) as err:
            return (f"could not reconnect to stop the robot and restore its values ({err}); its "
                    "watchdog stops it once no client command arrives, and a reset restores "
                    "the FLASH values")
        return "reconnected, stopped the robot (E_STOP, STOP) and restored the working values"

    # ------------------------------------------------------------ steps

    def run_step(self, step: str) -> StepResult:
        snapshot = {k: self.live[k] for k in RESTORE_FIELDS if k in self.live}
        try:
            self._prepare(step)
            result = getattr(self, f"_step_{step}")()
            self._finish(step, snapshot)
            return result
        except BaseException as exc:  # also a callback's own error (measure, on_sip; SystemExit)
            with ctrl_c_held():  # a second Ctrl-C must not cut the stop, the restore or the news
                what = self.abort(snapshot, exc)
                replacement = self._stopped(step, exc, what)
            if replacement is not None:
                raise replacement from exc
            raise

    def _stopped(self, step: str, exc: BaseException, what: str) -> P2cfgError | None:
        """Say what the abort did (or put it in ``exc``'s message); an error to raise instead."""
        named = "" if str(exc).startswith(f"{step}: ") else f"{step}: "
        if isinstance(exc, KeyboardInterrupt):
            self._say_safely(f"interrupted{f' ({exc})' if str(exc) else ''}: {what}")
        elif isinstance(exc, P2cfgError):
            exc.args = (f"{named}{exc}; {what}",)
        elif isinstance(exc, OSError):
            return SettingError(f"{named}{exc}; {what}")
        else:
            self._say_safely(f"{step}: {type(exc).__name__} from a callback: {what}")
            if hasattr(exc, "add_note"):  # Python 3.11+
                exc.add_note(f"p2cfg calibrate {step}: {what}")
        return None

    def _say_safely(self, text: str) -> None:
        """Narrate on the way out of a fault: a failing ``say`` (a closed stderr) changes nothing."""
        with contextlib.suppress(Exception):
            self.say(text)

    def _prepare(self, step: str) -> None:
        caps: dict[str, Any] = {}
        trans, rot = self.live.get("TransVelMax"), self.live.get("RotVelMax")
        if isinstance(trans, int) and trans > self.s.max_speed:
            caps["TransVelMax"] = self.s.max_speed
        if isinstance(rot, int) and rot > self.s.max_turn_speed:
            caps["RotVelMax"] = self.s.max_turn_speed
        self.push(caps, "capping the speed for the run")
        if self.has_gyro and step == "gyro":
            self.link.send(GYRO, 1)
        elif self.has_gyro and step != "check":  # the manual: the gyro off for the others
            self.link.send(GYRO, 0)
            self.gyro_off_sent = True

    def _finish(self, step: str, snapshot: dict[str, Any]) -> None:
        self.link.send(STOP)
        keep: dict[str, Any] = {k: snapshot[k] for k in ("TransVelMax", "RotVelMax") if k in snapshot}
        self.push(keep, "restoring the speed limits")
        if self.gyro_off_sent:
            self.link.send(GYRO, 1)
            self.gyro_off_sent = False

    @property
    def has_gyro(self) -> bool:
        return self.live.get("GyroType") in FIRMWARE_GYROS

    def measured(self, step: str, run: Run, n: int, runs: int, commanded: int, prompt: str,
                 what: str) -> float:
        """Ask ``measure`` about ``run`` (run ``n`` of ``runs``); the checked number."""
        run.quantity = what
        request = MeasurementRequest(
            step=step, quantity=what, unit=QUANTITY_UNITS[what], run=n, runs=runs,
            reported=run.odometry,
            commanded=commanded, direction=_direction(what, commanded), prompt=prompt)
        number = checked_measurement(self.measure(request), request)
        # a clockwise turn may be given signed (clockwise negative) or as its size
        return abs(number) if what == "turn" and commanded < 0 else number

    def _runs(self, step: str, drive: Callable[[], Run], commanded: int, prompt: str, what: str,
              unit: str) -> list[Run]:
        runs = []
        for n in range(self.s.runs):
            label = f" (run {n + 1} of {self.s.runs})" if self.s.runs > 1 else ""
            run = drive()
            self.say(f"the robot reports {run.reported:.1f} {unit}{label}")
            run.measured = self.measured(step, run, n + 1, self.s.runs, commanded, prompt, what)
            self._plausible(run, f"run {n + 1} of {self.s.runs}: " if self.s.runs > 1 else "")
            runs.append(run)
            if n + 1 < self.s.runs:
                self.say("mark where the robot is now: the next run starts there")
        return runs

    def _field(self, name: str) -> int:
        value = self.live.get(name)
        if not isinstance(value, int):
            raise RefusedCommand(f"the robot does not report {name}; nothing to calibrate")
        return value

    def _plan_value(self, name: str, new: int) -> None:
        """Range-check ``name = new`` as a push would (RefusedCommand before anything is sent)."""
        from p2cfg.flash import plan_push

        plan_push({name: new}, self.live)

    def _apply(self, result: StepResult, new: dict[str, int]) -> StepResult:
        for name, value in new.items():
            self._plan_value(name, value)
            result.values[name] = (self.live.get(name), value)
        self.push(new, f"pushing {', '.join(f'{k} {v}' for k, v in new.items())}")
        result.pushed = True
        if self.s.image:
            result.image_diff = write_image_values(self.s.image, new)
        return result

    def _scaled(self, old: int, runs: list[Run], what: str) -> int:
        """The proportional update from the runs' averages (refused when far off)."""
        reported, measured = _mean([r.reported for r in runs]), _mean([r.measured or 0.0 for r in runs])
        # each run was checked as it was measured (_plausible); the average is checked too
        self._check_ratio(reported, measured, what)
        return proportional(old, reported, measured)

    def _plausible(self, run: Run, label: str) -> None:
        """Refuse one run's measurement out of the bounds the step's average must keep."""
        measured = run.measured or 0.0
        if run.quantity == "lateral offset":
            self._check_drift(measured, run.reported, label)
        else:
            self._check_ratio(run.reported, measured, run.quantity, label)

    def _check_ratio(self, reported: float, measured: float, what: str, label: str = "") -> None:
        if measured <= 0 or not (1 / MAX_RATIO <= reported / measured <= MAX_RATIO):
            raise SettingError(
                f"{label}measured {measured:g} is too far from the {reported:.1f} the robot reports "
                f"for the {what} (more than a factor {MAX_RATIO:g}); nothing changed",
                hint="measure again; calibration corrects errors of a few percent")

    def _check_drift(self, lateral: float, distance: float, label: str = "") -> None:
        excess = 2.0 * self.track() * abs(lateral) / max(distance, 1.0) ** 2
        if abs(lateral) > distance / 4 or excess > MAX_WHEEL_DIFFERENCE:
            raise SettingError(
                f"{label}measured lateral offset {lateral:g} mm over {distance:.0f} mm is far too "
                f"large for a drift correction (a wheel difference of {excess:.0%}, more than "
                f"{MAX_WHEEL_DIFFERENCE:.0%}); nothing changed",
                hint="measure again (mm, left positive); calibration corrects errors of a few percent")

    def _step_ticks(self) -> StepResult:
        self.precheck("ticks")
        old = self._field("TicksMM")
        self.say(f"ticks: drives {self.s.distance} mm straight ahead at up to {self.speed} mm/s; "
                 f"needs {self.s.distance + 500} mm of clear floor in front")
        runs = self._runs("ticks", lambda: self.straight(self.s.distance), self.s.distance,
                          "distance travelled, in mm, measured: ", "distance", "mm")
        result = StepResult("ticks", f"{self.s.distance} mm straight", runs,
                            formula="TicksMM x reported / measured distance")
        return self._apply(result, {"TicksMM": self._scaled(old, runs, "distance")})

    def _step_drift(self) -> StepResult:
        self.precheck("drift")
        old = self._field("DriftFactor")
        track = self.track()
        self.say(f"drift: drives {self.s.distance} mm straight ahead; needs {self.s.distance + 500} mm "
                 "in front and 500 mm either side; mark the start line and the heading")
        runs = self._runs("drift", lambda: self.straight(self.s.distance), self.s.distance,
                          "lateral offset at the end, in mm, left positive, measured: ",
                          "lateral offset", "mm")
        lateral = _mean([r.measured or 0.0 for r in runs])
        distance = _mean([r.reported for r in runs])
        self._check_drift(lateral, distance)
        new = drift_update(old, lateral, distance, track, self.s.drift_sign)
        if abs(new) > DRIFT_LIMIT:
            raise SettingError(
                f"drift: the new DriftFactor {new} is beyond -{DRIFT_LIMIT}..{DRIFT_LIMIT} (a left-wheel "
                f"scale 1 + DriftFactor/8192 of {1 - DRIFT_LIMIT / DRIFT_UNIT:g}..{1 + DRIFT_LIMIT / DRIFT_UNIT:g}); "
                "nothing changed", hint="measure again; check --drift-sign and the wheels")
        result = StepResult("drift", f"{self.s.distance} mm straight", runs,
                            formula=f"drift from the arc: e = -2 b y / d^2, b = {track:.1f} mm; "
                                    f"sign {self.s.drift_sign:+d}")
        return self._apply(result, {"DriftFactor": new})

    def _step_revcount(self) -> StepResult:
        self.precheck("revcount")
        old = self._field("RevCount")
        degrees = 360 * self.s.turns
        self.say(f"revcount: turns {self.s.turns} time(s) in place, counter-clockwise, at up to "
                 f"{self.turn_speed} deg/s; needs a circle of the robot's diameter plus 300 mm")
        runs = self._runs("revcount", lambda: self.turn(degrees), degrees,
                          "turned, in degrees, measured: ", "turn", "degrees")
        result = StepResult("revcount", f"{self.s.turns} turn(s) counter-clockwise", runs,
                            formula="RevCount x reported / measured turn")
        return self._apply(result, {"RevCount": self._scaled(old, runs, "turn")})

    def _step_gyro(self) -> StepResult:
        self.precheck("gyro")
        degrees = 360 * self.s.turns
        self.say(f"gyro: turns {self.s.turns} time(s) counter-clockwise, then clockwise, with the gyro on")
        result = StepResult("gyro", f"{self.s.turns} turn(s) each way", formula=(
            "GyroCCW/GyroCW x reported / measured turn, per direction"))
        new = {}
        for name, sign, way in (("GyroCCW", 1, "counter-clockwise"), ("GyroCW", -1, "clockwise")):
            old = self._field(name)
            self.say(f"gyro: {way}")
            size = " (its size; a minus sign is allowed)" if sign < 0 else ""
            runs = self._runs("gyro", functools.partial(self.turn, sign * degrees), sign * degrees,
                              f"turned {way}, in degrees{size}, measured: ", "turn", "degrees")
            result.runs += runs
            new[name] = self._scaled(old, runs, "turn")
        return self._apply(result, new)

    def _step_check(self) -> StepResult:
        if self.s.check_turn:
            degrees = 360 * self.s.turns
            self.say(f"check: turns {self.s.turns} time(s) counter-clockwise with the current values")
            run = self.turn(degrees)
            self.say(f"the robot reports {run.reported:.1f} degrees")
            if self.s.measure_check:
                run.measured = self.measured("check", run, 1, 1, degrees,
                                             "turned, in degrees, measured: ", "turn")
            return StepResult("check", f"{self.s.turns} turn(s) counter-clockwise", [run])
        self.say(f"check: drives {self.s.distance} mm straight with the current values")
        run = self.straight(self.s.distance)
        self.say(f"the robot reports {run.reported:.1f} mm, lateral {run.lateral:.1f} mm")
        if self.s.measure_check:
            run.measured = self.measured("check", run, 1, 1, self.s.distance,
                                         "distance travelled, in mm, measured: ", "distance")
        return StepResult("check", f"{self.s.distance} mm straight", [run])

    def track(self) -> float:
        if self.s.track is not None:
            return float(self.s.track)
        factors = client_factors(self.info)
        diff = factors.get("DiffConvFactor")
        if not isinstance(diff, (int, float)) or diff <= 0:
            raise SettingError("no wheel track for the drift formula: the robot's parameter file "
                               "has no DiffConvFactor", hint="give --track MM")
        return 2.0 / float(diff)


@contextlib.contextmanager
def ctrl_c_held() -> Iterator[None]:
    """Hold Ctrl-C (SIGINT), SIGTERM and SIGHUP off while the robot is being stopped and restored.

    It is used only while an error (or the first Ctrl-C) is on its way out, which
    then goes on: a Ctrl-C pressed meanwhile has nothing more to stop.  A SIGTERM or
    SIGHUP meanwhile is delivered once the hold ends (to the handler it had).  Only
    the main thread receives signals; elsewhere this does nothing.
    """
    import os
    import signal
    import threading

    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held: list[int] = []

    def defer(number: int, _frame: Any) -> None:
        held.append(number)

    numbers: list[int] = [getattr(signal, n) for n in ("SIGTERM", "SIGHUP") if hasattr(signal, n)]
    previous: dict[int, Any] = {signal.SIGINT: signal.signal(signal.SIGINT, signal.SIG_IGN)}
    previous.update({number: signal.signal(number, defer) for number in numbers})
    try:
        yield
    finally:
        for number, handler in previous.items():
            signal.signal(number, handler)
        for pending in dict.fromkeys(held):
            os.kill(os.getpid(), pending)


def _direction(quantity: str, commanded: int) -> str:
    if quantity != "turn":
        return "forward"
    return "counter-clockwise" if commanded > 0 else "clockwise"


# ---------------------------------------------------------------- files and factors


def write_image_values(path: str, values: dict[str, int]) -> list[str]:
    """Write ``values`` into an image with the ``params set`` edit; the one-line diffs."""
    from p2cfg.editing import set_values

    result = set_values(path, [f"{k}={v}" for k, v in values.items()])
    from p2cfg.text import unset_or

    return [f"{path}: {where} {unset_or(old)} -> {new}"
            for where, old, new in result.changes if old != new]


def image_values(path: str) -> dict[str, int]:
    """The calibration values an image holds; refuses one that cannot be written back."""
    import os

    from p2cfg.fileio import WriteRefused, check_writable
    from p2cfg.flash import read_image

    if not os.path.lexists(path):
        raise MotionSettingError(f"{path}: no such calibration image; nothing was driven",
                                 hint="pull one first: p2cfg robot pull FILE")
    try:
        check_writable(path)  # a link, a non-regular or a read-only file: refused before driving
    except WriteRefused as exc:
        if "--force" in exc.hint:  # calibrate has no --force: each new value is written there
            exc.hint = "make it writable (chmod u+w): calibrate writes each new value into it"
        raise
    image = read_image(path)
    return {k: v for k, v in image.values.items() if k in CAL_FIELDS and isinstance(v, int)}


def check_image_robot(path: str, info: Any) -> None:
    """Refuse an image of another robot (subclass, or name and serial, differ), as ``robot push``."""
    from p2cfg.flash import read_image
    from p2cfg.kinds.flash_image import image_identity
    from p2cfg.writeguard import check_owner, robot_identity

    check_owner(robot_identity(info), image_identity(read_image(path)), what=f"the image {path}",
                done="nothing was sent and nothing moved",
                hint="calibrate with an image pulled from this robot (p2cfg robot pull FILE)")


def rop_vendor_step(path: str, port: str | None) -> str:
    """The vendor step for a ``.rop`` image (the one the ``.rop`` commands print); "" otherwise."""
    from p2cfg.flash import vendor_step
    from p2cfg.flash.rop import is_rop, read_valid

    if not is_rop(path):
        return ""
    return vendor_step(path, port=port, have=len(read_valid(path).values))


def client_factors(info: Any) -> dict[str, Any]:
    """DistConvFactor, AngleConvFactor, DiffConvFactor of the robot's parameter file ({} if none)."""
    from p2cfg.params.lookup import lookup

    ident = info.identity
    try:
        found = lookup(ident.robot_class, ident.subclass, ident.name)
    except P2cfgError:
        return {}
    out = {}
    for section in found.effective.values():
        if isinstance(section, dict):
            for key in ("DistConvFactor", "AngleConvFactor", "DiffConvFactor"):
                value = section.get(key)
                if isinstance(value, (int, float)) and not isinstance(value, bool):
                    out[key] = value  # numbers only: the file may be hostile
    return out


def factor_notes(factors: dict[str, Any], results: list[StepResult]) -> list[str]:
    """What the client-side factors mean for the new values."""
    notes = []
    dist = factors.get("DistConvFactor")
    changed = {name for r in results for name in r.values}
    if isinstance(dist, (int, float)) and dist != 1:
        notes.append(f"this robot's parameter file scales positions (DistConvFactor {dist:g}): ARIA "
                     "converts the robot's distance units with it, so after a TicksMM change run "
                     "calibrate check with ARIA's conversion and scale DistConvFactor if distances "
                     "no longer agree")
    elif isinstance(dist, (int, float)):
        notes.append("DistConvFactor 1 and the robot reports millimetres: nothing to change on "
                     "the client side for TicksMM")
    if "RevCount" in changed and factors.get("DiffConvFactor"):
        notes.append(f"DiffConvFactor {factors['DiffConvFactor']:g} (2 / wheel track, mm) turns wheel "
                     "speeds into a turn rate on the client; if RevCount moved a lot, the true track "
                     "differs from the file's: check ARIA's reported turn rate against a measured one")
    return notes


def calibrate(url: str, steps: list[str], settings: Settings, *, ask: Ask | None = None,
              measure: Measure | None = None, say: Say,
              baud_rates: list[int] | None = None, timeout: float = 5.0,
              trace: Callable[[str], None] | None = None,
              on_sip: Callable[[Any], None] | None = None,
              ready: Say | None = None, progress: Say | None = None,
              api: bool = False) -> Report:
    """Connect to the robot at ``url`` and run ``steps`` in order; the report.

    The measurements come from ``measure(request)`` (a number), or from a person:
    ``ask(prompt)`` returns the line typed ("" at end of input); one of the two.
    ``say(text)`` narrates (stderr in the CLI); ``ready(what)``, if given, is called
    before each drive and returns when it may start; ``progress(line)`` gets the
    distance and heading so far while driving ("" when a drive ends).  ``api``:
    refusals name the Python API's arguments (``distance=``) instead of the CLI's
    options (``--distance``).

    When a step fails after others finished, the exception (a P2cfgError, Ctrl-C or
    a callback's own) carries the report of the finished steps, whose values stay
    pushed and written, as ``partial_report`` (its message names them too).
    """
    from p2cfg.flash.push import with_config
    from p2cfg.link import Link
    from p2cfg.text import unset_or

    if (ask is None) == (measure is None):
        raise SettingError("calibrate takes one of ask= (a person) or measure= (a callable)")
    check_request(steps, settings, api=api)
    if measure is None and ask is not None:
        measure = ask_person(ask)
    assert measure is not None

    def connect() -> tuple[Any, Any, dict[str, Any]]:
        link = Link(url, baud_rates=baud_rates, timeout=timeout, trace=trace)
        try:
            # a late CONFIG goes into the RobotInfo too: its serial and firmware come from it
            info, config = with_config(link, link.connect(), min(timeout, 2.0))
        except BaseException:
            link.close()
            raise
        return link, info, dict(config.values)

    start_values = image_values(settings.image) if settings.image else {}
    link, info, live = connect()
    session = Session(link, info, live, settings, measure=measure, say=say, reconnect=connect,
                      on_sip=on_sip, ready=ready, progress=progress, api=api)
    try:
        if settings.image:  # review #9: before its values are pushed or anything moves
            check_image_robot(settings.image, info)
        session.check_robot(steps, start_values)
        report = Report(robot=info.as_dict(), image=settings.image)
        if start_values:
            differ = {k: v for k, v in start_values.items() if live.get(k) != v}
            report.image_start = [f"{k} {unset_or(live.get(k))} -> {v}" for k, v in differ.items()]
            session.push(differ, f"pushing the values of {settings.image}")
        try:
            for step in steps:
                report.steps.append(session.run_step(step))
        except BaseException as exc:
            if report.steps:
                _summarise(report, session)
                _attach_partial(exc, report)
            raise
        return _summarise(report, session)
    finally:
        session.link.close()


def _summarise(report: Report, session: Session) -> Report:
    """Fill in the summary of the steps that finished: new values, vendor step, factors."""
    from p2cfg.flash import cf_tool

    info = session.info
    sim, _ = info.simulator
    report.simulator = sim
    report.flash_values = {k: n for r in report.steps for k, (_, n) in r.values.items()}
    report.vendor_step = cf_tool(info.identity.subclass, info.firmware, simulator=sim)
    if report.flash_values and report.image:
        report.image_vendor_step = rop_vendor_step(report.image, info.port)
    report.client_factors = client_factors(info)
    report.factor_notes = factor_notes(report.client_factors, report.steps)
    return report


def _attach_partial(exc: BaseException, report: Report) -> None:
    """Give ``exc`` the report of the steps that finished before it (and name them)."""
    done = "; ".join(
        f"{r.step} ({', '.join(f'{k} {o} -> {n}' for k, (o, n) in r.values.items()) or 'no change'}"
        f"{', written to ' + report.image if r.image_diff and report.image else ''})"
        for r in report.steps)
    exc.partial_report = report  # type: ignore[attr-defined]
    if isinstance(exc, P2cfgError) and exc.args:
        exc.args = (f"{exc.args[0]}; finished before it, and kept: {done}",)
    elif hasattr(exc, "add_note"):  # Python 3.11+
        exc.add_note(f"p2cfg calibrate finished before it, and kept: {done}")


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
