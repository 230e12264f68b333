"""``fleet init``: find the robots on the given ports (:func:`discover`) and write the fleet
file naming them (:func:`init`), with an image name for each."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from p2cfg.errors import EXIT_FAILED, EXIT_INTERRUPTED, EXIT_OK, EXIT_UNREACHABLE, P2cfgError
from p2cfg.fleet.connect import _identify, _run
from p2cfg.fleet.model import FleetRobot
from p2cfg.fleet.results import (
    OK,
    SIMULATOR,
    UNREACHABLE_STATES,
    FleetResult,
    RobotResult,
    Settings,
    _settings,
)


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
