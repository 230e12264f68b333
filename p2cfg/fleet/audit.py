"""``fleet audit``: each robot against what was committed: its CONFIG against its image,
and the parameter files ARIA would load for it."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from p2cfg.errors import P2cfgError
from p2cfg.fleet.connect import ROBOT_FAILURES, _link_failed, _run, identity_state, session
from p2cfg.fleet.images import _FileCache, _problems_of, load_image
from p2cfg.fleet.model import FleetLike, FleetRobot, as_fleet
from p2cfg.fleet.results import (
    DIFFERENT,
    DRIFT,
    INTERRUPTED,
    INVALID,
    OK,
    SIMULATOR,
    UNREACHABLE,
    AuditResult,
    Drift,
    FileProblem,
    FleetResult,
    Settings,
    _settings,
)
from p2cfg.fleet.run import StopClock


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
