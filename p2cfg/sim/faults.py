"""Faults a simulated robot can be told to have.

A fault spec is a comma-separated list of ``name`` or ``name:value`` items,
usable in a ``sim://`` URL (``fault=...``, repeatable) and in
``p2cfg sim --fault`` (repeatable).  Faults combine.  Where a fault takes a
*rate or count*, a value written with a decimal point below 1 (``0.2``) is a
probability per occurrence, drawn from the robot's seeded random generator
(``seed=N``, default 0, so runs repeat exactly); an integer (``3``) means "the
first N occurrences".

=====================  =============================================================
fault                  what the robot does
=====================  =============================================================
``garbage:R|N``        puts 1-8 random bytes (never 0xFA, so no false header) before
                       outgoing packets (rate per packet, or the first N packets)
``badchecksum:R|N``    corrupts the checksum of outgoing packets (the client's decoder
                       reports a corrupt frame and drops the packet)
``drop:R|N``           drops outgoing bytes (rate per byte, or the first N bytes sent)
``delay:SECONDS``      sends every reply (SYNC echoes, identity, CONFIG) this late; the
                       SIP stream keeps its cycle
``silent``             never sends anything (commands are still logged)
``connected``          starts "still connected from an earlier client": already open
                       and streaming SIPs; a client must CLOSE and re-sync
``baud:RATE``          listens at RATE instead of its FLASH HostBaud rate (serial-like
                       transports garble bytes when the client's rate differs)
``disconnect:PHASE``   drops the link: ``handshake`` (on SYNC1, after echoing SYNC0),
                       ``config`` (sends the first half of the CONFIG packet, then
                       drops), ``command`` (on the first command after OPEN other than
                       PULSE/OPEN/CONFIG; the command is logged, not applied),
                       ``motion`` (on the first SIP while the robot moves; it stops).
                       ``PHASE1|PHASE2`` selects several
``stall:MM``           the wheels stall once they have travelled MM mm in a session:
                       the robot stops and the SIP's STALL bits are set (once)
``bump:MM``            the first front bumper hits something once the wheels have
                       travelled MM mm in a session: the robot stops (once)
``ignore:CMD``         ignores command CMD (a number or a name such as ``SETV``): it is
                       logged but has no effect, so a push reads back unchanged and is
                       "not verified".  ``ignore:6|5`` or repeat the fault for several
=====================  =============================================================

:data:`FAULTS` maps each name to a one-line description (for fault matrices).
"""

from __future__ import annotations

import random
from collections.abc import Iterable
from dataclasses import dataclass, field

from p2cfg.errors import SettingError

#: fault name -> description
FAULTS: dict[str, str] = {
    "garbage": "random bytes (never 0xFA) before outgoing packets; rate per packet or first N packets",
    "badchecksum": "outgoing packets with a corrupted checksum; rate per packet or first N packets",
    "drop": "outgoing bytes dropped; rate per byte or the first N bytes",
    "delay": "every reply (sync echoes, identity, CONFIG) sent this many seconds late",
    "silent": "the robot never answers (commands are still logged)",
    "connected": "still connected from an earlier client: open and streaming SIPs at start",
    "baud": "the robot listens at this baud rate instead of its FLASH HostBaud rate",
    "disconnect": "drop the link mid-handshake (handshake), mid-CONFIG (config), on the "
                  "first command after OPEN (command) or while the robot moves (motion)",
    "ignore": "the robot ignores this command number or name (so a push is not verified)",
    "stall": "the wheels stall (the robot stops, STALL bits set) after this many mm of travel",
    "bump": "a front bumper hits (the robot stops, bumper bit set) after this many mm of travel",
}

DISCONNECT_PHASES = ("handshake", "config", "command", "motion")


def _baud_rate(value: str) -> int:
    """A ``baud:RATE`` value: one of the rates the controllers' HostBaud offers."""
    from p2cfg.sim.models import BAUD_RATES

    try:
        rate = int(value)
    except ValueError:
        raise SettingError(f"fault baud: {value!r} is not a baud rate") from None
    if rate not in BAUD_RATES:
        raise SettingError(f"fault baud: {rate} is not a controller baud rate "
                           f"({', '.join(map(str, BAUD_RATES))})")
    return rate


@dataclass
class RateOrCount:
    """A probability per occurrence (``rate``) or the first ``count`` occurrences."""

    rate: float = 0.0
    count: int = 0
    used: int = 0

    @classmethod
    def parse(cls, name: str, text: str | None) -> RateOrCount:
        if text is None or text == "":
            return cls(rate=1.0)
        try:
            if any(c in text for c in ".eE"):
                rate = float(text)
                if not 0.0 <= rate <= 1.0:
                    raise ValueError
                return cls(rate=rate)
            count = int(text)
            if count < 0:
                raise ValueError
            return cls(count=count)
        except ValueError:
            raise SettingError(
                f"fault {name}: {text!r} is neither a rate (0.0-1.0, with a decimal point) "
                f"nor a count (a whole number)"
            ) from None

    def hit(self, rng: random.Random) -> bool:
        if self.count:
            if self.used < self.count:
                self.used += 1
                return True
            return False
        if self.rate >= 1.0:
            return True
        return self.rate > 0.0 and rng.random() < self.rate

    def __str__(self) -> str:
        return str(self.count) if self.count else repr(self.rate)


@dataclass
class FaultSet:
    """The faults of one robot (all off by default)."""

    garbage: RateOrCount | None = None
    badchecksum: RateOrCount | None = None
    drop: RateOrCount | None = None
    delay: float = 0.0
    silent: bool = False
    connected: bool = False
    baud: int | None = None
    disconnect: set[str] = field(default_factory=set)
    ignore: set[int] = field(default_factory=set)
    stall: float | None = None
    bump: float | None = None

    @property
    def active(self) -> bool:
        return bool(self.garbage or self.badchecksum or self.drop or self.delay or self.silent
                    or self.connected or self.baud or self.disconnect or self.ignore
                    or self.stall is not None or self.bump is not None)

    def describe(self) -> str:
        parts = []
        for name in ("garbage", "badchecksum", "drop"):
            value = getattr(self, name)
            if value is not None:
                parts.append(f"{name}:{value}")
        if self.delay:
            parts.append(f"delay:{self.delay:g}")
        if self.silent:
            parts.append("silent")
        if self.connected:
            parts.append("connected")
        if self.baud:
            parts.append(f"baud:{self.baud}")
        if self.disconnect:
            parts.append("disconnect:" + "|".join(p for p in DISCONNECT_PHASES if p in self.disconnect))
        for cmd in sorted(self.ignore):
            parts.append(f"ignore:{cmd}")
        for name in ("stall", "bump"):
            if getattr(self, name) is not None:
                parts.append(f"{name}:{getattr(self, name):g}")
        return ",".join(parts)


def _command_number(text: str) -> int:
    from p2cfg.protocol import Command

    text = text.strip()
    try:
        number = int(text, 0)
    except ValueError:
        try:
            number = int(Command[text.upper()])
        except KeyError:
            raise SettingError(
                f"fault ignore: {text!r} is not a command number or name (SETV, ROTKP, ...)"
            ) from None
    if not 0 <= number <= 255:
        raise SettingError(f"fault ignore: command number {number} is not 0..255")
    return number


def _distance(name: str, text: str) -> float:
    try:
        mm = float(text)
        if not (0.0 <= mm <= 1e6):
            raise ValueError
    except ValueError:
        raise SettingError(f"fault {name}: {text!r} is not a distance in mm (0..1000000)",
                           hint=f"e.g. {name}:500") from None
    return mm


def parse_faults(specs: str | Iterable[str] | None, into: FaultSet | None = None) -> FaultSet:
    """Parse one or more fault specs (``"garbage:0.2,badchecksum:3"``).  SettingError on junk."""
    faults = into if into is not None else FaultSet()
    if specs is None:
        return faults
    if isinstance(specs, str):
        specs = [specs]
    for spec in specs:
        for item in spec.split(","):
            item = item.strip()
            if not item:
                continue
            name, _, value = item.partition(":")
            name = name.strip().lower()
            value = value.strip()
            if name not in FAULTS:
                raise SettingError(
                    f"unknown fault {name!r}; known faults: {', '.join(FAULTS)}",
                    hint="e.g. fault=garbage:0.2,badchecksum:3,delay:0.45",
                )
            if name in ("garbage", "badchecksum", "drop"):
                setattr(faults, name, RateOrCount.parse(name, value))
            elif name == "delay":
                try:
                    faults.delay = float(value)
                    if not 0.0 <= faults.delay <= 3600.0:
                        raise ValueError
                except ValueError:
                    raise SettingError(f"fault delay: {value!r} is not a number of seconds") from None
            elif name in ("silent", "connected"):
                if value:
                    raise SettingError(f"fault {name} takes no value")
                setattr(faults, name, True)
            elif name == "baud":
                faults.baud = _baud_rate(value)
            elif name == "disconnect":
                phases = [p.strip().lower() for p in value.split("|") if p.strip()] or ["handshake"]
                for phase in phases:
                    if phase not in DISCONNECT_PHASES:
                        raise SettingError(
                            f"fault disconnect: {phase!r} is not one of {', '.join(DISCONNECT_PHASES)}"
                        )
                    faults.disconnect.add(phase)
            elif name in ("stall", "bump"):
                setattr(faults, name, _distance(name, value))
            elif name == "ignore":
                if not value:
                    raise SettingError("fault ignore needs a command, e.g. ignore:SETV or ignore:6")
                for part in value.split("|"):
                    faults.ignore.add(_command_number(part))
    return faults
