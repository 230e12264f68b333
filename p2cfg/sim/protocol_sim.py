"""The pyserial ``sim://`` URL handler: a simulated robot in the same process.

URL grammar::

    sim://[MODEL][?OPTION=VALUE[&...]]

    MODEL         robot subclass, case-insensitive; when empty, the flash= image's
                  SubType, else p3dx-sh.  A flash= image of another model is refused
    name=NAME     robot name (SYNC2 reply and CONFIG Name)
    flash=PATH    FLASH image file (YAML, or a vendor .rop file; see
                  p2cfg.sim.models.load_flash_image)
    baud=RATE     the robot's FLASH HostBaud rate (default 9600)
    pace=1|0      byte pacing at the line rate, 10 bits per byte (default 1)
    fault=SPEC    faults (p2cfg.sim.faults; repeatable, comma-separated)
    seed=N        seed of the fault random generator (default 0)
    serial=TEXT   serial number (default SIM0001)
    robot=ID      attach to a robot registered with share() instead of making one
    wheel_scale=X true tire circumference over the one the FLASH TicksMM assumes (1)
    wheel_diff=X  fraction by which the left circumference is larger than the right (0)
    track_scale=X true wheel track over the one the FLASH RevCount assumes (1)
    gyro_scale=X  true turn rate over the gyro's reported rate (1)
    truth=PATH    append the true pose to PATH at every SIP cycle (JSON lines)
    clock=virtual run on simulated time: nothing waits, time jumps to the next event
                  (the link keeps time by the port; for tests and benchmarks)
    battery=VOLTS, estop=1, stall=left|right, bumpers=HEX, invert_bumps=1,
    sonar_dead=N[,N...], sonar_stuck=N, open_space=1, gyro_fault=1, temperature=C,
    encoder_dead=left|right, faultflags=HEX, big_packets=0, stale_close=1
                  health faults (p2cfg.sim.health), the same names as p2cfg sim options
    FIELD=VALUE   any CONFIG field (TransVelMax=900, RotKP=40, ...), any case

(The physics options are explained in :mod:`p2cfg.sim.kinematics`.)

No thread runs behind the port: the robot is simulated on demand, up to the
current time, whenever the port is used (reads block until the simulated
bytes would have arrived).  So ``close()`` has nothing to stop, and bytes
written and not yet "on the wire" are delivered to the robot when the port
is closed, as a serial driver drains its output.

The client's baud rate matters: when the port's ``baudrate`` differs from the
rate the robot listens at (its HostBaud, a ``baud:`` fault, a HOSTBAUD
switch), bytes are garbled both ways (:func:`p2cfg.sim.robot.garble`).

A robot that drops the link (``disconnect`` fault) behaves like a closed
socket under pyserial's ``socket://``: once the bytes it sent before the drop
are read, ``read()`` and ``write()`` raise :class:`serial.SerialException`.
"""

from __future__ import annotations

import itertools
import threading
import time
import urllib.parse
import weakref
from collections import deque
from typing import Any, cast

# to_bytes is public at runtime but missing from the types-pyserial stubs
from serial.serialutil import (  # type: ignore[attr-defined]
    PortNotOpenError,
    SerialBase,
    SerialException,
    Timeout,
    to_bytes,
)

from p2cfg.errors import P2cfgError
from p2cfg.sim import track
from p2cfg.sim.faults import parse_faults
from p2cfg.sim.health import OPTIONS as HEALTH_OPTIONS
from p2cfg.sim.health import parse_health
from p2cfg.sim.kinematics import Physics
from p2cfg.sim.robot import SimRobot, garble

BITS_PER_BYTE = 10

_shared: weakref.WeakValueDictionary[str, SimRobot] = weakref.WeakValueDictionary()
_clocks: dict[str, VirtualClock] = {}
PHYSICS_OPTIONS = ("wheel_scale", "wheel_diff", "track_scale", "gyro_scale")


class VirtualClock:
    """Simulated time for ``sim://`` ports: it moves only when a port waits.

    A port on this clock never sleeps: a read that would wait jumps the clock to
    the end of what the robot is sending (the packet arrives whole, as from a USB
    adapter's buffer), or else to the next robot timer, but never past the end of
    the read's timeout: with the link's 20 ms reads, at most 20 ms of bytes come at
    once.  (Jumping byte by byte made the link take one read per byte: half the
    CPU time of a simulated calibration.)  A
    :class:`p2cfg.link.Link` on such a port keeps time by the same clock, so a
    60 s drive takes as long as its computation.
    """

    def __init__(self, start: float = 0.0) -> None:
        self.now = start

    def __call__(self) -> float:
        return self.now

    def advance_to(self, t: float) -> None:
        if t > self.now:
            self.now = t
_ids = itertools.count(1)
_last_robot: list[SimRobot] = []


def share(robot: SimRobot, model: str | None = None, *, clock: VirtualClock | None = None) -> str:
    """Register ``robot`` and return a ``sim://`` URL that attaches to it.

    Lets a test build a robot, hand the URL to library code (which opens and
    closes its own port), then inspect ``robot.received``.  The registry holds
    the robot weakly: keep a reference.  With ``clock`` every port on the URL
    runs on that simulated time.
    """
    key = str(next(_ids))
    _shared[key] = robot
    if clock is not None:
        _clocks[key] = clock
    return f"sim://{model or robot.spec.subclass}?robot={key}"


def last_robot() -> SimRobot | None:
    """The robot behind the most recently opened ``sim://`` port (for tests)."""
    return _last_robot[0] if _last_robot else None


def robot_from_url(url: str) -> tuple[SimRobot, bool]:
    """Build (or find) the robot a ``sim://`` URL names; returns (robot, pace)."""
    robot, pace, _ = _parse_url(url)
    return robot, pace


def _float_option(key: str, value: str) -> float:
    try:
        return float(value)
    except ValueError:
        raise SerialException(f"sim:// option {key}={value!r}: expected a number such as 1.03") from None


def _parse_url(url: str) -> tuple[SimRobot, bool, VirtualClock | None]:
    parts = urllib.parse.urlsplit(url)
    if parts.scheme.lower() != "sim":
        raise SerialException(f"expected a sim:// URL, not {url!r}")
    model = urllib.parse.unquote(parts.netloc or parts.path.strip("/")) or None
    if parts.netloc and parts.path.strip("/"):
        raise SerialException(f"sim:// URL {url!r}: unexpected path {parts.path!r}")
    pace = True
    kwargs: dict[str, Any] = {}
    overrides: dict[str, str] = {}
    faults: list[str] = []
    robot_id = None
    physics: dict[str, float] = {}
    health: list[tuple[str, str]] = []
    clock: VirtualClock | None = None
    try:
        for key, value in urllib.parse.parse_qsl(parts.query, keep_blank_values=True):
            k = key.lower()
            if k == "pace":
                if value not in ("0", "1", "true", "false", "yes", "no", "on", "off"):
                    raise SerialException(f"sim:// option pace={value!r}: use 1 or 0")
                pace = value in ("1", "true", "yes", "on")
            elif k == "name":
                kwargs["name"] = value
            elif k == "flash":
                kwargs["flash"] = value
            elif k == "baud":
                kwargs["baud"] = int(value)
            elif k == "fault":
                faults.append(value)
            elif k == "seed":
                kwargs["seed"] = int(value)
            elif k == "serial":
                kwargs["serial"] = value
            elif k == "keep":
                if value not in ("0", "1"):
                    raise SerialException(f"sim:// option keep={value!r}: use 1 or 0")
                kwargs["keep_working"] = value == "1"
            elif k == "robot":
                robot_id = value
            elif k in HEALTH_OPTIONS:
                health.append((k, value))
            elif k in PHYSICS_OPTIONS:
                physics[k] = _float_option(k, value)
            elif k == "truth":
                kwargs["truth"] = value
            elif k == "clock":
                if value not in ("virtual", "real"):
                    raise SerialException(f"sim:// option clock={value!r}: use virtual or real")
                clock = VirtualClock() if value == "virtual" else None
            else:
                overrides[key] = value
        if robot_id is not None:
            robot = _shared.get(robot_id)
            if robot is None:
                raise SerialException(f"sim:// robot={robot_id!r} is not a shared robot (see share())")
            if faults:
                parse_faults(faults, into=robot.faults)
            if health:
                parse_health(health, into=robot.health)
                robot.health.check_model(robot.spec.subclass, robot.spec.sonar_num)
            return robot, pace, clock or _clocks.get(robot_id)
        if physics:
            kwargs["physics"] = Physics(**physics)
        if health:
            kwargs["health"] = parse_health(health)
        robot = SimRobot(model, overrides=overrides or None, faults=faults or None, **kwargs)
    except P2cfgError as exc:
        raise SerialException(str(exc)) from exc
    except ValueError as exc:
        raise SerialException(f"sim:// URL {url!r}: {exc}") from exc
    return robot, pace, clock


class _Chunk:
    __slots__ = ("start", "bt", "data", "pos")

    def __init__(self, start: float, bt: float, data: bytes) -> None:
        self.start = start
        self.bt = bt
        self.data = data
        self.pos = 0

    def arrived(self, now: float) -> int:
        """How many bytes of this chunk have arrived by ``now`` (in total)."""
        if self.bt <= 0:
            return len(self.data)
        n = int((now - self.start) / self.bt + 1e-9)
        return max(0, min(len(self.data), n))

    def next_arrival(self) -> float:
        return self.start + (self.pos + 1) * self.bt

    def end(self) -> float:
        """When the last byte of this chunk has arrived."""
        return self.start + len(self.data) * self.bt


class Serial(SerialBase):
    """A pyserial port with a simulated robot at the other end."""

    BAUDRATES = (300, 600, 1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400)

    # SerialBase's private state (set in its __init__ and property setters), which the
    # types-pyserial stubs do not declare: annotations only, no class attributes
    _port: str | None
    _baudrate: int
    _timeout: float | None

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        self.robot: SimRobot | None = None
        self.pace = True
        self._lock = threading.RLock()
        self._wake = threading.Condition(self._lock)
        self._to_robot: deque[tuple[float, int, bytes]] = deque()  # (arrival, client baud, data)
        self._tx_free = 0.0
        self._rx: deque[_Chunk] = deque()
        self._rx_free = 0.0
        self._clock: Any = time.monotonic
        #: the simulated clock this port runs on (None: real time)
        self.virtual_clock: VirtualClock | None = None
        super().__init__(*args, **kwargs)

    # ------------------------------------------------------------ open / close

    def open(self) -> None:
        if self.is_open:
            raise SerialException("Port is already open.")
        if self._port is None:
            raise SerialException("Port must be configured before it can be used.")
        robot, pace, clock = _parse_url(cast(str, self.portstr))  # set together with _port
        self.robot = robot
        self.pace = pace
        self.virtual_clock = clock
        self._clock = clock if clock is not None else time.monotonic
        _last_robot[:] = [robot]
        now = self._clock()
        robot.serial_line = True
        robot.start(now)
        if robot.disconnected:
            robot.link_reset(now)
        self._to_robot.clear()
        self._rx.clear()
        self._tx_free = self._rx_free = now
        self._reconfigure_port()
        self.is_open = True
        track(self)

    def close(self) -> None:
        with self._lock:
            if self.is_open and self.robot is not None:
                # the driver drains what was written: deliver it to the robot
                pending = self._to_robot[-1][0] if self._to_robot else 0.0
                self._advance(max(self._clock(), pending))
            self.is_open = False
            self._to_robot.clear()
            self._rx.clear()
            self._wake.notify_all()

    def _reconfigure_port(self) -> None:
        if not isinstance(self._baudrate, int) or self._baudrate <= 0:
            raise ValueError(f"invalid baudrate: {self._baudrate!r}")

    def from_url(self, url: str) -> SimRobot:
        return robot_from_url(url)[0]

    # ------------------------------------------------------------ simulation

    def _byte_time(self) -> float:
        return BITS_PER_BYTE / self._baudrate if self.pace else 0.0

    def _advance(self, now: float) -> None:
        """Run the robot up to ``now``: deliver due input, run its timers, queue its output."""
        robot = self.robot
        assert robot is not None
        while True:
            t_in = self._to_robot[0][0] if self._to_robot else float("inf")
            t_r = robot.next_deadline()
            if t_r is None:
                t_r = float("inf")
            t = min(t_in, t_r)
            if t > now:
                break
            if t_in <= t_r:
                _, baud, data = self._to_robot.popleft()
                out = robot.receive(data, t_in, baud=baud)
            else:
                out = robot.poll(t_r)
            if out:
                self._queue_rx(out, t)

    def _queue_rx(self, data: bytes, t: float) -> None:
        robot = self.robot
        assert robot is not None
        if robot.serial_line and robot.baud != self._baudrate:
            data = garble(data, robot.baud, self._baudrate)
            if not data:
                return
        bt = self._byte_time()
        start = max(t, self._rx_free)
        self._rx.append(_Chunk(start, bt, data))
        self._rx_free = start + bt * len(data)

    def _available(self, now: float) -> int:
        return sum(c.arrived(now) - c.pos for c in self._rx)

    def _take(self, now: float, size: int) -> bytes:
        out = bytearray()
        while self._rx and len(out) < size:
            chunk = self._rx[0]
            n = chunk.arrived(now) - chunk.pos
            if n <= 0:
                break
            n = min(n, size - len(out))
            out += chunk.data[chunk.pos : chunk.pos + n]
            chunk.pos += n
            if chunk.pos >= len(chunk.data):
                self._rx.popleft()
            else:
                break
        return bytes(out)

    def _next_event_time(self) -> float:
        robot = self.robot
        assert robot is not None
        times = [float("inf")]
        if self._rx:
            times.append(self._rx[0].next_arrival())
        if self._to_robot:
            times.append(self._to_robot[0][0])
        d = robot.next_deadline()
        if d is not None:
            times.append(d)
        return min(times)

    def _link_dead(self) -> bool:
        robot = self.robot
        return robot is not None and robot.link_down and not self._rx

    # ------------------------------------------------------------ pyserial API

    @property
    def in_waiting(self) -> int:
        if not self.is_open:
            raise PortNotOpenError()
        with self._lock:
            now = self._clock()
            self._advance(now)
            return self._available(now)

    def read(self, size: int = 1) -> bytes:
        if not self.is_open:
            raise PortNotOpenError()
        if self.virtual_clock is not None:
            return self._read_virtual(size, self.virtual_clock)
        out = bytearray()
        timeout = Timeout(self._timeout)  # type: ignore[arg-type]  # None = no timeout; stubs omit it
        with self._lock:
            while len(out) < size:
                if not self.is_open:
                    raise PortNotOpenError()
                if self._gather(self._clock(), out, size):
                    break
                if timeout.expired():
                    break
                wait = self._next_event_time() - self._clock()
                left = timeout.time_left()
                if left is not None:
                    wait = min(wait, left)
                wait = min(wait, 0.25)
                if wait > 0:
                    self._wake.wait(wait)
        return bytes(out)

    def _gather(self, now: float, out: bytearray, size: int) -> bool:
        """Run up to ``now`` and take what arrived; True when the read is over."""
        self._advance(now)
        out += self._take(now, size - len(out))
        if len(out) >= size:
            return True
        if self._link_dead():
            if out:
                return True
            raise SerialException("socket disconnected (the simulated robot dropped the link)")
        return False

    def _read_virtual(self, size: int, clock: VirtualClock) -> bytes:
        """read() on simulated time: jump to the next event instead of waiting."""
        out = bytearray()
        deadline = None if self._timeout is None else clock() + self._timeout
        with self._lock:
            while len(out) < size:
                now = clock()
                if self._gather(now, out, size):
                    break
                if deadline is not None and now >= deadline:
                    break
                upcoming = self._rx[0].end() if self._rx else self._next_event_time()
                if deadline is not None:
                    upcoming = min(upcoming, deadline)
                if upcoming == float("inf"):
                    break  # nothing will ever arrive: do not spin
                clock.advance_to(max(upcoming, now + 1e-9))
        return bytes(out)

    def write(self, data: Any) -> int:
        if not self.is_open:
            raise PortNotOpenError()
        d = to_bytes(data)
        with self._lock:
            now = self._clock()
            self._advance(now)
            if self._link_dead() or (self.robot is not None and self.robot.disconnected):
                raise SerialException("write failed: [Errno 32] Broken pipe (the simulated robot dropped the link)")
            if d:
                start = max(now, self._tx_free)
                arrival = start + self._byte_time() * len(d)
                self._tx_free = arrival
                self._to_robot.append((arrival, self._baudrate, d))
                if arrival <= now:
                    self._advance(now)
        return len(d)

    def flush(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()
        with self._lock:
            if self.virtual_clock is not None and self._to_robot:
                self.virtual_clock.advance_to(self._to_robot[-1][0])
            while self._to_robot and self.is_open:
                wait = self._to_robot[-1][0] - self._clock()
                if wait <= 0:
                    break
                self._wake.wait(wait)
            if self.is_open:
                self._advance(self._clock())

    def reset_input_buffer(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()
        with self._lock:
            now = self._clock()
            self._advance(now)
            self._take(now, 1 << 30)

    def reset_output_buffer(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()
        with self._lock:
            now = self._clock()
            self._advance(now)
            self._to_robot.clear()
            self._tx_free = now

    def _update_break_state(self) -> None:
        if not self.is_open:
            raise PortNotOpenError()

    def _update_rts_state(self) -> None:
        pass

    def _update_dtr_state(self) -> None:
        pass

    @property
    def cts(self) -> bool:
        return True

    @property
    def dsr(self) -> bool:
        return True

    @property
    def ri(self) -> bool:
        return False

    @property
    def cd(self) -> bool:
        return True
