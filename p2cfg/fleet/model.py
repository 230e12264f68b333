"""The fleet file (``kind: fleet``): reading it the way ``p2cfg validate`` judges it, writing it.

Shape (``schemas/fleet.schema.json`` is the single source of truth)::

    kind: fleet
    defaults: {params: params/}
    robots:
      - name: Rover
        port: socket://10.0.0.5:8101
        image: images/Rover.flash.yaml

Relative paths are relative to the fleet file's directory (the real file's, through a
symlink: :func:`fleet_dir`).  Names and ports
must be unique: the schema cannot say so, :func:`fleet_problems` does: the fleet kind's
check (:mod:`p2cfg.kinds.fleet`), which ``validate`` and :func:`load_fleet` run.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from p2cfg.errors import ParamFileError, SettingError

# the fleet kind (recognised, checked beyond its schema) is p2cfg.kinds.fleet; its names stay here too
from p2cfg.kinds.fleet import BAD_PORT as BAD_PORT
from p2cfg.kinds.fleet import DEFAULT_IMAGES as DEFAULT_IMAGES
from p2cfg.kinds.fleet import FLEET as KIND  # noqa: N811
from p2cfg.kinds.fleet import SIM_FILE_OPTIONS as SIM_FILE_OPTIONS
from p2cfg.kinds.fleet import _resolve as _resolve
from p2cfg.kinds.fleet import check_blank as check_blank
from p2cfg.kinds.fleet import check_port as check_port
from p2cfg.kinds.fleet import fleet_dir as fleet_dir
from p2cfg.kinds.fleet import fleet_problems as fleet_problems
from p2cfg.kinds.fleet import resolve_port as resolve_port

VERSION = 1
#: --jobs default: robots handled at once
DEFAULT_JOBS = 16


@dataclass(frozen=True)
class FleetRobot:
    """One robot of a fleet, with the defaults applied and paths resolved."""

    name: str
    port: str
    image: Path
    params: Path | None = None
    robot_class: str | None = None
    subclass: str | None = None
    serial: str | None = None
    simulator: bool = False
    baud: int | str | None = None  # None: the command line's --baud
    timeout: float | None = None  # None: the command line's --timeout
    line: int = 1  # where the robot's entry starts in the fleet file
    #: ``port`` with its file options (sim://...?flash=) relative to the fleet file ("": same)
    resolved_port: str = ""

    @property
    def url(self) -> str:
        """The URL to open: :attr:`port` as the fleet file's directory resolves it."""
        return self.resolved_port or self.port

    def baud_rates(self, default: list[int] | None) -> list[int] | None:
        """The rates to try: the robot's own (``auto``: None), else the command line's."""
        if self.baud is None:
            return default
        if self.baud == "auto":
            return None
        return [int(self.baud)]


@dataclass
class Fleet:
    path: Path
    robots: list[FleetRobot]
    warnings: list[str] = field(default_factory=list)

    def select(self, names: list[str] | tuple[str, ...]) -> list[FleetRobot]:
        """The robots named (all when ``names`` is empty); an unknown name is an error."""
        if not names:
            return list(self.robots)
        known = {r.name: r for r in self.robots}
        unknown = [n for n in names if n not in known]
        if unknown:
            from p2cfg.errors import SettingError
            from p2cfg.text import safe

            raise SettingError(
                f"no robot named {', '.join(repr(safe(n)) for n in unknown)} in {self.path}",
                hint="robots in this fleet: " + ", ".join(safe(r.name) for r in self.robots),
            )
        return [r for r in self.robots if r.name in names]


#: what the fleet operations take: a Fleet, or the path of a fleet file
FleetLike = Fleet | str | os.PathLike[str]


def as_fleet(fleet: FleetLike) -> Fleet:
    """A :class:`Fleet`, or the fleet file at a path, read with :func:`load_fleet`."""
    if isinstance(fleet, Fleet):
        return fleet
    from p2cfg import argcheck

    if not isinstance(fleet, (str, os.PathLike)):
        raise SettingError(f"fleet must be a Fleet (load_fleet('fleet.yaml')) or a fleet file's "
                           f"path, not {fleet!r}")
    return load_fleet(argcheck.path(fleet, "fleet"))


def load_fleet(path: str | os.PathLike[str]) -> Fleet:
    """Read a fleet file; one that ``p2cfg validate`` rejects raises :class:`ParamFileError`."""
    from p2cfg.kinds import check_file
    from p2cfg.yamlio import read_yaml

    where = str(path)
    if not os.path.exists(where):
        raise ParamFileError("no such fleet file", path=where,
                             hint="write one with 'p2cfg fleet init FILE --port URL...'")
    result = check_file(where)
    # a bad port is that robot's failure, reported by the fleet command (validate: an error)
    errors = [p for p in result.problems if p.severity == "error" and p.code != BAD_PORT]
    if result.kind is not None and result.kind != KIND:  # its own errors are not the point
        raise ParamFileError(f"not a fleet file (kind: {result.kind}); expected kind: {KIND}",
                             path=where)
    if errors:
        first = errors[0]
        more = f" (and {len(errors) - 1} more; see 'p2cfg validate {where}')" if len(errors) > 1 else ""
        label = f"{first.dotted}: " if first.dotted else ""
        raise ParamFileError(label + first.message + more, path=where, line=first.line,
                             column=first.column)
    doc = read_yaml(where)
    base = fleet_dir(where)
    data = doc.data
    defaults = data.get("defaults") or {}
    images = _resolve(base, defaults.get("images", DEFAULT_IMAGES))
    robots = []
    for i, entry in enumerate(data["robots"]):
        def pick(key: str, entry: dict[str, Any] = entry) -> Any:
            return entry.get(key, defaults.get(key))

        from p2cfg.flash import default_image_name

        image = entry.get("image")
        params = pick("params")
        robots.append(FleetRobot(
            name=entry["name"],
            port=entry["port"],
            image=_resolve(base, image) if image else images / default_image_name(entry["name"]),
            params=_resolve(base, params) if params else None,
            robot_class=entry.get("class"),
            subclass=entry.get("subclass"),
            serial=entry.get("serial"),
            simulator=bool(pick("simulator")),
            baud=pick("baud"),
            timeout=pick("timeout"),
            line=doc.position(("robots", i))[0],
            resolved_port=resolve_port(entry["port"], base),
        ))
    warnings = [f"{where}:{p.line}:{p.column}: {p.message}" for p in result.problems
                if p.severity == "warning"]
    return Fleet(Path(where), robots, warnings)


# ---------------------------------------------------------------- writing


@dataclass
class Entry:
    """A robot found by ``fleet init``, as it goes into the file."""

    name: str
    port: str
    image: str
    robot_class: str | None = None
    subclass: str | None = None
    serial: str | None = None
    simulator: bool = False


def render_fleet(entries: list[Entry], *, params: str | None = None, comment: str | None = None) -> str:
    """The text of a fleet file: deterministic, every string quoted where YAML readers differ."""
    from p2cfg.flash import yaml_str

    lines = ["# p2cfg fleet: the robots 'p2cfg fleet status|pull|audit|push' work on",
             f"kind: {KIND}", f"version: {VERSION}"]
    if comment is not None:
        lines.append(f"comment: {yaml_str(comment)}")
    if params is not None:
        lines.append(f"defaults: {{params: {yaml_str(params)}}}")
    lines.append("robots:")
    for e in entries:
        lines.append(f"  - name: {yaml_str(e.name)}")
        lines.append(f"    port: {yaml_str(e.port)}")
        for key, value in (("class", e.robot_class), ("subclass", e.subclass), ("serial", e.serial)):
            if value is not None:
                lines.append(f"    {key}: {yaml_str(value)}")
        if e.simulator:
            lines.append("    simulator: true")
        lines.append(f"    image: {yaml_str(e.image)}")
    return "\n".join(lines) + "\n"
