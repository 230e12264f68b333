"""The client's connection procedure, as a sans-I/O policy object.

:class:`ClientHandshake` decides what to send and when; the link (or a test)
performs its actions, feeds it events and calls it when its deadline
passes.  It follows the procedure ARIA, Player and the robot manuals
describe:

1. SYNC0, SYNC1, SYNC2, each answered by the robot before the next is sent
   (no fixed sleeps: a reply triggers the next step at once).
2. A robot that answers with SIPs is still connected from an earlier client:
   send CLOSE (again for every further SIP), wait until it falls quiet, flush
   and start again.
3. A wrong echo or an unexpected packet restarts the handshake at SYNC0.
4. A reply that answers an earlier try (it came after that try timed out)
   is late, not wrong: it is not acted on, and the wait for replies grows to
   the robot's latency (at most MAX_REPLY_TIMEOUT).  A try that timed out in
   silence is started again without flushing, so a late reply arriving at
   that moment keeps its first bytes.
5. Silence: with several baud rates (``--baud auto``) move on to the next
   rate after two silent tries, unless a valid frame came at this rate; garbage
   soon after leaving a rate is taken as that rate's late reply (sent at that
   rate, heard at this one): back to it, once, waiting as long as it took; with
   one rate on a serial line, send CLOSE at
   every other rate after the second silent try (a robot left at another
   rate by HOSTBAUD), and OPEN after the fourth (a robot connected but not
   open, as ARIA does to "dislodge" it).
6. After the SYNC2 reply: OPEN, then a CONFIG request, re-sent every
   ``config_retry`` seconds, for at most ``config_timeout`` seconds.  A
   robot without CONFIG (old PSOS firmware) is still identified.

Every wait has a deadline; the whole procedure ends by ``deadline``.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

from p2cfg.protocol.commands import Command
from p2cfg.protocol.connection import (
    ConfigReply,
    Connection,
    Event,
    IdentityReply,
    MalformedPacket,
    OtherPacket,
    SendCommand,
    SipReceived,
    SyncEcho,
)
from p2cfg.protocol.framing import CorruptFrame, Garbage
from p2cfg.protocol.packets import ConfigPacket, Identity

#: the order ``--baud auto`` tries, as p2cfg documents it
AUTO_BAUDS = (9600, 38400, 19200, 57600, 115200)
#: the rates a lost robot is sent CLOSE at (ARIA's order)
CLOSE_BAUDS = (9600, 38400, 115200, 19200, 57600)

SYNC_REPLY_TIMEOUT = 0.4
CONFIG_TIMEOUT = 1.0
CONFIG_RETRY = 0.35
DRAIN_QUIET = 0.25
MAX_TRIES = 50
#: a robot seen answering late gets this much more than its latency to answer, at most the cap
LATE_FACTOR = 1.5
MAX_REPLY_TIMEOUT = 3.0


@dataclass(frozen=True)
class Send:
    data: bytes
    command: SendCommand


@dataclass(frozen=True)
class SetBaud:
    rate: int


@dataclass(frozen=True)
class FlushInput:
    pass


Action = Send | SetBaud | FlushInput


class Phase(Enum):
    SYNC = "sync"
    DRAIN = "drain"  # closing a robot still connected from an earlier client
    CONFIG = "config"
    DONE = "done"
    FAILED = "failed"


@dataclass
class Attempts:
    """What happened, for the error message when it fails."""

    tries: int = 0
    silent: int = 0
    sips: int = 0
    wrong_replies: int = 0
    corrupt: int = 0
    garbage_bytes: int = 0
    #: replies to SYNC2 that were SYNC2 itself: our own packet came back (a loopback or echo)
    echoes: int = 0
    bauds_tried: list[int] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)
    #: replies that answered an earlier try (the robot answers slowly), and the slowest (s)
    late: int = 0
    latency: float = 0.0
    #: replies to an earlier try that came within the usual wait (a second answer, as from a
    #: server that sends everything twice, or one to a try restarted at once): not late
    duplicates: int = 0

    def summary(self) -> str:
        seen = []
        if self.silent:
            seen.append(f"no answer {self.silent}x")
        if self.garbage_bytes:
            seen.append(f"{self.garbage_bytes} bytes of garbage")
        if self.corrupt:
            seen.append(f"{self.corrupt} packets with bad checksums")
        if self.sips:
            seen.append(f"{self.sips} SIPs (robot still connected from an earlier client)")
        if self.wrong_replies:
            echoed = (f" ({'all' if self.echoes == self.wrong_replies else self.echoes} of them our own "
                      "SYNC2 as sent: an echo?)") if self.echoes else ""
            seen.append(f"{self.wrong_replies} wrong or unexpected replies{echoed}")
        if self.late:
            seen.append(f"{self.late} late replies (up to {self.latency:.2g} s)")
        if self.duplicates:
            seen.append(f"{self.duplicates} replies to tries already answered or restarted")
        return ", ".join(seen) if seen else "nothing"


def _is_own_sync2(event: Event) -> bool:
    """Whether a reply to SYNC2 is SYNC2 itself (type 2, no strings): our packet came back."""
    if isinstance(event, SyncEcho):
        return event.number == 2
    return isinstance(event, MalformedPacket) and event.type == 2 and not event.data


class ClientHandshake:
    """Drive a host-role :class:`Connection` through SYNC, OPEN and CONFIG."""

    def __init__(
        self,
        conn: Connection,
        *,
        now: float,
        deadline: float,
        bauds: tuple[int, ...] | list[int] | None = None,
        auto_baud: bool = False,
        request_config: bool = True,
        reply_timeout: float = SYNC_REPLY_TIMEOUT,
        config_timeout: float = CONFIG_TIMEOUT,
    ) -> None:
        self.conn = conn
        self.deadline = deadline
        self.bauds = tuple(bauds) if bauds else ()
        self.auto_baud = auto_baud and len(self.bauds) > 1
        self.request_config = request_config
        self.reply_timeout = reply_timeout
        self.config_timeout = config_timeout
        self.phase = Phase.SYNC
        self.attempts = Attempts()
        self.identity: Identity | None = None
        self.config: ConfigPacket | None = None
        self.failure: str = ""
        self.baud_index = 0
        self._silent_here = 0  # silent tries at the current baud
        #: a valid frame (even a late reply) came at the current baud: the scan stays here
        self._heard_here = False
        #: the baud indexes left (--baud auto), each with its requests unanswered then
        self._left: list[tuple[int, list[tuple[int, float]]]] = []
        #: baud indexes gone back to because their late replies arrived garbled after leaving
        self._gone_back: set[int] = set()
        self._corrupt_this_try = 0  # packets with bad checksums since the last SYNC sent
        self._expect = 0
        #: a SYNC2 went out: a SYNC2 coming back as sent is our own (an echo), at any step
        self._sync2_sent = False
        self.wait_until = now
        self._config_deadline = 0.0
        self._config_next = 0.0
        self._sync_started = now
        #: SYNC requests sent at this baud and not answered yet: [number, time sent], oldest first
        self._unanswered: list[tuple[int, float]] = []

    # ------------------------------------------------------------ helpers

    @property
    def baud(self) -> int | None:
        return self.bauds[self.baud_index] if self.bauds else None

    @property
    def expecting(self) -> int:
        """The SYNC number whose reply the handshake waits for (0, 1, 2)."""
        return self._expect

    @property
    def finished(self) -> bool:
        return self.phase in (Phase.DONE, Phase.FAILED)

    def _send(self, command: int, arg: int | None = None) -> Send:
        cmd = SendCommand(command, arg)
        return Send(self.conn.send(cmd), cmd)

    def _fail(self, why: str) -> list[Action]:
        self.phase = Phase.FAILED
        self.failure = why
        return []

    def start(self, now: float) -> list[Action]:
        actions: list[Action] = []
        if self.baud is not None:
            actions.append(SetBaud(self.baud))
            self.attempts.bauds_tried.append(self.baud)
        self._new_baud()
        actions.append(FlushInput())
        self.conn.discard_input()
        return actions + self._sync(0, now)

    def _sync(self, number: int, now: float) -> list[Action]:
        if number == 0:
            self.conn.reset()
            if self.attempts.tries >= MAX_TRIES:
                return self._fail(f"gave up after {MAX_TRIES} tries")
            self.attempts.tries += 1
        self._expect = number
        self._sync2_sent = self._sync2_sent or number == 2
        self._corrupt_this_try = 0
        self.wait_until = min(now + self.reply_timeout, self.deadline)
        self._unanswered.append((number, now))
        return [self._send(number)]

    def _answers_current(self, number: int, now: float) -> bool:
        """Whether a reply to SYNC ``number`` is taken for the request now waited for.

        Replies come in the order of the requests, so it answers the oldest
        request of that number still unanswered.  While the current request is
        one of those, the reply is taken for it (which one it answered, the next
        reply tells).  Otherwise it answered an earlier try after that try had
        timed out: the robot answers late, the wait for its replies grows to
        match, and the reply is not acted on (that would put the handshake out
        of step, as a reply counted as wrong would restart it).
        """
        waiting = [i for i, (n, _) in enumerate(self._unanswered) if n == number]
        current = number == self._expect and waiting[-1] == len(self._unanswered) - 1
        sent = self._unanswered[waiting[0]][1]
        del self._unanswered[: waiting[0] + 1]
        if not current and now - sent < SYNC_REPLY_TIMEOUT:
            self.attempts.duplicates += 1  # within the usual wait: a second answer, not late
        elif not current:
            self._note_late(now - sent)
            self._stretch(now - sent)
        elif len(waiting) > 1:
            self._stretch(now - sent)  # it may be the earlier try's: wait as long for the next
        return current

    def _stretch(self, latency: float) -> None:
        """Wait long enough for a robot that answers after ``latency`` seconds."""
        if latency * LATE_FACTOR > self.reply_timeout:
            self.reply_timeout = min(latency * LATE_FACTOR, MAX_REPLY_TIMEOUT)
        current = self._unanswered[-1][1] if self._unanswered else None
        if current is not None:
            self.wait_until = min(max(self.wait_until, current + self.reply_timeout), self.deadline)

    def _new_baud(self) -> None:
        self._unanswered.clear()  # replies at the old rate arrive garbled
        self._heard_here = False

    def _leave_baud(self, now: float) -> list[Action]:
        """``--baud auto``: move on to the next rate (two silent tries here)."""
        if self._unanswered:
            self._left.append((self.baud_index, list(self._unanswered)))
        self._silent_here = 0
        self.baud_index = (self.baud_index + 1) % len(self.bauds)
        rate = self.bauds[self.baud_index]
        if rate not in self.attempts.bauds_tried:
            self.attempts.bauds_tried.append(rate)
        self._new_baud()
        return [SetBaud(rate)]

    def _late_at_left_baud(self, now: float) -> list[Action]:
        """Garbage soon after ``--baud auto`` left a rate, before anything valid came here:
        a rate left had answered late (its reply, sent at that rate, arrives garbled at
        this one).  Go back to the earliest such rate still within MAX_REPLY_TIMEOUT of its
        first unanswered try (each rate once), and wait long enough for its replies."""
        if not self.auto_baud or self._heard_here or self.phase is not Phase.SYNC:
            return []
        candidates = [(index, unanswered) for index, unanswered in self._left
                      if index not in self._gone_back and now - unanswered[0][1] <= MAX_REPLY_TIMEOUT]
        if not candidates:
            return []
        index, unanswered = candidates[0]
        sent = unanswered[0][1]
        self._gone_back.add(index)
        self._left.clear()
        self._note_late(now - sent)
        self.baud_index = index
        self._silent_here = 0
        self._new_baud()
        # its replies still on the way answer these tries: late, not wrong
        self._unanswered = unanswered
        self._stretch(now - sent)
        self.conn.discard_input()
        actions: list[Action] = [SetBaud(self.bauds[index]), FlushInput()]
        return actions + self._sync(0, now)

    def _note_late(self, latency: float) -> None:
        self.attempts.late += 1
        self.attempts.latency = max(self.attempts.latency, latency)
        note = "the robot answers late: waited longer for its replies"
        if note not in self.attempts.notes:
            self.attempts.notes.append(note)

    def _restart(self, now: float) -> list[Action]:
        self.conn.discard_input()
        return [FlushInput()] + self._sync(0, now)

    # ------------------------------------------------------------ events

    def on_event(self, event: Event, now: float) -> list[Action]:
        if self.finished:
            return []
        if isinstance(event, Garbage):
            self.attempts.garbage_bytes += len(event.data)
            return self._late_at_left_baud(now)
        if isinstance(event, CorruptFrame):
            self.attempts.corrupt += 1
            self._corrupt_this_try += 1
            if self.phase is Phase.CONFIG and now >= self._config_next - CONFIG_RETRY / 2:
                # the CONFIG reply may have been the corrupted packet: ask again soon
                self._config_next = min(self._config_next, now)
            return []
        if self.phase is Phase.SYNC:
            self._heard_here = True
            return self._on_sync_event(event, now)
        if self.phase is Phase.DRAIN:
            if isinstance(event, SipReceived):
                self.attempts.sips += 1
                self.wait_until = min(now + DRAIN_QUIET, self.deadline)
                return [self._send(Command.CLOSE, 1)]
            return []
        if self.phase is Phase.CONFIG:
            if isinstance(event, ConfigReply):
                self.config = event.config
                self.phase = Phase.DONE
            return []
        return []

    def _on_sync_event(self, event: Event, now: float) -> list[Action]:
        number = (event.number if isinstance(event, SyncEcho) and event.number < 2 else
                  2 if isinstance(event, IdentityReply) else None)
        if number is not None and any(n == number for n, _ in self._unanswered):
            if not self._answers_current(number, now):
                return []  # a late reply to an earlier try
            if number < 2:
                return self._sync(number + 1, now)
            assert isinstance(event, IdentityReply)
            self.identity = event.identity
            return self._opened(now)
        if isinstance(event, SipReceived):
            self.attempts.sips += 1
            self.attempts.notes.append("robot was still connected: sent CLOSE")
            self.phase = Phase.DRAIN
            self.wait_until = min(now + DRAIN_QUIET, self.deadline)
            return [self._send(Command.CLOSE, 1)]
        if isinstance(event, (SyncEcho, IdentityReply, MalformedPacket, OtherPacket, ConfigReply)):
            self.attempts.wrong_replies += 1
            if self._sync2_sent and _is_own_sync2(event):
                self.attempts.echoes += 1
            if isinstance(event, MalformedPacket):
                self.attempts.notes.append(f"bad reply: {event.reason}")
            return self._restart(now)
        return []

    def _opened(self, now: float) -> list[Action]:
        actions: list[Action] = [self._send(Command.OPEN, 1)]
        if not self.request_config:
            self.phase = Phase.DONE
            return actions
        self.phase = Phase.CONFIG
        wait = max(self.config_timeout, 2 * self.reply_timeout)  # a late robot's CONFIG is late too
        self._config_deadline = min(now + wait, self.deadline)
        self._config_next = now + CONFIG_RETRY
        self.wait_until = min(self._config_next, self._config_deadline)
        actions.append(self._send(Command.CONFIG, 1))
        return actions

    # ------------------------------------------------------------ time

    def on_timeout(self, now: float) -> list[Action]:
        """Call when ``now >= wait_until`` and nothing moved the handshake on."""
        if self.finished:
            return []
        if self.phase is Phase.CONFIG:
            if now >= self._config_deadline:
                self.attempts.notes.append("no CONFIG reply (old firmware?)")
                self.phase = Phase.DONE
                return []
            self._config_next = now + CONFIG_RETRY
            self.wait_until = min(self._config_next, self._config_deadline)
            return [self._send(Command.CONFIG, 1)]
        if now >= self.deadline:
            if self.phase is Phase.SYNC and not self._corrupt_this_try:
                self.attempts.silent += 1  # the last try went unanswered too
            where = f"during SYNC{self._expect}" if self.phase is Phase.SYNC else "while closing"
            return self._fail(f"timed out {where}")
        if self.phase is Phase.DRAIN:
            self.phase = Phase.SYNC
            return self._restart(now)
        if self._corrupt_this_try:
            # packets arrived, only damaged: this is the right baud on a noisy line; retry here
            return self._restart(now)
        # silence in the SYNC phase
        self.attempts.silent += 1
        self._silent_here += 1
        actions: list[Action] = []
        if self._expect == 2:
            # SYNC2 went out but its reply was lost: the robot may now be connected (its
            # SYNC0/1 are PULSE/OPEN from here on), so close it before starting again
            actions.append(self._send(Command.CLOSE, 1))
            note = "no reply to SYNC2: sent CLOSE in case the robot had connected"
            if note not in self.attempts.notes:
                self.attempts.notes.append(note)
        if self.auto_baud:
            if self._silent_here >= 2 and not self._heard_here:
                actions += self._leave_baud(now)
        elif self.bauds:
            if self._silent_here == 2:
                here = self.baud
                for rate in CLOSE_BAUDS:
                    if rate != here:
                        actions += [SetBaud(rate), self._send(Command.CLOSE, 1)]
                actions.append(SetBaud(here))  # type: ignore[arg-type]
                note = (f"sent CLOSE at the other baud rates to reset a robot left at one of "
                        f"them (by HOSTBAUD); connecting only at {here}")
                if note not in self.attempts.notes:
                    self.attempts.notes.append(note)
        if self._silent_here > 3 or (self.auto_baud and self.attempts.silent > 2 * len(self.bauds)):
            actions.append(self._send(Command.OPEN, 1))
            if "sent OPEN to dislodge a robot connected but not open" not in self.attempts.notes:
                self.attempts.notes.append("sent OPEN to dislodge a robot connected but not open")
        # no flush: nothing came, and a late reply starting to arrive now must not lose its head
        return actions + self._sync(0, now)
