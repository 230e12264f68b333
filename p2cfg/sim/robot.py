"""The simulated P2OS/AROS/ARCOS controller: a sans-I/O model with time passed in.

:class:`SimRobot` runs the robot side of the protocol on the same core as the
client (:class:`p2cfg.protocol.Connection` in ``Role.ROBOT``).  It does no I/O
and reads no clock: transports (the ``sim://`` handler, the TCP and pty
servers) feed it bytes with :meth:`SimRobot.receive`, call
:meth:`SimRobot.poll` when :meth:`SimRobot.next_deadline` comes, and write the
bytes both return.

Behaviour (spec §3-§6):

* NOCONN: SYNC0 and SYNC1 are echoed, SYNC2 answered with name, class and
  subclass.  A sync out of order restarts the handshake at SYNC0 (ARCOS's
  specified behaviour; a SYNC0 out of order is answered as a fresh SYNC0).
  Bad-checksum packets are dropped silently.  Other commands are ignored.
* Connected: 0/1/2 are PULSE/OPEN/CLOSE (so a client that re-syncs to an open
  robot gets SIPs, not echoes).  OPEN starts the standard SIP (type 0x32)
  every SipCycle ms; CLOSE stops it, returns to NOCONN and restores the
  working values from FLASH, as RESET (253) does.  OPEN, CLOSE and CONFIG are
  accepted bare or with an int argument.  CONFIG is answered with a CONFIG
  packet of the current working values.
* Working-value commands change what the next CONFIG shows (SETV, SETRV,
  SETA, SETRA, the PID gains, REVCOUNT, DRIFTFACTOR, TICKSMM, SONARCYCLE,
  HOSTBAUD, AUXnBAUD, GYROCALCW/CCW, LOWBATTERY, GyroRateLimit,
  LATACCEL).  Speeds and accelerations are clamped to the Top values; a
  value that does not fit its CONFIG field, or a negative value for an
  unsigned one, is ignored.  SONAR and ENABLE show in the SIP flags.
* HOSTBAUD switches the rate the robot listens at; with no valid packet at the
  new rate for 0.5 s it falls back to the previous rate.  CLOSE returns it to
  the FLASH rate.
* Watchdog: no valid command for Watchdog ms while open stops motion at once
  (setpoints dropped); each trip is recorded in :attr:`SimRobot.watchdog_trips`.
* Motion (:mod:`p2cfg.sim.kinematics`, integrated up to each ``now``): only
  with the motors enabled (ENABLE 1); a motion command while they are off is
  dropped, and ENABLE 0 stops the robot at once.  VEL, RVEL, ROTATE (deg/s,
  as ARIA documents it: the same as RVEL) and VEL2 set velocities; MOVE,
  HEAD, DHEAD and DCHEAD set position goals.  Velocities ramp at the working
  TransAccel/TransDecel and RotAccel/RotDecel and are capped at
  TransVelMax/RotVelMax.  STOP ramps down to rest; E_STOP stops at once and
  sets the e-stop bit (0x20) in the SIP FLAGS until the next motion command
  (VEL, RVEL, ROTATE, VEL2, MOVE, HEAD, DHEAD, DCHEAD) or the end of the
  session.  The SIP carries XPOS/YPOS (mm, 16-bit two's complement), THPOS (4096 per
  turn), the wheel velocities and ROTVEL, and is type 0x33 while the robot
  moves, 0x32 at rest.  SETO (bare or with an argument) zeroes the pose but
  not the encoders.  CLOSE and RESET zero everything.
* ENCODER (19) and IOREQUEST (40): 1 answers one packet at once, >1 sends one
  after every SIP until 0.  ENCODERpac (0x90): int32 left, int32 right, the
  distance each wheel travelled times TicksMM (when the working TicksMM is 0,
  the model's FLASH default, which is 128 for every built-in model; 128 if
  that is 0 too).  IOpac (0xF0), in the manual's layout: DIGIN, the raw
  FRONTBUMPS, REARBUMPS and IRS bytes, DIGOUT (DIGOUT 30 sets outputs: high
  byte mask, low byte values) and :data:`IO_ANALOG` (:mod:`p2cfg.sim.sensors`).
* Physics (:class:`p2cfg.sim.kinematics.Physics`): the SIP pose is the
  controller's odometry; with ``physics`` the wheels and the wheel track differ
  from what the FLASH TicksMM and RevCount assume, and the working TicksMM,
  RevCount and DriftFactor change how commanded motion turns into true motion.
  :attr:`SimRobot.truth` is where the robot really is; with ``truth=PATH`` the
  robot appends it to that file as a JSON line ``{"t": s, "x": mm, "y": mm,
  "th": deg}`` at every SIP cycle (``th`` counter-clockwise, not wrapped).
* Firmware gyro: with GyroType 2, 3 or 4 the heading comes from the gyro (on at
  the start of a session); GYRO (58) 0 turns it off, 1 on, and FAULTFLAGS bit 4
  shows it off.  With GyroType 1 (a client-side gyro) GYRO 1 sends a GYROpac
  (0x98) after every SIP until GYRO 0.
* Health faults (:mod:`p2cfg.sim.health`: battery, e-stop, stalls, bumpers,
  sonar, gyro, temperature, encoders, fault flags, CONFIG size, stale close)
  change what the sensors report (:mod:`p2cfg.sim.sensors`).
* ``stall:MM`` and ``bump:MM`` faults stop the robot once its wheels have
  travelled MM mm in a session and set the STALL/BUMPERS bits (both wheels
  stalled; the first front bumper) until the next motion command.
* Unknown commands are ignored.  Every command is logged in
  :attr:`SimRobot.received`.
"""

from __future__ import annotations

import heapq
import random
from collections.abc import Callable
from typing import Any, ClassVar, NamedTuple

from p2cfg.errors import SettingError
from p2cfg.protocol import (
    CONFIG_FIELD_TYPES,
    CONFIG_FIELDS,
    NEED_DATA,
    CommandReceived,
    Connection,
    CorruptFrame,
    Garbage,
    Identity,
    IdentityReply,
    Role,
    SendPacket,
    State,
    SyncEcho,
    build_sip,
    command_name,
    packet_type_name,
)
from p2cfg.protocol.framing import MAX_BODY
from p2cfg.protocol.packets import IDENTIFIER_LEN, _write
from p2cfg.sim.faults import FaultSet, parse_faults
from p2cfg.sim.health import STALE_CLOSE_WAIT, Health
from p2cfg.sim.kinematics import Calibration, Drive, Limits, Physics, track_mm
from p2cfg.sim.models import (
    BAUD_RATES,
    DEFAULT_MODEL,
    DEFAULT_NAME,
    DEFAULT_SERIAL,
    FlashImage,
    ModelSpec,
    Value,
    apply_overrides,
    baud_index,
    flash_defaults,
    load_flash_image,
    model_spec,
)
from p2cfg.sim.sensors import ESTOP_FLAG, GYRO_OFF_FLAG, IO_ANALOG, Sensors

__all__ = ["ESTOP_FLAG", "GYRO_OFF_FLAG", "IO_ANALOG", "SimRobot", "garble"]

TraceFn = Callable[[str], None]

#: seconds without a valid packet at a new HOSTBAUD rate before falling back
BAUD_FALLBACK = 0.5
VEL2_DIVISOR = 20
#: STALL/BUMPERS bits: left (low byte bit 0) and right (high byte bit 0) wheel stalled
STALL_BITS = 0x0101
#: STALL/BUMPERS bit of the first front bumper (high byte bit 1)
FRONT_BUMPER_BIT = 0x0200
#: GyroType values whose firmware integrates the gyro into the heading
FIRMWARE_GYROS = (2, 3, 4)
#: encoder ticks per mm when neither the working nor the FLASH TicksMM is set
FALLBACK_TICKS_MM = 128
ENCODER_PACKET = 0x90
IO_PACKET = 0xF0
GYRO_PACKET = 0x98
#: CONFIG data bytes that keep the packet's count byte under 128 (big_packets=0)
SHORT_CONFIG = 124
# motion commands: dropped while the motors are off; each clears the e-stop flag
_MOTION = frozenset((8, 9, 11, 12, 13, 21, 22, 32))

# command -> CONFIG field for plain "change working value" commands
_WORKING: dict[int, str] = {
    82: "RotKP", 83: "RotKV", 84: "RotKI",
    85: "TransKP", 86: "TransKV", 87: "TransKI",
    88: "RevCount", 89: "DriftFactor", 93: "TicksMM",
    48: "SonarCycle", 38: "GyroCW", 39: "GyroCCW", 25: "GyroRateLimit",
}
# command -> (field, top field) for clamped maxima
_CLAMPED: dict[int, tuple[str, str]] = {
    6: ("TransVelMax", "TransVelTop"),
    10: ("RotVelMax", "RotVelTop"),
}
# command -> (accel field, decel field, top field) for +accel / -decel commands
_ACCEL: dict[int, tuple[str, str, str]] = {
    5: ("TransAccel", "TransDecel", "TransAccelTop"),
    23: ("RotAccel", "RotDecel", "RotAccelTop"),
    113: ("LatAccel", "LatDecel", "LatAccelTop"),
}
_AUX_BAUD = {51: "Aux1Baud", 52: "Aux2Baud", 53: "Aux3Baud"}
_RANGES = {"u8": (0, 0xFF), "s8": (-0x80, 0x7F), "u16": (0, 0xFFFF), "s16": (-0x8000, 0x7FFF),
           "u32": (0, 0xFFFFFFFF)}


class Received(NamedTuple):
    """One command as the robot received it."""

    command: int
    arg: int | bytes | None
    sync: bool  # True while the session was not ready (0/1/2 were SYNC0/1/2)
    time: float


def garble(data: bytes, sent_baud: int, heard_baud: int) -> bytes:
    """What a receiver at ``heard_baud`` makes of ``data`` sent at ``sent_baud``.

    Deterministic junk: never 0xFA (so it can never look like a packet
    header), and fewer bytes when the receiver is much slower.
    """
    if not data:
        return b""
    k = (sent_baud * 31 + heard_baud * 17) % 239
    step = max(1, round(sent_baud / heard_baud)) if heard_baud < sent_baud else 1
    return bytes(((b * 73 + k + 11) % 0xF0) for b in data[::step])


def _model_for(model: str | None, image: FlashImage | None) -> str:
    """The model to simulate: the one asked for, else the image's subclass, else the default.

    An image of another simulator model than the one asked for is refused: the
    robot would report the image's SubType with the other model's geometry."""
    own = None if image is None else str(image.values.get("SubType") or image.subclass or "")
    if not own or own.strip().lower() not in _known_subclasses():
        return model or DEFAULT_MODEL
    if not model:
        return own
    if model_spec(model).subclass != model_spec(own).subclass:
        from p2cfg.errors import ArgumentError

        where = image.path if image is not None and image.path else "the FLASH image"
        raise ArgumentError(
            f"{where} is {'an' if own[:1].lower() in 'aeiou' else 'a'} {own} image (its SubType), "
            f"but the model asked for is {model}",
            hint=f"ask for model {own} (sim://{own}?flash=FILE, sim --model {own}), or leave the "
            "model out to boot the image's own")
    return model


def _known_subclasses() -> set[str]:
    from p2cfg.sim.models import ALIASES, MODELS

    return {spec.subclass.lower() for spec in MODELS.values()} | set(ALIASES)


def _check_truth(path: str) -> str:
    """A truth file must be a regular file (or new): never a FIFO, device, directory or link."""
    import os
    import stat

    try:
        st = os.lstat(path)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise SettingError(f"truth file {path}: {exc.strerror or exc}") from exc
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise SettingError(f"truth file {path} is not a regular file; the simulator only appends "
                           "to regular files", hint="give the path of a new or existing file")
    try:  # find out now, not at the first SIP cycle, that it cannot be written (review #38)
        with open(path, "a", encoding="utf-8"):
            pass
        if st is None:  # a new file appears with the first pose, as before
            os.unlink(path)
    except OSError as exc:
        raise SettingError(f"truth file {path} cannot be written: {exc.strerror or exc}",
                           hint="give a path in a directory that exists and that you may write") from exc
    return path


def _boot_values(spec: ModelSpec, image: FlashImage | None, *, serial: str | None,
                 overrides: dict[str, Any] | None, name: str | None,
                 baud: int | None) -> dict[str, Value]:
    """The FLASH a controller boots with: the model's defaults, then the image, the overrides,
    the name and the baud rate, with the identifiers cut to what the controller holds."""
    values = flash_defaults(spec, serial=serial or DEFAULT_SERIAL)
    values["Name"] = DEFAULT_NAME
    if image is not None:
        if image.name is not None:
            values["Name"] = image.name
        if image.robot_class is not None:
            values["Type"] = image.robot_class
        if image.subclass is not None:
            values["SubType"] = image.subclass
        values.update(image.values)
    if overrides:
        values = apply_overrides(values, overrides)
    if name is not None:
        values = apply_overrides(values, {"Name": name})
    if baud is not None:
        index = baud_index(baud)
        if index is None:
            raise SettingError(
                f"{baud} is not a controller baud rate ({', '.join(map(str, BAUD_RATES))})"
            )
        values["HostBaud"] = index
    for key in ("Name", "Type", "SubType", "SerialNumber"):
        values[key] = str(values[key])[: IDENTIFIER_LEN - 1]
    return values


class SimRobot(Sensors):
    """One simulated controller.  Not thread-safe: transports serialise calls."""

    def __init__(
        self,
        model: str | None = None,
        *,
        name: str | None = None,
        flash: str | FlashImage | None = None,
        overrides: dict[str, Any] | None = None,
        faults: FaultSet | str | list[str] | None = None,
        seed: int = 0,
        serial: str | None = None,
        baud: int | None = None,
        trace: TraceFn | None = None,
        label: str = "",
        keep_working: bool = False,
        physics: Physics | None = None,
        truth: str | None = None,
        health: Health | None = None,
    ) -> None:
        #: keep working values across CLOSE (RESET still restores FLASH): whether real
        #: controllers do is not documented, so the simulator can do either
        self.keep_working = keep_working
        image = flash if flash is None or isinstance(flash, FlashImage) else load_flash_image(flash)
        self.spec = model_spec(_model_for(model, image))
        values = _boot_values(self.spec, image, serial=serial, overrides=overrides, name=name,
                              baud=baud)
        #: the FLASH values (read-only over the protocol)
        self.flash: dict[str, Value] = values
        #: the working values (what CONFIG reports)
        self.working: dict[str, Value] = dict(values)
        self.faults: FaultSet = faults if isinstance(faults, FaultSet) else parse_faults(faults)
        #: the health faults (p2cfg.sim.health); all off by default
        self.health = health or Health()
        self.health.check_model(self.spec.subclass, self.spec.sonar_num)
        #: stale_close: refusing syncs as after a client left without CLOSE (at start too)
        self.stale = self.health.stale_close
        self._stale_refused = False
        self._stale_until: float | None = None
        self.rng = random.Random(seed)
        self.trace = trace
        self.label = label
        self._init_session()
        self._init_motion(physics, truth)
        self.baud: int = self._base_baud()

    def _init_session(self) -> None:
        """The link and protocol state of a robot that has not been connected yet."""
        #: True for serial lines (sim://, pty): HOSTBAUD really switches rates
        self.serial_line = True
        self.conn = Connection(Role.ROBOT)
        #: every command received, in order
        self.received: list[Received] = []
        #: times the watchdog stopped the robot
        self.watchdog_trips: list[float] = []
        #: times the robot fell back to its previous baud after a HOSTBAUD
        self.baud_fallbacks: list[float] = []
        #: number of SIPs sent
        self.sips_sent = 0
        self.sessions = 0
        self.disconnected = False
        self.disconnect_reason = ""
        self.now = 0.0
        self._started = False
        self._t0 = 0.0
        self._outbox: list[tuple[float, int, bytes]] = []
        self._seq = 0
        self._next_sip: float | None = None
        self._last_valid = 0.0
        self._watchdog_tripped = False
        self._baud_deadline: float | None = None
        self._prev_baud: int | None = None
        self._sonar_next = 0
        #: readings each sonar disc has given (its noise follows them)
        self._sonar_reads: dict[int, int] = {}

    def _init_motion(self, physics: Physics | None, truth: str | None) -> None:
        """The drive, its physics and truth file, and the robot at rest at the origin."""
        self.physics = physics or Physics()
        #: file the true pose is appended to at every SIP cycle (JSON lines)
        self.truth_path = _check_truth(truth) if truth is not None else None
        self.drive = Drive(track_mm(self.spec.subclass), self.physics)
        #: faults that have fired (stall, bump, disconnect:motion fire once per robot)
        self._fired: set[str] = set()
        self._motion_time = 0.0
        model_ticks = int(flash_defaults(self.spec).get("TicksMM", 0) or 0)
        self._default_ticks_mm = model_ticks if model_ticks > 0 else FALLBACK_TICKS_MM
        self._reset_motion()

    # ------------------------------------------------------------ identity, values

    @property
    def identity(self) -> Identity:
        w = self.flash
        return Identity(str(w["Name"]), str(w["Type"]), str(w["SubType"]))

    @property
    def state(self) -> State:
        return self.conn.state

    @property
    def is_open(self) -> bool:
        return self.conn.state is State.OPEN

    @property
    def link_down(self) -> bool:
        """The robot dropped the link (a disconnect fault) and has nothing left to send."""
        return self.disconnected and not self._outbox

    def commands(self, *, include_sync: bool = False) -> list[tuple[int, int | bytes | None]]:
        """``(command, arg)`` of every command received (syncs left out by default)."""
        return [(r.command, r.arg) for r in self.received if include_sync or not r.sync]

    def _base_baud(self) -> int:
        if self.faults.baud:
            return self.faults.baud
        index = int(self.flash.get("HostBaud", 0))
        return BAUD_RATES[index] if 0 <= index < len(BAUD_RATES) else BAUD_RATES[0]

    def _reset_motion(self) -> None:
        self.motors_enabled = False
        self.drive.reset()
        self.estop = False
        #: ENCODER / IOREQUEST streams: 0 off, >1 one packet after every SIP
        self.encoder_stream = 0
        self.io_stream = 0
        self.gyro_stream = 0
        self.digout = 0xFF
        self.sonar_flags = 0
        self.bump_stall: int | None = None
        self.gyro_range: int | None = None
        self.gyro_on = self.firmware_gyro and not self.health.gyro_fault
        self.stall_bumpers = 0

    def _restore_working(self) -> None:
        self.working = dict(self.flash)
        self._reset_motion()
        self.baud = self._base_baud()
        self._baud_deadline = None

    def config_bytes(self) -> bytes:
        """The data of the CONFIG packet the robot would send now (fields that fit)."""
        out = bytearray()
        limit = MAX_BODY - 1 if self.health.big_packets else SHORT_CONFIG
        for name, kind in CONFIG_FIELDS:
            if name not in self.working:
                break
            raw = _write(kind, self.working[name])
            if len(out) + len(raw) > limit:
                break
            out += raw
        return bytes(out)

    # ------------------------------------------------------------ time

    def start(self, now: float) -> None:
        """Start the controller at ``now`` (called implicitly by receive/poll)."""
        if self._started:
            return
        self._started = True
        self._t0 = now
        self.now = now
        self._motion_time = now
        self._last_valid = now
        if self.faults.connected:
            self.conn.state = State.OPEN
            self._open_session(now)

    def next_deadline(self) -> float | None:
        """When :meth:`poll` next has something to do (None: only input matters)."""
        times = []
        if self._outbox:
            times.append(self._outbox[0][0])
        if self._next_sip is not None:
            times.append(self._next_sip)
        wd = self._watchdog_deadline()
        if wd is not None:
            times.append(wd)
        if self._baud_deadline is not None:
            times.append(self._baud_deadline)
        if not self._started:
            times.append(0.0)
        return min(times) if times else None

    def _watchdog_deadline(self) -> float | None:
        ms = int(self.working.get("Watchdog", 0) or 0)
        if ms <= 0 or self._watchdog_tripped or self.conn.state is not State.OPEN or self.disconnected:
            return None
        return self._last_valid + ms / 1000.0

    def _sip_cycle(self) -> float:
        ms = int(self.working.get("SipCycle", 100) or 100)
        return ms / 1000.0

    def poll(self, now: float) -> bytes:
        """Run timers up to ``now``; the bytes to send."""
        self.start(now)
        now = max(now, self.now)
        self._timers(now)
        return self._drain(now)

    def _timers(self, now: float) -> None:
        while True:
            candidates = []
            if self._next_sip is not None and self._next_sip <= now:
                candidates.append((self._next_sip, 0))
            wd = self._watchdog_deadline()
            if wd is not None and wd <= now:
                candidates.append((wd, 1))
            if self._baud_deadline is not None and self._baud_deadline <= now:
                candidates.append((self._baud_deadline, 2))
            if not candidates:
                break
            t, which = min(candidates)
            self.now = max(self.now, t)
            self._advance_motion(t)
            if which == 0:
                self._send_sip(t)
                if self._next_sip is not None:  # None: the SIP cycle dropped the link
                    self._next_sip += self._sip_cycle()
            elif which == 1:
                self._watchdog_tripped = True
                self.watchdog_trips.append(t)
                self.drive.halt()
                self._log(f"watchdog: no command for {self.working.get('Watchdog')} ms, motion stopped")
            else:
                self._baud_deadline = None
                fallen = self.baud
                self.baud = self._prev_baud or self._base_baud()
                index = baud_index(self.baud)
                if index is not None:
                    self.working["HostBaud"] = index
                self.baud_fallbacks.append(t)
                self._log(f"baud: nothing heard at {fallen} for {BAUD_FALLBACK} s, back to {self.baud}")
        self.now = max(self.now, now)
        self._advance_motion(self.now)

    # ------------------------------------------------------------ motion

    def limits(self) -> Limits:
        """Velocity caps and ramp rates from the working values."""
        return Limits.from_working(self.working)

    def ticks_mm(self) -> int:
        """Encoder ticks per mm: the working TicksMM, else the model's default."""
        value = self.working.get("TicksMM", 0)
        return value if isinstance(value, int) and value > 0 else self._default_ticks_mm

    @property
    def firmware_gyro(self) -> bool:
        """The FLASH GyroType is one the firmware integrates (2, 3, 4)."""
        return self.flash.get("GyroType", 0) in FIRMWARE_GYROS

    @property
    def truth(self) -> tuple[float, float, float]:
        """The true pose: x, y (mm), heading (degrees, counter-clockwise, not wrapped)."""
        return self.drive.truth

    def calibration(self) -> Calibration:
        """How the controller turns motion into ticks now (working and FLASH values)."""
        w, f = self.working, self.flash

        def num(values: dict[str, Value], key: str) -> int:
            value = values.get(key, 0)
            return value if isinstance(value, int) else 0

        flash_ticks = num(f, "TicksMM") or self._default_ticks_mm
        return Calibration(
            float(self.ticks_mm()), float(flash_ticks),
            num(w, "RevCount"), num(f, "RevCount"), num(w, "DriftFactor"), num(f, "DriftFactor"),
            self.firmware_gyro and self.gyro_on,
            num(w, "GyroCW"), num(w, "GyroCCW"), num(f, "GyroCW"), num(f, "GyroCCW"),
        )

    def _advance_motion(self, t: float) -> None:
        if t > self._motion_time:
            self.drive.advance(t - self._motion_time, self.limits(), self.ticks_mm(),
                               self.calibration())
            self._motion_time = t
            self._check_obstacles()

    def _check_obstacles(self) -> None:
        """The stall and bump faults: stop once the wheels have travelled far enough."""
        f = self.faults
        for name, limit, bits in (("stall", f.stall, STALL_BITS), ("bump", f.bump, FRONT_BUMPER_BIT)):
            if limit is not None and name not in self._fired and self.drive.odometer >= limit:
                self._fired.add(name)
                self.drive.halt()
                self.stall_bumpers |= bits
                self._log(f"{name}: stopped after {self.drive.odometer:.0f} mm ({name} fault)")

    # ------------------------------------------------------------ input

    def receive(self, data: bytes, now: float, *, baud: int | None = None) -> bytes:
        """Bytes from the client at ``now`` (sent at ``baud``, if the line has one)."""
        self.start(now)
        now = max(now, self.now)
        self._timers(now)
        if self.disconnected:
            return self._drain(now)
        if baud is not None and self.serial_line and baud != self.baud:
            data = garble(data, baud, self.baud)
        self.conn.receive_data(data)
        while not self.disconnected:
            before = self.conn.state
            event = self.conn.next_event()
            if event is NEED_DATA:
                break
            if isinstance(event, (Garbage, CorruptFrame)):
                if self.trace and isinstance(event, CorruptFrame):
                    self._log(f"> dropped packet ({event.reason})  [{event.wire.hex(' ')}]")
                continue
            if isinstance(event, CommandReceived):
                self._on_command(event, before, now)
        return self._drain(now)

    def _on_command(self, ev: CommandReceived, before: State, now: float) -> None:
        cmd, arg = ev.command, ev.arg
        self.received.append(Received(cmd, arg, ev.sync, now))
        if self.trace:
            name = command_name(cmd, connected=not ev.sync)
            shown = "" if arg is None else f" {arg!r}"
            self._log(f"> {name}{shown}  [{self.conn.last_wire.hex(' ')}]")
        # any valid packet resets the watchdog and confirms a baud switch
        self._last_valid = now
        self._watchdog_tripped = False
        self._baud_deadline = None
        if cmd in self.faults.ignore or (self.stale and self._stale(cmd, ev.sync, now)):
            self.conn.state = before
            return
        if ev.sync:
            self._on_sync(cmd, arg, before, now)
            return
        if before not in (State.READY, State.OPEN):
            return  # not connected: only syncs count
        if ("command" in self.faults.disconnect and before is State.OPEN
                and cmd not in (0, 1, 18)):
            self.conn.state = before
            self._disconnect("command", now)
            return
        self._dispatch(cmd, arg, before, now)

    def _stale(self, cmd: int, sync: bool, now: float) -> bool:
        """stale_close: whether to ignore this packet.  A CLOSE starts the close loop,
        which ends STALE_CLOSE_WAIT later; until then no sync is answered."""
        if self._stale_until is not None and now >= self._stale_until:
            self.stale = False
            self._log("stale_close: close loop done, answering syncs again")
            return False
        if cmd == 2 and self._stale_until is None:
            self._stale_until = now + STALE_CLOSE_WAIT
        elif sync:
            self._stale_refused = True
        return True

    def _on_sync(self, n: int, arg: Any, before: State, now: float) -> None:
        if arg is not None:
            # OPEN/CLOSE with an argument while not connected: not a sync
            if n == 2:
                self.conn.reset()
            return
        expected = {State.NOCONN: 0, State.SYNCED0: 1, State.SYNCED1: 2}.get(before)
        if n == expected or (n == 0 and before is State.SYNCED0):
            if n == 1 and "handshake" in self.faults.disconnect:
                self._disconnect("handshake", now)
                return
            if n < 2:
                self._emit(self.conn.send(SyncEcho(n)), now, reply=True)
            else:
                self._emit(self.conn.send(IdentityReply(self.identity)), now, reply=True)
                self.sessions += 1
            return
        # out of order: restart at SYNC0
        self.conn.reset()
        if n == 0:
            self._emit(self.conn.send(SyncEcho(0)), now, reply=True)

    def _int(self, arg: Any) -> int | None:
        return arg if isinstance(arg, int) and not isinstance(arg, bool) else None

    def _set_field(self, name: str, value: int) -> bool:
        lo, hi = _RANGES[CONFIG_FIELD_TYPES[name]]
        if not lo <= value <= hi:
            return False
        self.working[name] = value
        return True

    def _dispatch(self, cmd: int, arg: Any, before: State, now: float) -> None:
        """Act on one command of a connected session, by the handler tables below."""
        session_handler = self._SESSION_COMMANDS.get(cmd)
        if session_handler is not None:
            session_handler(self, before, now)
            return
        value = self._int(arg)
        handler = self._VALUE_COMMANDS.get(cmd)
        if value is not None and handler is not None:
            handler(self, cmd, value, now)

    # commands acted on whatever their argument (or none): (self, before, now)

    def _cmd_pulse(self, before: State, now: float) -> None:
        """PULSE: nothing beyond resetting the watchdog (done for every packet)."""

    def _cmd_open(self, before: State, now: float) -> None:
        """OPEN: start the session (SIPs) once the handshake is done."""
        if before is State.READY:
            self._open_session(now)

    def _cmd_close(self, before: State, now: float) -> None:
        """CLOSE: end the session; working values revert unless the robot keeps them."""
        self._end_session(restore=not self.keep_working)

    def _cmd_config(self, before: State, now: float) -> None:
        """CONFIG: send a CONFIG packet."""
        self._send_config(now)

    def _cmd_reset(self, before: State, now: float) -> None:
        """RESET: power-on-like."""
        self.conn.reset()
        self._end_session()

    def _cmd_stop(self, before: State, now: float) -> None:
        """STOP: decelerate to rest, motors stay enabled."""
        self.drive.stop()

    def _cmd_e_stop(self, before: State, now: float) -> None:
        """E_STOP: stop at once, ignoring the deceleration."""
        self.drive.halt()
        self.estop = True

    def _cmd_seto(self, before: State, now: float) -> None:
        """SETO: zero the odometry, bare or with an argument."""
        self.drive.zero_odometry()

    # commands acted on only with an integer argument: (self, command, value, now)

    def _cmd_motion(self, cmd: int, value: int, now: float) -> None:
        """A motion command clears E_STOP and the stall/bumper flags; moves if motors are on."""
        self.estop = False
        self.stall_bumpers = 0
        if self.motors_enabled:
            self._motion(cmd, value)

    def _cmd_working(self, cmd: int, value: int, now: float) -> None:
        """A plain change-working-value command."""
        self._set_field(_WORKING[cmd], value)

    def _cmd_clamped(self, cmd: int, value: int, now: float) -> None:
        """A maximum, clamped to its top value; a negative one is ignored."""
        name, top = _CLAMPED[cmd]
        if value >= 0:
            self._set_field(name, min(value, int(self.working[top])))

    def _cmd_accel(self, cmd: int, value: int, now: float) -> None:
        """+acceleration / -deceleration, clamped to the top value; 0 is ignored."""
        accel, decel, top = _ACCEL[cmd]
        if value:
            self._set_field(accel if value > 0 else decel, min(abs(value), int(self.working[top])))

    def _cmd_enable(self, cmd: int, value: int, now: float) -> None:
        """ENABLE: motors on (not 0) or off (0, which halts the robot); with the e-stop
        button pressed (estop=1) the motors cannot be enabled."""
        self.motors_enabled = value != 0 and not self.health.estop
        if not self.motors_enabled:
            self.drive.halt()

    def _cmd_encoder(self, cmd: int, value: int, now: float) -> None:
        """ENCODER: 0 stop, 1 once, >1 after every SIP."""
        if value >= 0:
            self.encoder_stream = value if value > 1 else 0
            if value == 1:
                self._send_encoder(now, reply=True)

    def _cmd_iorequest(self, cmd: int, value: int, now: float) -> None:
        """IOREQUEST: 0 stop, 1 once, >1 after every SIP."""
        if value >= 0:
            self.io_stream = value if value > 1 else 0
            if value == 1:
                self._send_io(now, reply=True)

    def _cmd_digout(self, cmd: int, value: int, now: float) -> None:
        """DIGOUT: high byte = which bits, low byte = their values."""
        mask, bits = (value >> 8) & 0xFF, value & 0xFF
        self.digout = (self.digout & ~mask & 0xFF) | (bits & mask)

    def _cmd_sonar(self, cmd: int, value: int, now: float) -> None:
        """SONAR: bit 0 on/off, bits 1-3 the array (0 = all)."""
        array = (value >> 1) & 0x7
        bits = 0x1E if array == 0 else (1 << array) & 0x1E
        self.sonar_flags = (self.sonar_flags | bits) if value & 1 else (self.sonar_flags & ~bits)

    def _cmd_hostbaud(self, cmd: int, value: int, now: float) -> None:
        """HOSTBAUD: the working host baud index; a serial line switches to it."""
        if 0 <= value < len(BAUD_RATES):
            self.working["HostBaud"] = value
            if self.serial_line:
                self._switch_baud(BAUD_RATES[value], now)

    def _cmd_aux_baud(self, cmd: int, value: int, now: float) -> None:
        """AUX1BAUD..AUX3BAUD: an auxiliary port's working baud index."""
        if 0 <= value < len(BAUD_RATES):
            self.working[_AUX_BAUD[cmd]] = value

    def _cmd_low_battery(self, cmd: int, value: int, now: float) -> None:
        """Low battery override; 0 reverts to FLASH."""
        if value == 0:
            self.working["LowBattery"] = self.flash["LowBattery"]
        else:
            self._set_field("LowBattery", value)

    def _cmd_bump_stall(self, cmd: int, value: int, now: float) -> None:
        """BUMPSTALL: stall on bumper hits (0 none, 1 front, 2 rear, 3 both)."""
        self.bump_stall = value

    def _cmd_gyro_range(self, cmd: int, value: int, now: float) -> None:
        """GYRORANGE: the gyro sensitivity range."""
        self.gyro_range = value

    def _cmd_gyro(self, cmd: int, value: int, now: float) -> None:
        """GYRO: firmware gyro 0 off, 1 on."""
        if self.firmware_gyro and value in (0, 1):
            self.gyro_on = value == 1 and not self.health.gyro_fault
        elif self.flash.get("GyroType", 0) == 1 and value >= 0:  # client gyro: GYROpacs
            self.gyro_stream = value

    _SESSION_COMMANDS: ClassVar[dict[int, Callable[[SimRobot, State, float], None]]] = {
        0: _cmd_pulse, 1: _cmd_open, 2: _cmd_close, 18: _cmd_config, 253: _cmd_reset,
        29: _cmd_stop, 55: _cmd_e_stop, 7: _cmd_seto,
    }
    _VALUE_COMMANDS: ClassVar[dict[int, Callable[[SimRobot, int, int, float], None]]] = {
        **dict.fromkeys(_MOTION, _cmd_motion),
        **dict.fromkeys(_WORKING, _cmd_working),
        **dict.fromkeys(_CLAMPED, _cmd_clamped),
        **dict.fromkeys(_ACCEL, _cmd_accel),
        **dict.fromkeys(_AUX_BAUD, _cmd_aux_baud),
        4: _cmd_enable, 19: _cmd_encoder, 40: _cmd_iorequest, 30: _cmd_digout, 28: _cmd_sonar,
        50: _cmd_hostbaud, 54: _cmd_low_battery, 44: _cmd_bump_stall, 24: _cmd_gyro_range,
        58: _cmd_gyro,
    }

    def _motion(self, cmd: int, value: int) -> None:
        drive = self.drive
        if cmd == 11:  # VEL, mm/s (capped at TransVelMax as it ramps)
            drive.set_vel(value)
        elif cmd in (21, 9):  # RVEL, ROTATE: deg/s, + counter-clockwise
            drive.set_rot_vel(value)
        elif cmd == 32:  # VEL2: high byte left, low byte right, signed, x Vel2Divisor
            raw = value & 0xFFFF
            hi, lo = raw >> 8, raw & 0xFF
            left = hi - 256 if hi >= 128 else hi
            right = lo - 256 if lo >= 128 else lo
            drive.set_wheels(left * VEL2_DIVISOR, right * VEL2_DIVISOR)
        elif cmd == 8:  # MOVE, mm
            drive.move(value)
        elif cmd == 12:  # HEAD, absolute degrees
            drive.head(value)
        elif cmd == 13:  # DHEAD, degrees from the heading now
            drive.turn_by(value)
        elif cmd == 22:  # DCHEAD, degrees from the heading setpoint
            drive.turn_by(value, from_setpoint=True)

    def _switch_baud(self, rate: int, now: float) -> None:
        if rate == self.baud:
            return
        self._prev_baud = self.baud
        self.baud = rate
        self._baud_deadline = now + BAUD_FALLBACK
        self._log(f"baud: switched from {self._prev_baud} to {rate}")

    # ------------------------------------------------------------ sessions

    def _open_session(self, now: float) -> None:
        self._next_sip = now + self._sip_cycle()
        self._last_valid = now
        self._watchdog_tripped = False
        # ARIA assumes the sonar are on at start (AMR turns them on)
        if int(self.working.get("FrontSonar", 0) or 0) or int(self.working.get("RearSonar", 0) or 0):
            self.sonar_flags = 0x1E

    def _end_session(self, *, restore: bool = True) -> None:
        self._next_sip = None
        if restore:
            self._restore_working()
        else:  # the session ends all the same: motion stops, the baud returns to FLASH's
            self._reset_motion()
            self.baud = self._base_baud()
            self._baud_deadline = None

    def _disconnect(self, reason: str, now: float) -> None:
        self.disconnected = True
        self.disconnect_reason = reason
        self._next_sip = None
        self.drive.halt()  # no client: the robot stops (as its watchdog would)
        self._log(f"disconnect ({reason} fault)")

    def link_reset(self, now: float) -> None:
        """A new link (TCP client, re-opened port after a drop): a fresh session, with the
        FLASH values unless the robot keeps working values (``keep_working``).  With
        stale_close, a link that ends open leaves the robot refusing the next one."""
        self.start(now)
        if self.health.stale_close and self.conn.state is State.OPEN:
            self.stale, self._stale_refused, self._stale_until = True, False, None
        elif self.stale and self._stale_refused:
            self.stale = False
        self.conn = Connection(Role.ROBOT)
        self.disconnected = False
        self.disconnect_reason = ""
        self._outbox.clear()
        self._end_session(restore=not self.keep_working)

    # ------------------------------------------------------------ output

    def _log(self, text: str) -> None:
        if self.trace:
            self.trace(f"{self.label} {text}" if self.label else text)

    def _emit(self, wire: bytes, now: float, *, reply: bool, raw: bool = False) -> None:
        f = self.faults
        if self.trace:
            body = wire[3:-2]
            kind = packet_type_name(body[0]) if body else "?"
            if body[:1] == b"\x02":
                kind += " " + " / ".join(repr(p.decode("ascii", "backslashreplace"))
                                         for p in body[1:].split(b"\x00")[:3])
            note = " (not sent: silent fault)" if f.silent else ""
            self._log(f"< {kind} ({len(wire)} bytes){note}  [{wire.hex(' ')}]")
        if f.silent:
            return
        due = now + (f.delay if reply and f.delay else 0.0)
        if not raw:
            if f.badchecksum is not None and f.badchecksum.hit(self.rng):
                wire = wire[:-1] + bytes(((wire[-1] ^ 0x5A) or 1,))
            if f.garbage is not None and f.garbage.hit(self.rng):
                junk = bytes(self.rng.choice(range(0xFA)) for _ in range(self.rng.randint(1, 8)))
                wire = junk + wire
            if f.drop is not None:
                wire = bytes(b for b in wire if not f.drop.hit(self.rng))
        if wire:
            self._seq += 1
            heapq.heappush(self._outbox, (due, self._seq, wire))

    def _drain(self, now: float) -> bytes:
        out = bytearray()
        box = self._outbox
        while box and box[0][0] <= now:
            out += heapq.heappop(box)[2]
        return bytes(out)

    def _send_config(self, now: float) -> None:
        wire = self.conn.send(SendPacket(0x20, self.config_bytes()))
        if "config" in self.faults.disconnect:
            self._emit(wire[: len(wire) // 2], now, reply=True, raw=True)
            self._disconnect("config", now)
            return
        self._emit(wire, now, reply=True)

    def _send_encoder(self, now: float, *, reply: bool) -> None:
        self._emit(self.conn.send(SendPacket(ENCODER_PACKET, self.encoder_bytes())), now,
                   reply=reply)

    def _send_io(self, now: float, *, reply: bool) -> None:
        self._emit(self.conn.send(SendPacket(IO_PACKET, self.io_bytes())), now, reply=reply)

    def _write_truth(self, now: float) -> None:
        if self.truth_path is None:
            return
        import json

        x, y, th = self.drive.truth
        line = json.dumps({"t": round(now - self._t0, 4), "x": round(x, 3), "y": round(y, 3),
                           "th": round(th, 4)})
        try:
            with open(self.truth_path, "a", encoding="utf-8") as out:
                out.write(line + "\n")
        except OSError as exc:
            self._log(f"truth: cannot append to {self.truth_path}: {exc}; no longer writing it")
            self.truth_path = None

    def _send_sip(self, now: float) -> None:
        if ("motion" in self.faults.disconnect and self.drive.moving
                and "disconnect:motion" not in self._fired):
            self._fired.add("disconnect:motion")
            self._disconnect("motion", now)
            return
        self._write_truth(now)
        body = build_sip(self.sip_fields(), self._sonar(), moving=self.drive.moving)
        wire = self.conn.send(SendPacket(body[0], body[1:]))
        self.sips_sent += 1
        self._emit(wire, now, reply=False)
        if self.encoder_stream:
            self._send_encoder(now, reply=False)
        if self.io_stream:
            self._send_io(now, reply=False)
        if self.gyro_stream and not self.health.gyro_fault:
            self._emit(self.conn.send(SendPacket(GYRO_PACKET, self.gyro_bytes())), now, reply=False)
