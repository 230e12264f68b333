"""What ``p2cfg doctor`` looks at (an :class:`Observation`) and what it finds (:class:`Check`).

Pure data: nothing here connects, reads a file or a clock.  The collector
(:mod:`p2cfg.doctor.collect`) fills an observation from a robot; the checks
(:mod:`p2cfg.doctor.checks`) turn it into results; tests build observations
by hand.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

OK = "ok"
WARN = "warn"
FAIL = "fail"
NOT_REPORTED = "not reported"
VERDICTS = (OK, WARN, FAIL, NOT_REPORTED)

#: where a threshold came from
CONFIG = "CONFIG"
IMAGE = "FLASH image"
PARAMS = "parameter file"
BUILTIN = "built-in"
SIP = "SIP"

#: the checks, in the order they are reported; MOTION_CHECKS only with allow_motion
CHECKS = ("link", "battery", "motors", "estop", "stall", "bumpers", "sonar", "gyro",
          "temperature", "faults", "config")
MOTION_CHECKS = ("encoders", "stall-motion")


@dataclass(frozen=True)
class SipSample:
    """One standard SIP: when it came (seconds since the watch began), its fields and sonar."""

    t: float
    fields: dict[str, int]
    sonar: tuple[tuple[int, int], ...] = ()
    moving: bool = False


@dataclass(frozen=True)
class IoSample:
    """One IOpac, decoded in the manual's layout (``raw`` when it does not fit it)."""

    t: float
    front_bumps: int | None = None
    rear_bumps: int | None = None
    digin: int | None = None
    raw: bytes = b""


@dataclass
class LinkStats:
    """How the link went: damage while watching, sizes, the handshake."""

    #: packets with bad checksums and bytes of line garbage while the SIPs were watched
    corrupt_frames: int = 0
    garbage_bytes: int = 0
    #: the same during the handshake (a baud scan at wrong rates makes some: not a finding)
    handshake_corrupt: int = 0
    handshake_garbage: int = 0
    #: the count byte of the CONFIG packet and of the largest SIP (None: none seen)
    config_count: int | None = None
    largest_sip_count: int | None = None
    handshake_tries: int = 1
    #: the collector found a stale session: CLOSE sent, waited, connected again
    stale_retry: bool = False
    #: the first handshake's error that the stale-session retry got past ("" if none)
    stale_error: str = ""
    notes: list[str] = field(default_factory=list)


@dataclass
class Observation:
    """Everything the checks read, as collected (or made up by a test)."""

    name: str = ""
    robot_class: str = ""
    subclass: str = ""
    port: str = ""
    #: CONFIG values (``None``: no CONFIG packet)
    config: dict[str, Any] | None = None
    sips: list[SipSample] = field(default_factory=list)
    io: list[IoSample] = field(default_factory=list)
    #: how long SIPs were watched, seconds (virtual time on sim://)
    seconds: float = 0.0
    link: LinkStats = field(default_factory=LinkStats)
    #: FLASH values of ``--image`` (CONFIG names, and a .rop's own keys: BattConv, Sonar1...)
    image: dict[str, Any] | None = None
    image_path: str | None = None
    #: the effective parameters of the robot's files (sections merged, as lookup gives them)
    params: dict[str, Any] | None = None
    params_files: list[str] = field(default_factory=list)
    #: why no parameter file applies ("" when one does)
    params_error: str = ""
    #: GYROpacs (0x98) seen: a client-side gyro (GyroType 1) asked with GYRO 1 (None: not asked)
    gyro_packets: int | None = None
    #: with allow_motion: (t, left, right) encoder counts and what was commanded
    encoders: list[tuple[float, int, int]] = field(default_factory=list)
    motion: dict[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Evidence:
    """One fact a verdict rests on: a field, its value, the threshold and its source."""

    field: str
    value: Any
    threshold: Any = None
    source: str = ""
    note: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"field": self.field, "value": self.value, "threshold": self.threshold,
                "source": self.source or None, "note": self.note or None}

    def text(self) -> str:
        out = f"{self.field} {_show(self.value)}"
        if self.threshold is not None:
            out += f" (threshold {_show(self.threshold)}{', ' + self.source if self.source else ''})"
        elif self.source:
            out += f" ({self.source})"
        return out


def _show(value: Any) -> str:
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (list, tuple)):
        return ",".join(str(v) for v in value) or "none"
    return str(value)


@dataclass
class Check:
    """One check's result."""

    name: str
    verdict: str
    summary: str
    evidence: list[Evidence] = field(default_factory=list)
    hint: str = ""

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "verdict": self.verdict, "summary": self.summary,
                "evidence": [e.as_dict() for e in self.evidence], "hint": self.hint or None}


@dataclass
class Report:
    """The doctor's findings for one robot."""

    robot: dict[str, Any]
    checks: list[Check]
    seconds: float
    sips: int
    motion: bool = False
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not any(c.verdict == FAIL for c in self.checks)

    @property
    def worst(self) -> str:
        verdicts = {c.verdict for c in self.checks}
        return FAIL if FAIL in verdicts else WARN if WARN in verdicts else OK

    def check(self, name: str) -> Check:
        for c in self.checks:
            if c.name == name:
                return c
        raise KeyError(name)

    def counts(self) -> dict[str, int]:
        out = {v: 0 for v in VERDICTS}
        for c in self.checks:
            out[c.verdict] += 1
        return out

    def exit_code(self) -> int:
        return 0 if self.ok else 1

    def as_dict(self) -> dict[str, Any]:
        return {"robot": self.robot, "ok": self.ok, "worst": self.worst,
                "seconds": round(self.seconds, 3), "sips": self.sips, "motion": self.motion,
                "counts": self.counts(), "checks": [c.as_dict() for c in self.checks],
                "notes": list(self.notes)}
