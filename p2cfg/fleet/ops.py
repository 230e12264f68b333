"""Fleet operations: status, pull, audit and push of every robot at once, and init.

Every operation runs the single-robot machinery (:mod:`p2cfg.link` for the
handshake, :mod:`p2cfg.flash` for images, differences and pushes,
:mod:`p2cfg.params.lookup` and the validation runner for parameter files) once
per robot, concurrently (:func:`p2cfg.fleet.run.run_all`), and returns a
:class:`FleetResult`: one typed result per robot, in the fleet file's order.
Per-robot failures are results, never exceptions; only a broken fleet file
raises.
"""

from __future__ import annotations

import threading
from collections.abc import Callable, Iterator
from concurrent.futures import Future
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Generic, TypeVar

from p2cfg.errors import (
    EXIT_FAILED,
    EXIT_INTERRUPTED,
    EXIT_OK,
    EXIT_UNREACHABLE,
    Interrupted,
    LinkError,
    LinkTimeout,
    P2cfgError,
    PortURLError,
)
from p2cfg.fleet.model import DEFAULT_JOBS, Fleet, FleetLike, FleetRobot, as_fleet
from p2cfg.fleet.run import ProgressFn, StopClock, run_all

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


# ---------------------------------------------------------------- shared steps


@contextmanager
def session(robot: FleetRobot, settings: Settings, clock: StopClock) -> Iterator[tuple[Any, Any, Any]]:
    """A connected link to ``robot``, its RobotInfo and CONFIG; CLOSE on the way out."""
    from p2cfg.flash.push import with_config
    from p2cfg.fleet.model import check_blank
    from p2cfg.link import Link

    check_blank(robot.url)
    timeout = settings.timeout_for(robot)
    with Link(robot.url, baud_rates=settings.baud_rates_for(robot), timeout=timeout,
              clock=clock) as link:
        info = link.connect()
        try:
            # a late CONFIG goes into info too: identity_state compares its serial
            info, config = with_config(link, info, min(timeout, 2.0))
        except LinkTimeout as exc:
            raise LinkTimeout(f"{exc}; the robot answered the handshake but sends no CONFIG "
                              "packet") from exc
        yield link, info, config


def identity_state(robot: FleetRobot, info: Any) -> tuple[str, list[str]]:
    """OK, DIFFERENT or SIMULATOR for the robot that answered, and why."""
    from p2cfg.text import safe

    ident = info.identity
    problems = []
    if ident.name != robot.name:
        problems.append(f"the robot on this port is {safe(ident.name)!r}, not {safe(robot.name)!r}")
    if robot.robot_class is not None and ident.robot_class != robot.robot_class:
        problems.append(f"class {safe(ident.robot_class)!r}, expected {safe(robot.robot_class)!r}")
    if robot.subclass is not None and ident.subclass.lower() != robot.subclass.lower():
        problems.append(f"subclass {safe(ident.subclass)!r}, expected {safe(robot.subclass)!r}")
    if robot.serial is not None and info.serial != robot.serial:
        problems.append(f"serial {safe(str(info.serial))!r}, expected {safe(robot.serial)!r}")
    sim, why = info.simulator
    if problems:
        return DIFFERENT, problems
    if sim and not robot.simulator:
        return SIMULATOR, [f"a simulator answered where a robot was expected ({safe(why)}); "
                           "say 'simulator: true' in the fleet file if that is intended"]
    if robot.simulator and not sim:
        return DIFFERENT, ["a real controller answered where the fleet file says simulator: true"]
    return OK, []


#: what a robot's session can fail with: that robot's result, never the run's
ROBOT_FAILURES = (LinkError, PortURLError)


def _link_failed(res: RobotResult, exc: LinkError | PortURLError) -> None:
    """The robot's state when its session failed: interrupted, unreachable, or invalid (a port
    URL that names no port: the fleet file's own error, which p2cfg validate reports)."""
    res.state = (INTERRUPTED if isinstance(exc, Interrupted) else
                 INVALID if isinstance(exc, PortURLError) else UNREACHABLE)
    res.error = str(exc)
    res.hint = exc.hint


def _run(command: str, fleet: Fleet | str, robots: list[FleetRobot], make: Any, work: Any,
         settings: Settings) -> FleetResult[Any]:
    import time

    start = time.monotonic()
    outcomes, interrupted = run_all(robots, work, jobs=settings.jobs, progress=settings.progress)
    results = []
    for robot, out in zip(robots, outcomes, strict=True):
        res = out.result if out.result is not None else make(robot)
        res.seconds = out.seconds
        results.append(res)
    where = str(fleet.path) if isinstance(fleet, Fleet) else fleet
    return FleetResult(command, where, results, interrupted, time.monotonic() - start)


# ---------------------------------------------------------------- status


def _identify(settings: Settings, judge: Any) -> Any:
    """A job that connects, keeps the RobotInfo and judges it with ``judge(robot, info)``."""

    def work(robot: FleetRobot, clock: StopClock) -> RobotResult:
        res = RobotResult(robot)
        try:
            with session(robot, settings, clock) as (_link, info, _config):
                res.info = info
        except ROBOT_FAILURES as exc:
            _link_failed(res, exc)
            return res
        res.state, res.problems = judge(robot, res.info)
        return res

    return work


def status(fleet: FleetLike, settings: Settings | None = None) -> FleetResult[RobotResult]:
    """Identify every robot: is it there, and is it the one the fleet file names?"""
    settings = _settings(settings)
    fleet = as_fleet(fleet)
    return _run("status", fleet, fleet.robots, RobotResult, _identify(settings, identity_state),
                settings)


# ---------------------------------------------------------------- pull


def write_file(path: Path, text: str, *, force: bool = False, new_only: bool = False) -> None:
    """Write ``text`` to ``path`` with :func:`p2cfg.fileio.write_text` (its directory made if needed)."""
    from p2cfg.errors import ParamFileError
    from p2cfg.fileio import write_text
    from p2cfg.kinds import FLEET

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParamFileError(f"cannot create the directory: {exc.strerror or exc}",
                             path=str(path.parent)) from exc
    write_text(path, text, kind=FLEET, force=force, new_only=new_only)


def _keep_or_replace(res: PullResult, old: Any, image: Any, *, force: bool) -> bool:
    """Whether the pulled image replaces ``old`` (the image there; sets ``res.state`` if not)."""
    lost = [n for n in old.values if n not in image.values]
    if lost and not force:
        res.state = PARTIAL
        res.problems.append(
            f"the robot sent no {', '.join(lost[:5])}{' ...' if len(lost) > 5 else ''} "
            f"({len(lost)} fields the image has); the image was kept (--force replaces it)")
        return False
    if old.values == image.values and old.identity == image.identity:
        res.state = UNCHANGED
        return False
    return True


def _store_pull(res: PullResult, text: str, image: Any, *, force: bool) -> None:
    """Write a pulled image over the one there, keeping what it holds beyond the robot's values
    (:mod:`p2cfg.flash.merge`), unless it would lose fields or change nothing; an image that
    does not read is refused and left as it is."""
    from p2cfg.flash.merge import existing_image, image_onto

    def transform(old_text: str | None) -> str:
        if old_text is None:
            return text
        old = existing_image(old_text, res.image)
        if not _keep_or_replace(res, old, image, force=force):
            return old_text
        merged, notes = image_onto(image, old, old_text, force=force)
        res.problems += notes
        again = existing_image(merged, res.image)
        if again.values == old.values and again.identity == old.identity:
            res.state = UNCHANGED  # what it keeps (GyroCW 940 over the robot's 0) is there already
            return old_text
        return merged

    _update(res, transform, force=force)


def _store_rop_pull(res: PullResult, config: dict[str, Any], *, force: bool) -> None:
    """Write a pulled ``.rop``: the robot's values spliced onto the file there, which keeps
    everything else (:mod:`p2cfg.flash.merge`); a file that does not read is left as it is."""
    from p2cfg.flash.convert import rop_from_config
    from p2cfg.flash.merge import existing_rop, rop_notes

    def transform(old_text: str | None) -> str:
        base = existing_rop(old_text, res.image) if old_text is not None else None
        made = rop_from_config(config, base=base)
        res.fields = len(made.sources)
        res.problems += rop_notes(made, kept_from="the file there")
        if made.text == old_text:
            res.state = UNCHANGED
        return made.text

    _update(res, transform, force=force)


def _update(res: PullResult, transform: Any, *, force: bool) -> None:
    """Run ``transform`` on the image's latest content under its lock, write what it returns.

    (:func:`p2cfg.fileio.update_text`: two pulls at once cannot undo each other.)
    """
    from p2cfg.errors import ParamFileError
    from p2cfg.fileio import WriteRefused, update_text
    from p2cfg.flash.rop import is_rop
    from p2cfg.kinds import FLASH, ROP
    from p2cfg.text import safe
    from p2cfg.writeguard import robot_identity

    path = res.robot.image
    existed: list[bool] = []
    kind = ROP if is_rop(path) else FLASH

    def seen(old_text: str | None) -> str:
        existed.append(old_text is not None)
        result: str = transform(old_text)
        return result

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        identity = robot_identity(res.info) if res.info is not None else None
        # --force: fewer fields, read-only, foreign comments; never another robot's image
        update_text(path, seen, kind=kind, identity=identity, force=force, force_robot=False)
    except OSError as exc:
        res.state, res.error = INVALID, safe(str(ParamFileError(
            f"cannot create the directory: {exc.strerror or exc}", path=str(path.parent))))
        return
    except WriteRefused as exc:  # what is there is not this robot's image, or read-only
        res.state = {"read-only": READ_ONLY, "unreadable": INVALID}.get(exc.reason, REFUSED)
        res.error, res.hint = safe(str(exc)), exc.hint
        return
    except P2cfgError as exc:
        res.state, res.error, res.hint = INVALID, safe(str(exc)), exc.hint
        return
    if res.state not in (PARTIAL, UNCHANGED):
        res.state = UPDATED if existed and existed[0] else WRITTEN


def pull(fleet: FleetLike, settings: Settings | None = None, *, force: bool = False,
         date: str = "", tool: str = "p2cfg fleet pull") -> FleetResult[PullResult]:
    """Back up every robot's CONFIG values to its image; never a partial or a wrong robot's."""
    from p2cfg import argcheck
    from p2cfg.flash import pull_text
    from p2cfg.flash.rop import is_rop
    from p2cfg.kinds import check_doc
    from p2cfg.writeguard import distinct_targets
    from p2cfg.yamlio import load_yaml

    settings = _settings(settings)
    argcheck.flag(force, "force")
    argcheck.text(date, "date")
    argcheck.text(tool, "tool")
    fleet = as_fleet(fleet)
    distinct_targets((f"{r.name}'s image", r.image) for r in fleet.robots)  # before any write

    def work(robot: FleetRobot, clock: StopClock) -> PullResult:
        res = PullResult(robot, image=str(robot.image))
        try:
            with session(robot, settings, clock) as (_link, info, config):
                res.info = info
        except ROBOT_FAILURES as exc:
            _link_failed(res, exc)
            return res
        res.state, res.problems = identity_state(robot, info)
        if res.state != OK:
            res.problems.append("not written: the image is for another robot")
            return res
        if is_rop(robot.image):
            _store_rop_pull(res, dict(config.values), force=force)
            return res
        text, image = pull_text(info, config, date=date, tool=tool)
        res.fields, res.absent = len(image.values), image.absent
        bad = [p for p in check_doc(load_yaml(text, str(robot.image))) if p.severity == "error"]
        if bad:
            res.state = INVALID
            res.problems = [f"the robot's values do not validate ({bad[0].dotted}: {bad[0].message}); "
                            "not written"]
            return res
        _store_pull(res, text, image, force=force)
        return res

    return _run("pull", fleet, fleet.robots, PullResult, work, settings)


# ---------------------------------------------------------------- push


def push(fleet: FleetLike, settings: Settings | None = None, *, only: tuple[str, ...] | list[str] | str = (),
         dry_run: bool = False, force: bool = False) -> FleetResult[PushResult]:
    """Push each robot's image as working values, verified per robot (see ``robot push``)."""
    from p2cfg import argcheck

    settings = _settings(settings)
    names = argcheck.names(only, "only")
    argcheck.flag(dry_run, "dry_run")
    argcheck.flag(force, "force")
    fleet = as_fleet(fleet)
    robots = fleet.select(names)

    def work(robot: FleetRobot, clock: StopClock) -> PushResult:
        from p2cfg.flash import IMAGE_KIND, Wanted

        res = PushResult(robot, image=str(robot.image))
        image, _doc, problems = load_image(robot.image)
        if image is None:
            first = next(p for p in problems if p.severity == "error")
            where = f"{first.path}:{first.line}:{first.column}: " + (f"{first.key}: " if first.key else "")
            res.state, res.error = INVALID, where + first.message + "; nothing was sent"
            return res
        wanted = Wanted(str(robot.image), IMAGE_KIND, dict(image.values), image=image)
        try:
            with session(robot, settings, clock) as (link, info, config):
                res.info = info
                _push_session(res, link, dict(config.values), wanted, settings, dry_run, force)
        except ROBOT_FAILURES as exc:
            _link_failed(res, exc)
        if clock.stop.is_set() and res.state not in (VERIFIED, UNCHANGED, WOULD_SEND):
            res.state = INTERRUPTED
        return res

    return _run("push", fleet, robots, PushResult, work, settings)


def _push_session(res: PushResult, link: Any, live: dict[str, Any], wanted: Any,
                  settings: Settings, dry_run: bool, force: bool) -> None:
    from p2cfg.flash import plan_push, run_push
    from p2cfg.text import safe

    state, problems = identity_state(res.robot, res.info)
    if state != OK:
        res.state, res.problems = REFUSED, problems + ["nothing was sent"]
        return
    img_sub, live_sub = wanted.values.get("SubType"), live.get("SubType")
    if (img_sub is not None and live_sub is not None and not force
            and str(img_sub).lower() != str(live_sub).lower()):
        res.state = REFUSED
        res.problems = [f"the image is for a {safe(str(img_sub))!r} robot, this one is "
                        f"{safe(str(live_sub))!r}; nothing was sent (--force pushes it anyway)"]
        return
    try:
        plan = plan_push(wanted.values, live)
    except P2cfgError as exc:
        res.state, res.error, res.hint = REFUSED, str(exc), exc.hint
        return
    timeout = settings.timeout_for(res.robot)
    res.report = report = run_push(link, plan, readback_timeout=min(timeout, 2.0), dry_run=dry_run)
    if report.error:
        res.state, res.error = LOST, report.error
    elif not report.ok:
        res.state, why = report.verdict()
        res.problems.append(why)
    elif dry_run:
        res.state = WOULD_SEND if plan.to_send else UNCHANGED
    else:
        res.state = VERIFIED if report.sent else UNCHANGED


# ---------------------------------------------------------------- audit


class _FileCache:
    """Validation results of parameter files, shared by the robots of one audit.

    Each file is checked once: the first robot to ask checks it while the others
    wait for that result (the robots of a fleet mostly share one type file, and
    sixteen threads checking it at once would each parse it).
    """

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.results: dict[str, Future[Any]] = {}

    def check(self, path: str) -> Any:
        from p2cfg.kinds import check_file

        with self.lock:
            found = self.results.get(path)
            first = found is None
            if found is None:
                found = self.results[path] = Future()
        if first:
            try:
                found.set_result(check_file(path))
            except BaseException as exc:
                found.set_exception(exc)
        return found.result()


def _problems_of(path: str, problems: list[Any]) -> list[FileProblem]:
    return [FileProblem(path, p.line, p.column, p.message, p.dotted, p.severity) for p in problems]


class _RopPositions:
    """Where a ``.rop`` file sets a CONFIG field: ``position(("flash", NAME))``, as a YamlDoc says it."""

    def __init__(self, rop: Any) -> None:
        self.rop = rop

    def position(self, path: tuple[str, ...]) -> tuple[int, int]:
        from p2cfg.flash.keys import by_config

        name = "Name" if tuple(path) == ("identity", "name") else path[-1] if path else ""
        spec = by_config().get(name)
        entry = self.rop.entry(spec.key) if spec is not None else None
        return (entry.line, entry.column) if entry is not None else (1, 1)


def _image_of_rop(rop: Any, where: str) -> tuple[Any, Any, list[FileProblem]]:
    """A vendor ``.rop`` file as an image of the CONFIG values it sets (its other keys are FLASH only)."""
    from p2cfg.flash import Image
    from p2cfg.flash.convert import wanted_from_rop

    problems = _problems_of(where, rop.problems)
    if rop.errors:
        return None, None, problems
    values, _flash_only = wanted_from_rop(rop)
    # its Type/SubType/Name lines are its identity, as an image's identity block is
    identity = {k: values[f] for k, f in (("class", "Type"), ("subclass", "SubType"), ("name", "Name"))
                if isinstance(values.get(f), str) and values[f]}
    return Image(values, identity, path=where), _RopPositions(rop), problems


def load_image(path: Path) -> tuple[Any, Any, list[FileProblem]]:
    """A FLASH image (or ``.rop`` file) judged as ``p2cfg validate`` does: (Image or None, its
    document -- anything with ``position(path)`` -- and its problems)."""
    from p2cfg.flash.rop import is_rop, read_rop
    from p2cfg.yamlio import read_yaml

    where = str(path)
    if not path.exists():
        return None, None, [FileProblem(where, 1, 1, "no such image; 'p2cfg fleet pull' writes it")]
    if is_rop(path):
        try:
            return _image_of_rop(read_rop(path), where)
        except P2cfgError as exc:
            return None, None, [FileProblem(where, 1, 1, getattr(exc, "bare_message", str(exc)))]
    try:
        doc = read_yaml(path)
    except P2cfgError as exc:
        return None, None, [FileProblem(where, 1, 1, getattr(exc, "bare_message", str(exc)))]
    return _image_of_doc(doc, where)


def _image_of_doc(doc: Any, where: str) -> tuple[Any, Any, list[FileProblem]]:
    from p2cfg.flash import IMAGE_KIND, Image
    from p2cfg.kinds import check_doc
    from p2cfg.text import safe

    problems = _problems_of(where, check_doc(doc))
    if any(p.severity == "error" for p in problems):
        return None, doc, problems
    if doc.kind != IMAGE_KIND:
        return None, doc, problems + [FileProblem(
            where, 1, 1, f"kind {safe(str(doc.kind))!r}, expected a FLASH image (kind: {IMAGE_KIND})")]
    # check_doc judged it (image_from_data would check it again, with jsonschema: slowly)
    data = doc.data
    image = Image(dict(data.get("flash", {})), dict(data.get("identity", {})),
                  dict(data.get("source", {})), where, data.get("comment"))
    return image, doc, problems


def _audit_image(res: AuditResult) -> tuple[Any, Any]:
    """The robot's image and its parsed document (for positions), or (None, None)."""
    from p2cfg.text import safe

    image, doc, problems = load_image(res.robot.image)
    res.files += problems
    if image is None:
        return None, None
    if image.name is not None and image.name != res.robot.name:
        line, col = doc.position(("flash", "Name")) if "Name" in image.values else (1, 1)
        res.files.append(FileProblem(str(res.robot.image), line, col, f"the image is for robot "
                                     f"{safe(image.name)!r}, the fleet file names "
                                     f"{safe(res.robot.name)!r}", "flash.Name"))
    return image, doc


def _audit_drift(res: AuditResult, live: dict[str, Any], image: Any, doc: Any) -> None:
    from p2cfg.flash import differences

    for d in differences(live, image.values):
        line, col = doc.position(("flash", d.name))
        res.drift.append(Drift(d.name, d.live, d.wanted, d.unit, d.settable, line, col, d.absent))


def _ident_for_params(res: AuditResult, image: Any) -> tuple[str | None, str | None]:
    """The class and subclass to look the parameter files up with: the robot's, else the image's."""
    if res.info is not None and res.state not in (DIFFERENT,):
        return res.info.identity.robot_class, res.info.identity.subclass
    if image is not None and image.identity.get("subclass"):
        return image.identity.get("class"), image.identity["subclass"]
    return res.robot.robot_class, res.robot.subclass


def _audit_params(res: AuditResult, image: Any, doc: Any, cache: _FileCache) -> None:
    """The robot's parameter files, found as ARIA would, each valid; the name file agrees.

    The files are found from the directory listing and each is judged once per
    run as ``p2cfg validate`` judges it; only ARIA ``.p`` files are read as ARIA
    reads them, since validate does not check those.
    """
    from p2cfg.resources import params_dir

    pdir = params_dir(res.robot.params)
    if not pdir.is_dir():
        res.files.append(FileProblem(str(pdir), 1, 1, "the params directory does not exist"))
        return
    found = _locate_params(res, image, pdir)
    if found is None:
        return
    where, name_pos = str(pdir), (1, 1)
    if doc is not None:
        where = str(res.robot.image)
        name_pos = doc.position(("flash", "Name") if "Name" in image.values else ("identity", "name"))
    for entry in found.files:
        if entry.exists:
            res.params_files.append(entry.path)
        if entry.role == "name" and not entry.exists and res.robot.params is not None:
            typed = any(e.exists for e in found.files if e.role == "subclass")
            res.files.append(_no_name_file(res, pdir, where, name_pos, typed))
        if entry.exists and entry.format == "yaml":
            _judge_params_file(res, entry, cache)


def _locate_params(res: AuditResult, image: Any, pdir: Path) -> Any:
    """The files ARIA would load for the robot (``Located``), with ARIA's surprises as
    warnings; None, with the reason noted, when they cannot be found."""
    from p2cfg.params.lookup import locate, lookup

    robot_class, subclass = _ident_for_params(res, image)
    if not subclass:
        res.problems.append(f"{_no_subclass(res, image)}: the parameter files were not checked")
        return None
    try:
        found = locate(robot_class, subclass, res.robot.name, pdir)
        if any(e.exists and e.format == "aria" for e in found.files):
            # validate does not check ARIA's .p files; reading them as ARIA would does
            lookup(robot_class, subclass, res.robot.name, pdir)
    except P2cfgError as exc:
        res.files.append(FileProblem(str(pdir), 1, 1, str(exc)))
        return None
    # what ARIA would do differently (a type file found only by case, a .yaml and a .p
    # for one robot, ...): the files p2cfg shows are then not the ones ARIA loads
    # (a warning that starts with a file's name is about that file)
    named = {Path(e.path).name: e.path for e in found.files if e.exists}
    res.files += [FileProblem(named.get(w.split(":", 1)[0], str(pdir)), 1, 1, w, severity="warning")
                  for w in found.warnings]
    return found


def _no_subclass(res: AuditResult, image: Any) -> str:
    """Why the robot's subclass is unknown: what answered (nothing, another robot), and the image."""
    robot = ("the robot that answered is another one" if res.info is not None
             else "the robot did not answer")
    return robot + (" and there is no valid image" if image is None else " and its image names no subclass")


def _no_name_file(res: AuditResult, pdir: Path, where: str, pos: tuple[int, int],
                  typed: bool) -> FileProblem:
    """The note for a robot without a name file: information beside a type file (normal in
    ARIA, which then uses the type file alone); a warning when there is no type file either
    (ARIA then uses its built-in defaults, as ``p2cfg lookup`` says)."""
    from p2cfg.text import safe

    uses = "the type file alone" if typed else "its built-in defaults (there is no type file either)"
    return FileProblem(
        where, pos[0], pos[1], f"no name (override) file for robot {safe(res.robot.name)!r} in "
        f"{safe(str(pdir))}; ARIA will use {uses} (p2cfg name NEW --image FILE "
        "--params-dir DIR creates one)", "name" if where != str(pdir) else "",
        severity="info" if typed else "warning")


def _judge_params_file(res: AuditResult, entry: Any, cache: _FileCache) -> None:
    """One YAML parameter file, as validate judges it; a name file must name the robot."""
    from p2cfg.text import safe

    checked = cache.check(entry.path)
    res.files += _problems_of(entry.path, checked.problems)
    if entry.role == "name" and checked.robot_name not in (None, res.robot.name):
        line, col = checked.name_pos
        res.files.append(FileProblem(entry.path, line, col, f"the name file says "
                                     f"{safe(checked.robot_name)!r}, the fleet file and image "
                                     f"{safe(res.robot.name)!r}", "name"))


def _audit_state(res: AuditResult) -> str:
    if res.state in (UNREACHABLE, INTERRUPTED, DIFFERENT, SIMULATOR, INVALID):
        return res.state
    if any(f.severity == "error" for f in res.files):
        return INVALID
    return DRIFT if res.drift else OK


def audit(fleet: FleetLike, settings: Settings | None = None) -> FleetResult[AuditResult]:
    """Identity, CONFIG against the image key by key, parameter files, name file and image."""
    settings = _settings(settings)
    fleet = as_fleet(fleet)
    cache = _FileCache()

    def work(robot: FleetRobot, clock: StopClock) -> AuditResult:
        res = AuditResult(robot, image=str(robot.image))
        image, doc = _audit_image(res)
        try:
            with session(robot, settings, clock) as (_link, info, config):
                res.info = info
            res.state, res.problems = identity_state(robot, info)
            if image is not None and res.state != DIFFERENT:
                _audit_drift(res, dict(config.values), image, doc)
        except ROBOT_FAILURES as exc:
            _link_failed(res, exc)
        _audit_params(res, image, doc, cache)
        res.state = _audit_state(res)
        return res

    return _run("audit", fleet, fleet.robots, AuditResult, work, settings)


# ---------------------------------------------------------------- init


def expand_ports(ports: tuple[str, ...] | list[str], ranges: tuple[str, ...] | list[str]) -> list[str]:
    """The ports given, then every port of each ``[socket://]HOST:P1-P2`` range, each once."""
    import re

    from p2cfg.errors import SettingError
    from p2cfg.link import normalize_url
    from p2cfg.text import safe

    out = [normalize_url(p) for p in ports]
    for spec in ranges:
        m = re.fullmatch(r"(?:(socket|rfc2217)://)?(.+):(\d{1,5})-(\d{1,5})", spec)
        if not m:
            raise SettingError(f"{safe(spec)!r} is not a port range; write socket://HOST:P1-P2")
        scheme, host, lo, hi = m.group(1) or "socket", m.group(2), int(m.group(3)), int(m.group(4))
        if not 0 < lo <= hi <= 65535 or hi - lo >= 4096:
            raise SettingError(f"{safe(spec)!r}: the range must be 1..65535, low to high, at most "
                               "4096 ports")
        out += [f"{scheme}://{host}:{p}" for p in range(lo, hi + 1)]
    return list(dict.fromkeys(out))


def check_init_args(ports: tuple[str, ...] | list[str], ranges: tuple[str, ...] | list[str],
                    params: str | None) -> list[str]:
    """The ports ``fleet init`` asks (:func:`expand_ports`), each a URL p2cfg can open;
    refuses no ports at all and a ``params`` directory that does not exist."""
    import os

    from p2cfg.errors import ParamFileError, SettingError
    from p2cfg.fleet.model import check_port

    urls = expand_ports(ports, ranges)
    if not urls:
        raise SettingError("no ports given", hint="give --port URL (repeatable) or --port-range "
                           "socket://HOST:P1-P2")
    for url in urls:
        check_port(url)
    if params is not None and not os.path.isdir(params):
        raise ParamFileError("the params directory does not exist", path=params,
                             hint="give an existing directory (the robots' parameter files go "
                             "there), or leave out --params for p2cfg's own")
    return urls


def discover(ports: list[str], settings: Settings | None = None) -> FleetResult[RobotResult]:
    """Identify the robot on each port (for ``fleet init``)."""
    settings = _settings(settings)
    robots = [FleetRobot(name="", port=p, image=Path()) for p in ports]

    def judge(robot: FleetRobot, info: Any) -> tuple[str, list[str]]:
        return (SIMULATOR if info.simulator[0] else OK), []

    return _run("init", "", robots, RobotResult, _identify(settings, judge), settings)


@dataclass
class InitResult:
    path: str
    found: FleetResult[RobotResult]
    entries: list[Any] = field(default_factory=list)
    written: bool = False
    problems: list[str] = field(default_factory=list)

    def exit_code(self) -> int:
        if self.found.interrupted:
            return EXIT_INTERRUPTED
        if any(r.state in UNREACHABLE_STATES for r in self.found.robots):
            return EXIT_UNREACHABLE
        return EXIT_FAILED if self.problems or not self.written else EXIT_OK

    def as_dict(self) -> dict[str, Any]:
        return {"command": "fleet init", "fleet": self.path, "ok": self.exit_code() == EXIT_OK,
                "exit_code": self.exit_code(), "written": self.written,
                "interrupted": self.found.interrupted, "problems": list(self.problems),
                "robots": [r.as_dict() for r in self.found.robots]}


def _relative(path: str, base: Path) -> str:
    """``path`` (as the user gave it, relative to the working directory) relative to ``base``."""
    import os

    try:
        return Path(os.path.relpath(os.path.abspath(path), os.path.abspath(base))).as_posix()
    except ValueError:  # another drive (Windows)
        return os.path.abspath(path)


def check_init_target(out: str, *, force: bool = False) -> None:
    """Refuse an existing fleet file unless ``force``, and what the write guard refuses
    (:func:`p2cfg.fileio.check_target`): before any robot is asked; again on writing."""
    from p2cfg.fileio import check_target
    from p2cfg.kinds import FLEET

    check_target(out, kind=FLEET, force=force, new_only=not force)


def _another_robots(directory: Path, info: Any) -> Callable[[str], bool]:
    """Whether a file in ``directory`` is there and is another robot's image than ``info``'s."""
    from p2cfg.writeguard import kind_of, other_robot, robot_identity

    def theirs(file: str) -> bool:
        try:
            _kind, ident, _why = kind_of(directory / file, (directory / file).read_bytes())
        except (OSError, P2cfgError):
            return False
        return bool(ident) and other_robot(robot_identity(info), ident) is not None

    return theirs


def _unique_image(name: str, used: set[str], theirs: Callable[[str], bool] = lambda f: False) -> str:
    """``<name>.flash.yaml``, or ``<name>-2.flash.yaml``...: never one file for two names
    (compared case-folded, as a case-folding file system would), nor a file that is
    there and is another robot's image (``theirs``; attack #6)."""
    from p2cfg.flash import default_image_name
    from p2cfg.flash.image import IMAGE_SUFFIX

    file = default_image_name(name)
    stem, n = file[: -len(IMAGE_SUFFIX)], 2
    while file.casefold() in used or theirs(file):
        file, n = f"{stem}-{n}{IMAGE_SUFFIX}", n + 1
    used.add(file.casefold())
    return file


def init(out: str, found: FleetResult[RobotResult], *, images: str | None = None,
         params: str | None = None, force: bool = False) -> InitResult:
    """Write the fleet file for the robots :func:`discover` found (none written on a name clash)."""

    from p2cfg.flash import check_robot_name
    from p2cfg.fleet.model import DEFAULT_IMAGES, Entry, render_fleet
    from p2cfg.kinds import check_doc
    from p2cfg.text import safe
    from p2cfg.yamlio import load_yaml

    base = Path(out).parent
    result = InitResult(out, found)
    check_init_target(out, force=force)
    image_dir = _relative(images, base) if images else DEFAULT_IMAGES
    seen: dict[str, str] = {}
    files: set[str] = set()
    for res in found.robots:
        if res.info is None:
            continue
        ident = res.info.identity
        try:
            check_robot_name(ident.name)
        except P2cfgError as exc:
            result.problems.append(f"{safe(res.robot.port)}: {safe(str(exc))}; a fleet file cannot "
                                   "name this robot")
            continue
        if ident.name in seen:
            result.problems.append(f"two robots call themselves {safe(ident.name)!r} ({safe(seen[ident.name])} "
                                   f"and {safe(res.robot.port)}); give one another name first")
            continue
        seen[ident.name] = res.robot.port
        result.entries.append(Entry(
            ident.name, res.robot.port,
            f"{image_dir}/{_unique_image(ident.name, files, _another_robots(base / image_dir, res.info))}",
            ident.robot_class, ident.subclass, res.info.serial, res.info.simulator[0]))
    if result.problems or not result.entries or found.interrupted:
        return result
    text = render_fleet(result.entries, params=_relative(params, base) if params else None)
    bad = [p for p in check_doc(load_yaml(text, out)) if p.severity == "error"]
    if bad:  # pragma: no cover - defensive: names and ports were checked
        result.problems.append(f"the fleet file would not validate: {bad[0].message}")
        return result
    write_file(Path(out), text, force=force, new_only=not force)
    result.written = True
    return result
