"""The connection state machine, one engine for both ends.

``Connection(Role.HOST)`` is the client (p2cfg talking to a robot);
``Connection(Role.ROBOT)`` is the controller (p2cfg's simulator).  Both use
the same framing, the same transition table and the same events; only the
meaning of a packet's first byte differs (a command number client to robot,
a packet type robot to client).

Theory of operation:

* :meth:`Connection.receive_data` buffers bytes; :meth:`Connection.next_event`
  returns one event at a time, or ``NEED_DATA``.
* :meth:`Connection.send` takes an outgoing event and returns the bytes to
  write.
* Both directions drive the same table, :data:`TRANSITIONS`, keyed by
  (state, exchange).  An *exchange* is the protocol step both ends see: the
  host sees the robot's echo of SYNC0, the robot sees the host's SYNC0 and
  echoes it; either way the session moves from NOCONN to SYNCED0.
* Nothing here reads a clock, sleeps or does I/O.  Callers that need time
  (retries, the SIP cycle, the watchdog) pass ``now`` in.
"""

from __future__ import annotations

from dataclasses import dataclass
from enum import Enum

from p2cfg.errors import LocalProtocolError, RemoteProtocolError
from p2cfg.protocol.commands import CommandArgs, IntOrBytes, decode_command, encode_command
from p2cfg.protocol.framing import (
    NEED_DATA,
    CorruptFrame,
    Frame,
    FrameDecoder,
    Garbage,
    _NeedData,
    encode_frame,
)
from p2cfg.protocol.packets import (
    ConfigPacket,
    Identity,
    Sip,
    build_identity,
    parse_config,
    parse_identity,
    parse_sip,
)


class Role(Enum):
    HOST = "host"
    ROBOT = "robot"


class State(Enum):
    NOCONN = "noconn"  # waiting for SYNC0
    SYNCED0 = "synced0"  # SYNC0 exchanged, expecting SYNC1
    SYNCED1 = "synced1"  # SYNC1 exchanged, expecting SYNC2
    READY = "ready"  # identity sent/received; servers not open yet
    OPEN = "open"  # servers open: SIPs flow


class Exchange(Enum):
    SYNC0 = "sync0"
    SYNC1 = "sync1"
    SYNC2 = "sync2"
    OPEN = "open"
    CLOSE = "close"
    RESET = "reset"  # sync error, controller reset, or a restart of the handshake


#: (state, exchange) -> next state.  Pairs not listed leave the state alone.
TRANSITIONS: dict[tuple[State, Exchange], State] = {
    (State.NOCONN, Exchange.SYNC0): State.SYNCED0,
    (State.SYNCED0, Exchange.SYNC1): State.SYNCED1,
    (State.SYNCED1, Exchange.SYNC2): State.READY,
    (State.READY, Exchange.OPEN): State.OPEN,
    (State.READY, Exchange.CLOSE): State.NOCONN,
    (State.OPEN, Exchange.CLOSE): State.NOCONN,
    (State.SYNCED0, Exchange.SYNC0): State.SYNCED0,  # a repeated SYNC0
}
for _state in State:
    TRANSITIONS[(_state, Exchange.RESET)] = State.NOCONN

#: which sync number a state expects next (before the session is ready)
EXPECTED_SYNC = {State.NOCONN: 0, State.SYNCED0: 1, State.SYNCED1: 2}
_SYNC_EXCHANGE = (Exchange.SYNC0, Exchange.SYNC1, Exchange.SYNC2)


# ---------------------------------------------------------------- events


@dataclass(frozen=True)
class SyncEcho:
    """The robot's echo of SYNC0 or SYNC1 (host role), or our echo (robot role)."""

    number: int


@dataclass(frozen=True)
class IdentityReply:
    """The SYNC2 reply: the robot's name, class and subclass."""

    identity: Identity


@dataclass(frozen=True)
class ConfigReply:
    config: ConfigPacket


@dataclass(frozen=True)
class SipReceived:
    sip: Sip


@dataclass(frozen=True)
class OtherPacket:
    """Any other robot packet, by type code."""

    type: int
    data: bytes


@dataclass(frozen=True)
class MalformedPacket:
    """A packet whose checksum verified but whose contents do not parse."""

    type: int
    data: bytes
    reason: str


@dataclass(frozen=True)
class CommandReceived:
    """A client command, as the robot sees it (robot role).

    ``sync`` is set while the session is not ready: then 0/1/2 are SYNC0/1/2,
    otherwise PULSE/OPEN/CLOSE.
    """

    command: int
    arg: IntOrBytes
    sync: bool = False
    raw: bytes = b""


@dataclass(frozen=True)
class SendCommand:
    """Outgoing client command (host role)."""

    command: int
    arg: IntOrBytes = None
    nul: bool = False


@dataclass(frozen=True)
class SendPacket:
    """Outgoing robot packet (robot role): type byte + data."""

    type: int
    data: bytes = b""


Event = (
    SyncEcho
    | IdentityReply
    | ConfigReply
    | SipReceived
    | OtherPacket
    | MalformedPacket
    | CommandReceived
    | CorruptFrame
    | Garbage
)


class Connection:
    """A P2OS session in one role.  Sans-I/O: bytes in, events out, bytes out."""

    def __init__(self, role: Role) -> None:
        self.role = role
        self.state = State.NOCONN
        self._decoder = FrameDecoder()
        # statistics, for traces and error messages
        self.frames_in = 0
        self.frames_out = 0
        self.corrupt_frames = 0
        self.garbage_bytes = 0
        #: the wire bytes of the last frame returned by next_event (for traces)
        self.last_wire = b""

    # ------------------------------------------------------------ state

    def _advance(self, exchange: Exchange) -> None:
        self.state = TRANSITIONS.get((self.state, exchange), self.state)

    def reset(self) -> None:
        """Back to NOCONN (a restarted handshake, or a reset controller)."""
        self._advance(Exchange.RESET)

    @property
    def connected(self) -> bool:
        """True once the handshake is complete (READY or OPEN)."""
        return self.state in (State.READY, State.OPEN)

    # ------------------------------------------------------------ receiving

    def receive_data(self, data: bytes) -> None:
        self._decoder.feed(data)

    @property
    def pending_bytes(self) -> int:
        """Bytes received and held waiting for the rest of a packet."""
        return self._decoder.pending

    def discard_input(self) -> bytes:
        """Forget buffered input (the port was flushed)."""
        return self._decoder.clear()

    def next_event(self) -> Event | _NeedData:
        item = self._decoder.next()
        if item is NEED_DATA:
            return NEED_DATA
        if isinstance(item, Garbage):
            self.garbage_bytes += len(item.data)
            return item
        if isinstance(item, CorruptFrame):
            self.corrupt_frames += 1
            return item
        assert isinstance(item, Frame)
        self.frames_in += 1
        self.last_wire = item.wire
        if self.role is Role.HOST:
            return self._robot_packet(item)
        return self._client_command(item)

    def _robot_packet(self, frame: Frame) -> Event:
        t, data = frame.type, frame.data
        if not self.connected and t in (0, 1) and not data:
            if EXPECTED_SYNC.get(self.state) == t:
                self._advance(_SYNC_EXCHANGE[t])
            return SyncEcho(t)
        if t == 2 and not self.connected:
            try:
                identity = parse_identity(data)
            except RemoteProtocolError as exc:
                return MalformedPacket(t, data, str(exc))
            if self.state is State.SYNCED1:
                self._advance(Exchange.SYNC2)
            return IdentityReply(identity)
        if t == 0x20:
            return ConfigReply(parse_config(data))
        if t in (0x32, 0x33):
            return SipReceived(parse_sip(t, data))
        return OtherPacket(t, data)

    def _client_command(self, frame: Frame) -> Event:
        decoded: CommandArgs = decode_command(frame.body)
        cmd = decoded.command
        if not self.connected and cmd in (0, 1, 2):
            # the robot echoes as it receives: the exchange happens here
            return CommandReceived(cmd, decoded.arg, True, decoded.raw)
        if cmd == 1 and self.state is State.READY:
            self._advance(Exchange.OPEN)
        elif cmd == 2:
            self._advance(Exchange.CLOSE)
        return CommandReceived(cmd, decoded.arg, False, decoded.raw)

    # ------------------------------------------------------------ sending

    def send(self, event: SendCommand | SendPacket | SyncEcho | IdentityReply) -> bytes:
        if self.role is Role.HOST:
            if not isinstance(event, SendCommand):
                raise LocalProtocolError(f"a host cannot send {type(event).__name__}")
            body = encode_command(event.command, event.arg, nul=event.nul)
            if self.connected:
                if event.command == 1 and self.state is State.READY:
                    self._advance(Exchange.OPEN)
                elif event.command == 2:
                    self._advance(Exchange.CLOSE)
            self.frames_out += 1
            return encode_frame(body)
        # robot role
        if isinstance(event, SyncEcho):
            if event.number not in (0, 1):
                raise LocalProtocolError("only SYNC0 and SYNC1 are echoed")
            self._advance(_SYNC_EXCHANGE[event.number])
            self.frames_out += 1
            return encode_frame(bytes((event.number,)))
        if isinstance(event, IdentityReply):
            self._advance(Exchange.SYNC2)
            self.frames_out += 1
            return encode_frame(b"\x02" + build_identity(event.identity))
        if isinstance(event, SendPacket):
            self.frames_out += 1
            return encode_frame(bytes((event.type,)) + event.data)
        raise LocalProtocolError(f"a robot cannot send {type(event).__name__}")
