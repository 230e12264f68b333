"""What the fleet operations return: the robot states, the settings, one typed result per
robot (:class:`RobotResult` and its kinds) and the run's :class:`FleetResult`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, Generic, TypeVar

from p2cfg.errors import EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, EXIT_UNREACHABLE
from p2cfg.fleet.model import DEFAULT_JOBS, FleetRobot
from p2cfg.fleet.run import ProgressFn

# robot states shared by every operation
OK = "ok"
UNREACHABLE = "unreachable"
DIFFERENT = "different"  # another robot than the fleet file names answered
SIMULATOR = "simulator"  # a simulator answered where a robot was expected
INTERRUPTED = "interrupted"
NOT_STARTED = "not-started"
INVALID = "invalid"  # a file (image, parameters) is missing or does not validate
READ_ONLY = "read-only"  # pull: the image is read-only (--force replaces it)
DRIFT = "drift"  # audit: CONFIG differs from the image
# pull
WRITTEN = "written"
UPDATED = "updated"
UNCHANGED = "unchanged"
PARTIAL = "partial"  # the robot sent fewer fields than the image has: kept
# push
VERIFIED = "verified"
WOULD_SEND = "would-send"
REFUSED = "refused"  # nothing sent (another robot, subclass, range), or the robot refused a value
LOST = "lost"
# and PushReport.verdict's read-only, flash-only and absent: a field the push cannot set differs

OK_STATES = {
    "status": (OK,),
    "pull": (WRITTEN, UPDATED, UNCHANGED),
    "audit": (OK,),
    "push": (VERIFIED, UNCHANGED, WOULD_SEND),
    "init": (OK, SIMULATOR),
}
#: states that make the whole run exit 3 (a robot could not be reached)
UNREACHABLE_STATES = (UNREACHABLE,)


@dataclass
class Settings:
    """The command line's link settings and the concurrency.

    A fleet file's ``timeout:`` and ``baud:`` replace the defaults, not what the
    user typed: an option named in ``typed`` (``"timeout"``, ``"baud"``) wins.
    """

    timeout: float = 5.0
    baud_rates: list[int] | None = None
    jobs: int = DEFAULT_JOBS
    progress: ProgressFn | None = None
    typed: frozenset[str] = frozenset()

    def __post_init__(self) -> None:
        """A wrong setting is a SettingError now, before any robot is opened (attack #5)."""
        from p2cfg import argcheck

        self.timeout = argcheck.timeout(self.timeout)
        self.baud_rates = argcheck.baud_rates(self.baud_rates, "baud_rates")
        argcheck.positive_int(self.jobs, "jobs")
        argcheck.callback(self.progress, "progress")

    def timeout_for(self, robot: FleetRobot) -> float:
        if "timeout" in self.typed or robot.timeout is None:
            return self.timeout
        return float(robot.timeout)

    def baud_rates_for(self, robot: FleetRobot) -> list[int] | None:
        if "baud" in self.typed:
            return self.baud_rates
        return robot.baud_rates(self.baud_rates)


def _settings(settings: object) -> Settings:
    """``settings`` (None: the defaults), checked: a Settings, nothing else."""
    from p2cfg.errors import SettingError

    if settings is None:
        return Settings()
    if not isinstance(settings, Settings):
        raise SettingError(f"settings must be a p2cfg.fleet.Settings (or None), not {settings!r:.60}")
    return settings


# ---------------------------------------------------------------- results


@dataclass
class FileProblem:
    """A problem of a file a robot depends on (its image, its parameter files)."""

    path: str
    line: int
    column: int
    message: str
    key: str = ""
    severity: str = "error"

    def as_dict(self) -> dict[str, Any]:
        return {"file": self.path, "line": self.line, "column": self.column, "path": self.key,
                "severity": self.severity, "message": self.message}


@dataclass
class RobotResult:
    """What happened to one robot."""

    robot: FleetRobot
    state: str = NOT_STARTED
    info: Any = None  # p2cfg.link.RobotInfo once the robot answered
    #: why the robot is not the one expected (identity), or other messages
    problems: list[str] = field(default_factory=list)
    error: str = ""
    hint: str = ""
    seconds: float = 0.0

    def as_dict(self) -> dict[str, Any]:
        r = self.robot
        actual = None
        if self.info is not None:
            ident = self.info.identity
            actual = {"name": ident.name, "class": ident.robot_class, "subclass": ident.subclass,
                      "serial": self.info.serial, "firmware": self.info.firmware,
                      "simulator": self.info.simulator[0]}
        return {
            "name": r.name, "port": r.port, "state": self.state,
            "expected": {"name": r.name, "class": r.robot_class, "subclass": r.subclass,
                         "serial": r.serial, "simulator": r.simulator},
            "actual": actual, "problems": list(self.problems),
            "error": {"message": self.error, "hint": self.hint} if self.error else None,
            "seconds": round(self.seconds, 3),
        }


@dataclass
class AuditResult(RobotResult):
    drift: list[Drift] = field(default_factory=list)
    files: list[FileProblem] = field(default_factory=list)
    image: str = ""
    params_files: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        out = super().as_dict()
        out.update(image=self.image, drift=[d.as_dict() for d in self.drift],
                   file_problems=[f.as_dict() for f in self.files], params_files=self.params_files)
        return out


@dataclass
class PullResult(RobotResult):
    image: str = ""
    fields: int = 0
    absent: list[str] = field(default_factory=list)

    def as_dict(self) -> dict[str, Any]:
        out = super().as_dict()
        out.update(image=self.image, fields=self.fields, absent=self.absent)
        return out


@dataclass
class PushResult(RobotResult):
    image: str = ""
    report: Any = None  # p2cfg.flash.PushReport when a plan was run

    def as_dict(self) -> dict[str, Any]:
        out = super().as_dict()
        rep = self.report
        out.update(image=self.image,
                   sent=list(rep.sent) if rep is not None else [],
                   counts=rep.counts() if rep is not None else {},
                   fields=[s.as_dict() for s in rep.steps] if rep is not None else [])
        return out


@dataclass
class Drift:
    """One CONFIG field whose live value differs from the image, and where the image says it."""

    name: str
    live: Any
    image: Any
    unit: str | None
    settable: bool
    line: int
    column: int
    absent: bool = False

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "live": self.live, "image": self.image, "unit": self.unit,
                "settable": self.settable, "absent": self.absent, "line": self.line,
                "column": self.column}


RR = TypeVar("RR", bound=RobotResult)


@dataclass
class FleetResult(Generic[RR]):
    command: str
    fleet: str
    robots: list[RR]
    interrupted: bool = False
    seconds: float = 0.0

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for r in self.robots:
            out[r.state] = out.get(r.state, 0) + 1
        return out

    @property
    def ok_states(self) -> tuple[str, ...]:
        return OK_STATES[self.command]

    @property
    def ok(self) -> bool:
        return not self.interrupted and all(r.state in self.ok_states for r in self.robots)

    def exit_code(self) -> int:
        if self.interrupted:
            return EXIT_INTERRUPTED
        if any(r.state in UNREACHABLE_STATES for r in self.robots):
            return EXIT_UNREACHABLE
        return EXIT_OK if self.ok else EXIT_FAILED

    def as_dict(self) -> dict[str, Any]:
        return {"command": f"fleet {self.command}", "fleet": self.fleet, "ok": self.ok,
                "exit_code": self.exit_code(), "interrupted": self.interrupted,
                "counts": self.counts(), "seconds": round(self.seconds, 3),
                "robots": [r.as_dict() for r in self.robots]}
