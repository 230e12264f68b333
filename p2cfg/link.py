"""The client end of a P2OS link, over any pyserial URL.

Every transport is opened with :func:`serial.serial_for_url`: a device path
(``/dev/ttyUSB0``, ``COM3``), ``socket://host:port`` (MobileSim/AMRISim, a
serial-to-TCP bridge), ``rfc2217://host:port`` or p2cfg's own ``sim://``
simulator.  The protocol itself is the sans-I/O core in
:mod:`p2cfg.protocol`; this module only moves bytes, keeps time and turns
transport errors into :mod:`p2cfg.errors`.

Typical use::

    with Link("sim://p3dx-sh?name=Rover") as link:
        info = link.connect()
        print(info.identity.name, info.config["TransVelMax"])
"""

from __future__ import annotations

import re
import time
import warnings
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from p2cfg.errors import ConnectionLost, HandshakeError, LinkTimeout, PortOpenError, PortURLError
from p2cfg.protocol import (
    NEED_DATA,
    Command,
    ConfigPacket,
    ConfigReply,
    Connection,
    CorruptFrame,
    Garbage,
    Identity,
    IdentityReply,
    MalformedPacket,
    OtherPacket,
    PacketType,
    Role,
    SendCommand,
    SipReceived,
    SyncEcho,
    command_name,
    packet_type_name,
)
from p2cfg.protocol.connection import CommandReceived, Event
from p2cfg.protocol.framing import _NeedData
from p2cfg.protocol.handshake import AUTO_BAUDS, ClientHandshake, FlushInput, Phase, Send, SetBaud
from p2cfg.text import safe

TraceFn = Callable[[str], None]

#: send PULSE when nothing has been sent for this long (the watchdog is ~2 s)
PULSE_INTERVAL = 0.5
#: the port's read timeout: how long one silent read waits before the deadline is checked
READ_SLICE = 0.02
#: the most one read takes from a ``socket://`` port once a byte has arrived
READ_CHUNK = 4096
#: a refused TCP connection is retried for up to this long (or --timeout, if shorter):
#: AMRISim, MobileSim and some serial-to-TCP bridges stop listening for ~80 ms between clients
REFUSED_RETRY_SECONDS = 1.0
#: the first pause between tries of a refused connection; it doubles up to REFUSED_RETRY_MAX_PAUSE
REFUSED_RETRY_PAUSE = 0.01
REFUSED_RETRY_MAX_PAUSE = 0.16
#: a CONFIG request is re-sent after this long without its answer (or twice the last delay)
CONFIG_RETRY = 0.35
#: at most this many CONFIG requests of one call wait for their replies at once
CONFIG_OUTSTANDING = 2
#: a CONFIG request is taken as lost (its reply, or the request itself, was garbled past
#: recognition) once nothing received answers it this long after it was written: the
#: longer of CONFIG_WINDOW and CONFIG_WINDOW_FACTOR x the slowest of the last replies,
#: at most CONFIG_LOST_AFTER (a 9600-baud line full of SIPs answers within ~2.5 s)
CONFIG_WINDOW = 3.0
CONFIG_WINDOW_FACTOR = 1.5
CONFIG_LOST_AFTER = 10.0


_HOST_PORT = re.compile(r"(?:[A-Za-z0-9][A-Za-z0-9.-]*|\[[0-9A-Fa-f:.]+\]):[0-9]{1,5}")


def normalize_url(url: str) -> str:
    """``HOST:PORT`` (as rosaria and p2os users write it) means ``socket://HOST:PORT``."""
    if "://" not in url and _HOST_PORT.fullmatch(url):
        return "socket://" + url
    return url


def scheme_of(url: str) -> str:
    """``socket``, ``sim``, ``rfc2217``... or ``serial`` for a device path."""
    if "://" in url:
        return url.split("://", 1)[0].lower()
    return "serial"


def has_baud(url: str) -> bool:
    """Whether the transport has a baud rate that the robot must match."""
    return scheme_of(url) not in ("socket",)


@dataclass
class RobotInfo:
    """Who the robot is, and how the connection went."""

    port: str
    baud: int | None
    identity: Identity
    config: ConfigPacket | None
    handshake_seconds: float
    tries: int
    notes: list[str] = field(default_factory=list)
    corrupt_frames: int = 0
    garbage_bytes: int = 0

    @property
    def serial(self) -> str | None:
        value = self.config.get("SerialNumber") if self.config else None
        return str(value) if value is not None else None

    @property
    def firmware(self) -> str | None:
        value = self.config.get("FirmwareVersion") if self.config else None
        return str(value) if value is not None else None

    @property
    def simulator(self) -> tuple[bool, str]:
        """Whether this looks like a simulator rather than a real controller, and why."""
        if scheme_of(self.port) == "sim":
            return True, "p2cfg's embedded simulator (sim:// port)"
        name = self.identity.name
        if name in ("AMRISim", "MobileSim"):
            return True, f"the robot calls itself {name!r}"
        if self.serial == "SIM":
            return True, "serial number 'SIM' (MobileSim/AMRISim)"
        firmware = self.firmware or ""
        if firmware.startswith("SIM") or firmware.startswith("S."):
            return True, f"firmware version {firmware!r} is a simulator's"
        return False, "no simulator markers in SYNC2 or CONFIG"

    @property
    def p2cfg_simulator(self) -> bool:
        """Whether this is p2cfg's own simulator (sim://, or ``p2cfg sim`` over TCP or a pty).

        Told apart from AMRISim/MobileSim (serial number ``SIM``) by its identity:
        serial ``SIMnnnn`` and firmware ``SIM-1.0``.
        """
        if scheme_of(self.port) == "sim":
            return True
        from p2cfg.sim.models import FIRMWARE_VERSION

        return self.firmware == FIRMWARE_VERSION and re.fullmatch(r"SIM\d{4}", self.serial or "") is not None

    def as_dict(self) -> dict[str, Any]:
        sim, why = self.simulator
        return {
            "name": self.identity.name,
            "class": self.identity.robot_class,
            "subclass": self.identity.subclass,
            "serial": self.serial,
            "firmware": self.firmware,
            "port": self.port,
            "baud": self.baud,
            "simulator": sim,
            "simulator_reason": why,
            "config_received": self.config is not None,
            "handshake_seconds": round(self.handshake_seconds, 4),
            "tries": self.tries,
            "corrupt_frames": self.corrupt_frames,
            "garbage_bytes": self.garbage_bytes,
            "notes": list(self.notes),
        }


def describe_event(event: Event) -> str:
    """One line naming a received event, for traces."""
    if isinstance(event, SyncEcho):
        return f"SYNC{event.number} echo"
    if isinstance(event, IdentityReply):
        ident = event.identity
        return (
            f"SYNC2 reply name={safe(ident.name)!s} class={safe(ident.robot_class)} "
            f"subclass={safe(ident.subclass)}"
        )
    if isinstance(event, ConfigReply):
        cfg = event.config
        keys = ("Type", "SubType", "SerialNumber", "Name", "FirmwareVersion", "TransVelMax",
                "RotVelMax")
        shown = " ".join(f"{k}={safe(str(cfg.values[k]))}" for k in keys if k in cfg.values)
        extra = f" ({len(cfg.values)} fields, {len(cfg.absent)} absent)"
        return f"CONFIG {shown}{extra}"
    if isinstance(event, SipReceived):
        sip = event.sip
        f = sip.fields
        return (
            f"SIP{' moving' if sip.moving else ''} x={f.get('x')} y={f.get('y')} th={f.get('th')} "
            f"battery={sip.battery_volts} flags=0x{f.get('flags', 0):04x} sonar={len(sip.sonar)}"
        )
    if isinstance(event, OtherPacket):
        return f"{packet_type_name(event.type)} ({len(event.data)} data bytes)"
    if isinstance(event, MalformedPacket):
        return f"malformed {packet_type_name(event.type)}: {event.reason}"
    if isinstance(event, CorruptFrame):
        return f"corrupt frame ({event.reason})"
    if isinstance(event, Garbage):
        return f"garbage ({len(event.data)} bytes)"
    if isinstance(event, CommandReceived):
        return f"command {command_name(event.command)} {event.arg!r}"
    return type(event).__name__


def _hex(data: bytes, limit: int = 64) -> str:
    text = data[:limit].hex(" ").upper()
    return text + (f" ... (+{len(data) - limit})" if len(data) > limit else "")


class Link:
    """A client connection to one robot over a pyserial URL."""

    def __init__(
        self,
        url: str,
        *,
        baud_rates: list[int] | tuple[int, ...] | None = None,
        timeout: float = 5.0,
        trace: TraceFn | None = None,
        clock: Callable[[], float] = time.monotonic,
        request_config: bool = True,
        log: TraceFn | None = None,
    ) -> None:
        self.url = url = normalize_url(url)
        self.timeout = timeout
        self.trace = trace
        #: where notes for ``-v`` go (retries of a refused connection)
        self.log = log
        self.clock = clock
        self.config_on_connect = request_config
        self.serial_like = has_baud(url)
        #: pyserial's socket handler reports at most 1 byte waiting, whatever has arrived
        self._socket_port = scheme_of(url) == "socket"
        if not self.serial_like:
            self.bauds: tuple[int, ...] = ()
        elif baud_rates:
            self.bauds = tuple(baud_rates)
        else:
            self.bauds = AUTO_BAUDS
        self.auto_baud = self.serial_like and not baud_rates
        self.conn = Connection(Role.HOST)
        self.port: Any = None
        self.info: RobotInfo | None = None
        self._last_send = 0.0
        self._pending: list[Event] = []
        #: CONFIG requests written and not yet answered: (number, when), oldest first
        self._config_asked: deque[tuple[int, float]] = deque()
        self._config_count = 0
        #: the count and type bytes of a good CONFIG reply (to know a garbled one)
        self._config_header = b""
        #: how long the last CONFIG reply took at least (from the newest request written
        #: before it came: a busy 9600-baud line takes seconds); sets the resend wait
        self._config_lag = 0.0
        #: how long the last CONFIG replies took at most (from the request they were
        #: matched to); sets how long an unanswered request may still be answered
        self._config_lags: deque[float] = deque(maxlen=8)
        #: when the last read began: every byte that had arrived by then has been read
        self._read_began: float | None = None
        #: until when a refused or reset-before-reply TCP connection is tried again
        self._retry_until: float | None = None
        #: bytes written and read so far (for benchmarks and traces)
        self.bytes_out = 0
        self.bytes_in = 0

    # ------------------------------------------------------------ open/close

    def open(self) -> None:
        import serial

        from p2cfg.sim import install

        install()
        _check_address(self.url)
        try:
            port = serial.serial_for_url(_bounded_url(self.url, self.timeout), do_not_open=True)
        except ValueError as exc:
            raise PortURLError(
                f"cannot open {self.url!r}: {exc}",
                hint="use a device path (/dev/ttyUSB0, COM3), socket://HOST:PORT, "
                "rfc2217://HOST:PORT or sim://MODEL",
            ) from exc
        except serial.SerialException as exc:
            raise PortOpenError(f"cannot open {self.url!r}: {exc}") from exc
        if self.bauds:
            port.baudrate = self.bauds[0]
        port.timeout = READ_SLICE
        if scheme_of(self.url) != "rfc2217":  # pyserial's rfc2217 cannot: NotImplementedError
            port.write_timeout = max(1.0, self.timeout)
        if isinstance(port, serial.Serial) and hasattr(port, "exclusive"):
            try:
                port.exclusive = True
            except (ValueError, AttributeError):  # pragma: no cover - platform dependent
                pass
        self._open_port(port)
        self.port = port
        clock = getattr(port, "virtual_clock", None)
        if clock is not None:  # a simulated port on simulated time: keep time by it
            self.clock = clock

    def _open_port(self, port: Any) -> None:
        """Open ``port``; a refused TCP connection is retried with a short backoff.

        The retry bound is min(REFUSED_RETRY_SECONDS, timeout): long enough for a
        server that re-listens between clients, short enough that nothing
        listening at all is reported at once.
        """
        import serial

        start = self.clock()
        if self._retry_until is None:  # one bound per Link, reconnects included
            self._retry_until = start + min(REFUSED_RETRY_SECONDS, self.timeout)
        until = self._retry_until
        pause = REFUSED_RETRY_PAUSE
        tries = 0
        while True:
            tries += 1
            try:
                with warnings.catch_warnings():
                    # pyserial's rfc2217 reader thread uses the deprecated setDaemon()
                    warnings.simplefilter("ignore", DeprecationWarning)
                    port.open()
            except (serial.SerialException, OSError, ValueError) as exc:
                if scheme_of(self.url) == "sim":  # in-process: only the URL can be wrong
                    raise PortURLError(
                        f"cannot open {self.url}: {_open_reason(self.url, exc)}",
                        hint="check the sim:// URL: sim://MODEL?name=NAME&flash=FILE&fault=SPEC... "
                        "('p2cfg sim --help' and the README list models, options and faults)",
                    ) from exc
                left = until - self.clock()
                if not (_refused(exc) and scheme_of(self.url) in ("socket", "rfc2217") and left > 0):
                    spent = "" if tries == 1 else f" ({tries} tries in {self.clock() - start:.2f} s)"
                    raise PortOpenError(
                        f"cannot open {self.url}: {_open_reason(self.url, exc)}{spent}",
                        hint=_open_hint(self.url, exc),
                    ) from exc
                if tries == 1 and self.log:
                    self.log(f"note: {self.url}: connection refused; retrying for up to {left:.2g} s "
                             "(some servers stop listening briefly between clients)")
                time.sleep(min(pause, left))
                pause = min(pause * 2, REFUSED_RETRY_MAX_PAUSE)
                continue
            if tries > 1 and self.log:
                self.log(f"note: {self.url}: connected after {tries} tries in "
                         f"{self.clock() - start:.2f} s")
            return

    def close(self) -> None:
        """Send CLOSE if connected, then close the port.  Safe to call twice."""
        port = self.port
        if port is None:
            return
        self.port = None
        try:
            if self.conn.connected:
                self._write(SendCommand(Command.CLOSE, 1), port)
                try:
                    port.flush()
                except Exception:  # noqa: BLE001 - closing anyway
                    pass
        except Exception:  # noqa: BLE001 - never let close mask the real error
            pass
        finally:
            try:
                _close_port(port)
            except Exception:  # noqa: BLE001
                pass

    def __enter__(self) -> Link:
        if self.port is None:
            self.open()
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    # ------------------------------------------------------------ bytes

    def _write(self, cmd: SendCommand, port: Any = None, data: bytes | None = None) -> None:
        import serial

        port = port or self.port
        if port is None:
            raise ConnectionLost("the link is closed")
        if data is None:
            data = self.conn.send(cmd)
        try:
            port.write(data)
            self.bytes_out += len(data)
            if cmd.command == Command.CONFIG:
                self._config_count += 1
                self._config_asked.append((self._config_count, self.clock()))
        except serial.SerialTimeoutException as exc:
            raise LinkTimeout(f"writing to {self.url} timed out") from exc
        except (serial.SerialException, OSError) as exc:
            raise ConnectionLost(f"the link to {self.url} failed while writing: {exc}") from exc
        finally:  # traced after the write: a failing trace never keeps a command (E_STOP) back
            if self.trace:
                name = command_name(cmd.command, connected=self.conn.connected or cmd.arg is not None)
                arg = "" if cmd.arg is None else f" {cmd.arg!r}"
                self._trace(f"> {name}{arg}  [{_hex(data)}]")
        self._last_send = self.clock()

    def _trace(self, line: str) -> None:
        """One trace line; a trace that fails (a closed stderr, a raising callback) is dropped
        from then on, so it cannot stop a write or a read."""
        trace = self.trace
        if trace is None:
            return
        try:
            trace(line)
        except Exception:  # noqa: BLE001 - any failure of the caller's trace: stop tracing
            self.trace = None

    def _set_baud(self, rate: int) -> None:
        import serial

        if self.port.baudrate == rate:
            return
        if self.trace:
            self._trace(f"= baud {rate}")
        try:
            # let bytes already written leave at the old rate before the UART changes speed
            self.port.flush()
            self.port.baudrate = rate
        except (serial.SerialException, OSError, ValueError) as exc:
            raise ConnectionLost(f"cannot set {self.url} to {rate} baud: {exc}") from exc

    def _flush_input(self) -> None:
        import serial

        try:
            self.port.reset_input_buffer()
        except (serial.SerialException, OSError) as exc:
            raise ConnectionLost(f"the link to {self.url} failed: {exc}") from exc

    def _read(self, until: float) -> bytes:
        import serial

        port = self.port
        if port is None:
            raise ConnectionLost("the link is closed")
        # The port's timeout stays at READ_SLICE: changing it makes pyserial reprogram a real
        # serial port (tcsetattr) on every read, which some USB adapters take badly.  A read
        # returns as soon as a byte arrives; the slice only bounds a silent wait.
        began = self.clock()
        if self._read_began is not None:
            self._expire_config(self._read_began)
        self._read_began = began
        data = b""
        try:
            while True:
                data = port.read(1)
                if data:
                    data += self._drain(port)
                    break
                if self.clock() >= until:
                    break
        except (serial.SerialException, OSError) as exc:
            raise ConnectionLost(f"the link to {self.url} failed while reading: {exc}") from exc
        self.bytes_in += len(data)
        return bytes(data)

    def _drain(self, port: Any) -> bytes:
        """What has arrived after a first byte, without waiting for more.

        ``in_waiting`` is exact for serial devices, ``rfc2217://`` and ``sim://``,
        but pyserial's ``socket://`` handler answers 1 for any readable socket,
        so there a whole frame took a read per byte pair.  A socket port reads
        what is there with a zero timeout instead (setting a socket port's
        timeout reconfigures nothing).
        """
        if self._socket_port:
            port.timeout = 0
            try:
                return port.read(READ_CHUNK)
            finally:
                port.timeout = READ_SLICE
        waiting = port.in_waiting
        return port.read(waiting) if waiting else b""

    def _events(self, data: bytes) -> list[Event]:
        return [event for event, _ in self._numbered_events(data)]

    def _numbered_events(self, data: bytes) -> list[tuple[Event, int]]:
        """The events in ``data``; each CONFIG reply with the number of the request it answers.

        The robot answers CONFIG requests in order, one reply each, so a reply answers
        the oldest request still waiting (see :meth:`_answered`).  0: a reply to no
        known request.
        """
        self.conn.receive_data(data)
        out: list[tuple[Event, int]] = []
        while True:
            event = self.conn.next_event()
            if event is NEED_DATA:
                return out
            assert not isinstance(event, _NeedData)
            if self.trace:
                wire = (
                    event.wire
                    if isinstance(event, CorruptFrame)
                    else event.data
                    if isinstance(event, Garbage)
                    else self.conn.last_wire
                )
                self._trace(f"< {describe_event(event)}  [{_hex(wire)}]")
            out.append((event, self._answered() if self._answers_config(event) else 0))

    def _answers_config(self, event: Event) -> bool:
        """A CONFIG reply, or a frame the line garbled that had a CONFIG reply's header:
        its request will not be answered again.  The header is the count and type bytes
        of the last good reply; before one came, the type byte (0x20) alone."""
        if isinstance(event, ConfigReply):
            self._config_header = self.conn.last_wire[2:4]
            return True
        if not isinstance(event, CorruptFrame) or len(event.wire) < 4:
            return False
        if self._config_header:
            return event.wire[2:4] == self._config_header
        return event.wire[3] == PacketType.CONFIG

    def _answered(self) -> int:
        """A CONFIG reply (or a garbled one) came: the number of the request it answers.

        The oldest request still waiting: the robot answers in order, and a request
        whose reply was lost is dropped only once no reply to it can still come
        (:meth:`_expire_config`), so a reply is never matched to a request newer than
        its own: at worst to an older one, which costs a resend, never a stale answer.
        """
        asked = self._config_asked
        if not asked:
            return 0
        now = self.clock()
        number, when = asked.popleft()
        self._config_lags.append(now - when)
        self._config_lag = now - (asked[-1][1] if asked else when)
        return number

    def config_window(self) -> float:
        """How long after a CONFIG request was written its reply may still come."""
        slowest = max(self._config_lags, default=0.0)
        return min(CONFIG_LOST_AFTER, max(CONFIG_WINDOW, CONFIG_WINDOW_FACTOR * slowest))

    def _expire_config(self, read_by: float) -> None:
        """Drop the requests whose reply would have come by ``read_by`` (every byte that
        had arrived by then has been read and matched): their reply was lost.

        Time spent not reading does not count: a reply that came while nobody read
        is still in the port's buffer, and is matched to its request when read.
        """
        asked = self._config_asked
        window = self.config_window()
        while asked and asked[0][1] + window < read_by:
            asked.popleft()

    # ------------------------------------------------------------ handshake

    def connect(self) -> RobotInfo:
        """Run the handshake; return who the robot is.  Raises HandshakeError.

        A TCP server that resets the connection before sending a byte (a server
        closing its listening socket between clients, as AMRISim does, resets
        connections still waiting in its backlog) is reconnected, within the
        same bound as a refused connection.
        """
        if self.port is None:
            self.open()
        while True:
            try:
                return self._handshake()
            except _ResetBeforeReply:
                if self.log:
                    self.log(f"note: {self.url}: the server reset the connection before answering; "
                             "connecting again")
                self._reopen()

    def _reopen(self) -> None:
        port, self.port = self.port, None
        try:
            _close_port(port)
        except Exception:  # noqa: BLE001 - opening a new one anyway
            pass
        self.conn = Connection(Role.HOST)
        self._config_asked.clear()
        self._read_began = None
        self.open()

    def _reset_before_reply(self) -> bool:
        """A TCP link lost before the robot sent a byte, within the retry bound: the server
        reset it (on our first write or read), so connecting again may work."""
        return (self.bytes_in == 0 and scheme_of(self.url) in ("socket", "rfc2217")
                and self.clock() < (self._retry_until or 0.0))

    def _handshake(self) -> RobotInfo:
        start = self.clock()
        hs = ClientHandshake(
            self.conn,
            now=start,
            deadline=start + self.timeout,
            bauds=self.bauds or None,
            auto_baud=self.auto_baud,
            request_config=self.config_on_connect,
        )
        actions = hs.start(start)
        while True:
            for action in actions:
                if isinstance(action, Send):
                    try:
                        self._write(action.command, data=action.data)
                    except ConnectionLost as exc:
                        if self._reset_before_reply():
                            raise _ResetBeforeReply(str(exc)) from exc
                        raise
                elif isinstance(action, SetBaud):
                    self._set_baud(action.rate)
                elif isinstance(action, FlushInput):
                    self._flush_input()
            actions = []
            if hs.finished:
                break
            try:
                data = self._read(hs.wait_until)
            except ConnectionLost as exc:
                if self._reset_before_reply():
                    raise _ResetBeforeReply(str(exc)) from exc
                tries = hs.attempts.tries
                raise HandshakeError(
                    f"{exc} (after {tries} {'try' if tries == 1 else 'tries'}; received: "
                    f"{self._received(hs)})",
                    hint="the robot or the bridge closed the connection; check that nothing else "
                    "is connected to it and try again",
                ) from exc
            now = self.clock()
            for event in self._events(data):
                actions += hs.on_event(event, now)
                if hs.finished:
                    break
            if not actions and not hs.finished and now >= hs.wait_until:
                actions = hs.on_timeout(now)
        elapsed = self.clock() - start
        if hs.identity is None:
            raise HandshakeError(self._failure_message(hs, elapsed), hint=self._failure_hint(hs))
        notes = list(dict.fromkeys(hs.attempts.notes))
        self.info = RobotInfo(
            port=self.url,
            baud=hs.baud,
            identity=hs.identity,
            config=hs.config,
            handshake_seconds=elapsed,
            tries=hs.attempts.tries,
            notes=notes,
            corrupt_frames=self.conn.corrupt_frames,
            garbage_bytes=self.conn.garbage_bytes,
        )
        return self.info

    def _received(self, hs: ClientHandshake) -> str:
        """What came before the link dropped: the replies the handshake got, a partial packet."""
        seen = []
        done = 3 if hs.identity is not None else hs.expecting if hs.phase is Phase.SYNC else 0
        if done:
            names = [f"SYNC{n}" for n in range(done)]
            listed = ", ".join(names[:-1]) + " and " + names[-1] if done > 1 else names[0]
            seen.append(f"the {listed} repl{'ies' if done > 1 else 'y'}")
        pending = self.conn.pending_bytes
        if pending:
            what = " of a CONFIG reply" if hs.phase is Phase.CONFIG else ""
            seen.append(f"the first {pending} bytes{what}")
        summary = hs.attempts.summary()
        if summary != "nothing":
            seen.append(summary)
        if self.bytes_in and seen:
            seen.append(f"{self.bytes_in} bytes in all")
        return ", ".join(seen) if seen else (f"{self.bytes_in} bytes" if self.bytes_in else "nothing")

    def _failure_message(self, hs: ClientHandshake, elapsed: float | None = None) -> str:
        """What failed; ``elapsed``: how long the handshake took (the timeout, if it ran out)."""
        a = hs.attempts
        where = f"port {self.url}"
        if self.bauds:
            where += " at " + ", ".join(str(b) for b in (a.bauds_tried or self.bauds[:1])) + " baud"
        failure = hs.failure or "failed"
        if "tries" not in failure:
            failure += f" after {a.tries} tries"
        spent = self.timeout if elapsed is None or failure.startswith("timed out") else elapsed
        return (f"no robot connection on {where}: handshake {failure} in {spent:.3g} s; "
                f"received: {a.summary()}")

    def _failure_hint(self, hs: ClientHandshake) -> str:
        a = hs.attempts
        if (a.garbage_bytes and not a.corrupt and not a.wrong_replies and not a.late
                and not self.serial_like):
            return ("bytes arrived but no P2OS packets: a TCP link has no baud rate, so something "
                    "other than a robot answers there; check the host and port (MobileSim/AMRISim "
                    "listen on 8101)")
        if a.garbage_bytes and not a.corrupt and not a.wrong_replies and not a.late:
            return ("bytes arrived but no packets: usually a baud-rate mismatch; try --baud auto "
                    "or the robot's HostBaud (9600 by default)")
        if a.corrupt:
            return ("packets arrived with bad checksums: a noisy line or a flaky USB-serial "
                    "adapter; try a shorter cable, another adapter, or a lower --baud")
        if a.late:
            own = (" (so the SIPs came from this handshake's own earlier tries, not another "
                   "client)" if a.sips else "")
            return (f"the robot answers late (up to {a.latency:.2g} s){own}: give a longer "
                    "--timeout; check the line or bridge for what delays it")
        if a.sips:
            return ("the robot kept streaming SIPs after CLOSE: another client may still be "
                    "connected; stop it, or power-cycle the controller")
        if a.echoes >= 3 or (a.echoes and a.echoes * 2 >= a.wrong_replies):
            return ("the replies to SYNC2 were SYNC2 itself, as sent, with no name: the port is "
                    "probably looped back (TX joined to RX, a loopback plug) or an echo server "
                    "answers there; check the cable and the port")
        if a.wrong_replies:
            return "the robot answered with the wrong packets: is this a P2OS/AROS/ARCOS robot?"
        if self.serial_like:
            return ("nothing answered: check the cable goes to the robot's HOST (not AUX) serial "
                    "port, that the controller is powered, and that no other program holds the port")
        return ("nothing answered: check the host and port (MobileSim/AMRISim listen on 8101), and "
                "that the simulator or bridge is running")

    # ------------------------------------------------------------ session

    def send(self, command: int, arg: int | bytes | None = None, *, nul: bool = False) -> None:
        """Send one client command."""
        self._write(SendCommand(command, arg, nul))

    def keepalive(self) -> None:
        """PULSE if nothing was sent recently, so the watchdog stays quiet."""
        if self.conn.connected and self.clock() - self._last_send >= PULSE_INTERVAL:
            self.send(Command.PULSE)

    def events(self, duration: float) -> Iterator[Event]:
        """Events arriving over the next ``duration`` seconds (pulsing as needed)."""
        end = self.clock() + duration
        while self._pending:
            yield self._pending.pop(0)
        while True:
            now = self.clock()
            if now >= end:
                return
            self.keepalive()
            data = self._read(min(end, now + PULSE_INTERVAL / 2))
            yield from self._events(data)

    def wait_for(self, predicate: Callable[[Event], bool], timeout: float, what: str) -> Event:
        """The first event matching ``predicate`` within ``timeout`` seconds."""
        for event in self.events(timeout):
            if predicate(event):
                return event
        raise LinkTimeout(f"no {what} from the robot within {timeout:g} s")

    def request_config(self, timeout: float = 2.0, retry: float = CONFIG_RETRY) -> ConfigPacket:
        """Ask for CONFIG and return the robot's answer to this request.

        A reply is matched to the oldest request still waiting (the robot answers in
        order), and one matched to a request written before this call (a late answer
        to an earlier call, or the extra answer to a request re-sent) is discarded,
        never returned.  Asked again at once when every request of this call is
        answered garbled or taken as lost, and when none was answered within
        ``retry`` s or twice the last reply's delay, whichever is longer; at most
        CONFIG_OUTSTANDING requests of a call wait at once (on a busy line every
        extra request queues one more reply ahead of the next answer).  Other
        events are dropped.
        """
        first = self._config_count + 1
        end = self.clock() + timeout
        # at least two resends within the timeout, however late the robot answers
        wait = min(max(retry, 2 * self._config_lag), max(retry, timeout / 3))
        resend = self.clock()
        while True:
            now = self.clock()
            if now >= end:
                raise LinkTimeout(f"the robot did not send CONFIG within {timeout:g} s")
            mine = sum(1 for number, _ in self._config_asked if number >= first)
            if mine == 0 or (now >= resend and mine < CONFIG_OUTSTANDING):
                self.send(Command.CONFIG, 1)
                resend = now + wait
            else:
                self.keepalive()
            until = min(end, now + PULSE_INTERVAL / 2)
            data = self._read(min(until, resend) if resend > now else until)
            for event, answers in self._numbered_events(data):
                if answers >= first and isinstance(event, ConfigReply):
                    return event.config


def _close_port(port: Any) -> None:
    """Close a port; a ``socket://`` one without pyserial's fixed 0.3 s sleep.

    pyserial's socket handler sleeps 0.3 s after closing "in case of quick
    reconnects"; p2cfg has already sent CLOSE and waits for nothing, so it
    closes the socket itself and marks the port closed.
    """
    import socket

    sock = getattr(port, "_socket", None)
    if type(port).__module__.endswith("protocol_socket") and sock is not None:
        try:
            sock.shutdown(socket.SHUT_RDWR)
        except OSError:
            pass
        sock.close()
        port._socket = None
        port.is_open = False
        return
    port.close()


class _ResetBeforeReply(Exception):
    """The TCP server closed the connection before sending a byte (caught by connect, which
    connects again; never leaves the module)."""


def _check_address(url: str) -> None:
    """A socket:// or rfc2217:// URL names a host and a port 1..65535 (pyserial's own
    message for a bad one is a broken format string)."""
    if scheme_of(url) not in ("socket", "rfc2217"):
        return
    from urllib.parse import urlsplit

    parts = urlsplit(url)
    try:
        port = parts.port
    except ValueError:
        port = -1
    if not parts.hostname or port is None or not 1 <= port <= 65535:
        raise PortURLError(
            f"{url}: expected {scheme_of(url)}://HOST:PORT with a port 1..65535",
            hint="for example socket://127.0.0.1:8101 (or just 127.0.0.1:8101)",
        )


def _bounded_url(url: str, timeout: float) -> str:
    """``url`` with pyserial's own network timeouts bounded by ``timeout``.

    pyserial's rfc2217 client waits up to 3 s (its ``timeout`` URL option) for
    the Telnet/RFC 2217 negotiation and for each port setting; without this a
    server that accepts and never negotiates costs 3 s or more whatever
    --timeout says.  A ``timeout=`` already in the URL is kept.
    """
    if scheme_of(url) != "rfc2217":
        return url
    from urllib.parse import parse_qs, urlsplit

    if "timeout" in parse_qs(urlsplit(url).query):
        return url
    return url + ("&" if "?" in url else "?") + f"timeout={timeout:g}"


def _refused(exc: BaseException) -> bool:
    """Whether opening failed because the TCP connection was refused (nobody listening) or
    reset while it was made (a listener that closed with the connection in its backlog, as a
    server does between clients)."""
    seen: BaseException | None = exc
    for _ in range(4):
        if seen is None:
            break
        if isinstance(seen, (ConnectionRefusedError, ConnectionResetError)):
            return True
        seen = seen.__cause__ or seen.__context__
    text = str(exc).lower()
    return "connection refused" in text or "connection reset by peer" in text


def _open_reason(url: str, exc: BaseException) -> str:
    """pyserial's open error without its repeated "could not open port URL:" and errno tags."""
    text = re.sub(r"\[Errno -?\d+\] ", "", str(exc))
    if "does not seem to support RFC2217" in text:
        return "the server accepted the connection but did not negotiate RFC 2217 in time"
    if "does not accept parameter change (RFC2217)" in text:
        return "the RFC 2217 server did not accept the port settings (baud rate) in time"
    prefix = f"could not open port {url}: "
    if text.lower().startswith(prefix.lower()):
        text = text[len(prefix):]
    text = re.sub(r"^(.*): '" + re.escape(url) + "'$", r"\1", text)
    return text.strip() or type(exc).__name__


def _open_hint(url: str, exc: BaseException) -> str:
    text = str(exc).lower()
    if "permission" in text:
        return ("permission denied: add yourself to the port's group (often 'dialout': "
                "sudo usermod -aG dialout $USER, then log in again)")
    if "busy" in text or "exclusive" in text or "lock" in text:
        return "another program has the port open (ARIA, rosaria, a terminal?); close it first"
    if "inappropriate ioctl" in text or "not a tty" in text:
        return "that is not a serial device: give the robot's port (/dev/ttyUSB0, /dev/ttyS0, COM3)"
    if "rfc2217" in text:
        return ("is it an RFC 2217 server (ser2net with rfc2217, pyserial's rfc2217_server)? "
                "For a raw TCP bridge or a simulator use socket://HOST:PORT")
    if "refused" in text or "timed out" in text or "unreachable" in text:
        return "nothing listens there: is the simulator or bridge running on that host and port?"
    if scheme_of(url) in ("socket", "rfc2217") and (
            "name or service not known" in text or "nodename nor servname" in text
            or "name resolution" in text or "getaddrinfo" in text):
        return "the host name cannot be resolved: check its spelling, or give its IP address"
    if "is a directory" in text:
        return "that is a directory: give the robot's serial device (/dev/ttyUSB0, /dev/ttyS0, COM3)"
    if "no such file" in text or "could not open" in text or "not found" in text:
        return "the device does not exist: is the adapter plugged in? list ports with 'python -m serial.tools.list_ports'"
    return "check the port URL"


def identify_robot(
    url: str,
    *,
    baud_rates: list[int] | None = None,
    timeout: float = 5.0,
    trace: TraceFn | None = None,
    log: TraceFn | None = None,
) -> RobotInfo:
    """Connect, read the identity and CONFIG, close.  The library call behind ``identify``."""
    with Link(url, baud_rates=baud_rates, timeout=timeout, trace=trace, log=log) as link:
        return link.connect()
