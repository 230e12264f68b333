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
must be unique: the schema cannot say so, :func:`fleet_problems` does, and the
validation runner calls it for every ``kind: fleet`` file.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from p2cfg.errors import ParamFileError, SettingError

KIND = "fleet"
VERSION = 1
DEFAULT_IMAGES = "images"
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


#: the Problem code of a port URL that cannot be opened as written (a robot's own failure at
#: run time: :func:`load_fleet` lets it through, the fleet commands report that robot)
BAD_PORT = "bad-port"
#: sim:// options that name a file (relative to the fleet file)
SIM_FILE_OPTIONS = ("flash", "truth")


def fleet_problems(doc: Any) -> list[Any]:
    """What the schema cannot say: two robots with one name, one port for two robots, a port
    URL that names no port p2cfg can open."""
    from p2cfg.text import safe
    from p2cfg.yamlio import Problem

    data = doc.data if isinstance(doc.data, dict) else {}
    robots = data.get("robots")
    if not isinstance(robots, list):
        return []
    out: list[Problem] = _port_problems(doc, robots)
    for key, what in (("name", "name"), ("port", "port")):
        first: dict[str, int] = {}
        for i, entry in enumerate(robots):
            if not isinstance(entry, dict) or not isinstance(entry.get(key), str):
                continue
            value = entry[key]
            norm = _port_key(value) if key == "port" else value
            if norm in first:
                line, col = doc.position(("robots", i, key))
                other, _ = doc.position(("robots", first[norm], key))
                out.append(Problem(line, col, ("robots", i, key), f"duplicate-{key}",
                                   f"a second robot with the {what} {safe(value)!r}; the first is on "
                                   f"line {other}"))
            else:
                first[norm] = i
    return out + _image_problems(doc, data, robots)


def _image_problems(doc: Any, data: dict[str, Any], robots: list[Any]) -> list[Any]:
    """Two robots whose images are one file, or an image that is the fleet file (review #1, #2)."""
    from p2cfg.flash import default_image_name
    from p2cfg.text import safe
    from p2cfg.writeguard import target_key
    from p2cfg.yamlio import Problem

    base = fleet_dir(doc.source)
    defaults = data.get("defaults")
    images_dir = defaults.get("images", DEFAULT_IMAGES) if isinstance(defaults, dict) else DEFAULT_IMAGES
    if not isinstance(images_dir, str):
        return []
    me = target_key(doc.source) if os.path.exists(doc.source) else None
    out: list[Problem] = []
    first: dict[str, int] = {}
    for i, entry in enumerate(robots):
        if not isinstance(entry, dict) or not isinstance(entry.get("name"), str):
            continue
        image = entry.get("image")
        if image is not None and not isinstance(image, str):
            continue
        try:
            path = _resolve(base, image) if image else _resolve(base, images_dir) / default_image_name(entry["name"])
            key = target_key(path)
        except (OSError, ValueError):
            continue
        line, col = doc.position(("robots", i, "image" if image else "name"))
        where = ("robots", i, "image")
        if key == me:
            out.append(Problem(line, col, where, "image-is-fleet-file",
                               "the image is this fleet file; a pull would replace it"))
        elif key in first and robots[first[key]].get("name") == entry["name"]:
            continue  # one name twice: reported as such
        elif key in first:
            other, _ = doc.position(("robots", first[key]))
            out.append(Problem(line, col, where, "duplicate-image",
                               f"the image {safe(str(path))!r} is one file with the image of the "
                               f"robot on line {other}; each robot needs its own"))
        else:
            first[key] = i
    return out


def _port_key(url: str) -> str:
    from p2cfg.link import normalize_url

    return normalize_url(url)


def _port_problems(doc: Any, robots: list[Any]) -> list[Any]:
    from p2cfg.errors import PortURLError
    from p2cfg.text import safe
    from p2cfg.yamlio import Problem

    base = fleet_dir(doc.source)
    out = []
    for i, entry in enumerate(robots):
        port = entry.get("port") if isinstance(entry, dict) else None
        if not isinstance(port, str):
            continue
        try:
            check_port(resolve_port(port, base))
        except PortURLError as exc:
            line, col = doc.position(("robots", i, "port"))
            out.append(Problem(line, col, ("robots", i, "port"), BAD_PORT, safe(str(exc))))
    return out


def check_port(url: str) -> None:
    """Raise :class:`p2cfg.errors.PortURLError` for a port URL that names no port p2cfg can
    open (the checks :class:`p2cfg.link.Link` makes on opening), without opening anything."""
    import serial

    from p2cfg.errors import PortURLError
    from p2cfg.link import _check_address, normalize_url, scheme_of

    check_blank(url)
    url = normalize_url(url)
    if scheme_of(url) == "serial":
        return  # a device: whether it exists depends on the machine
    if scheme_of(url) == "sim":
        _check_sim(url)
        return
    _check_address(url)
    try:
        serial.serial_for_url(url, do_not_open=True)
    except ValueError as exc:
        raise PortURLError(f"cannot open {url!r}: {exc}") from exc
    except serial.SerialException:  # pragma: no cover - only opening fails this way
        pass


def check_blank(url: str) -> None:
    """A blank port (spaces only) is a PortURLError in words, before anything tries to open it."""
    from p2cfg.errors import PortURLError

    if not url.strip():
        raise PortURLError("the port is blank: no port URL",
                           hint="give a port URL: /dev/ttyUSB0, socket://HOST:PORT or sim://MODEL")


def _check_sim(url: str) -> None:
    from urllib.parse import parse_qsl, urlsplit

    import serial

    from p2cfg.errors import PortURLError
    from p2cfg.sim.protocol_sim import robot_from_url

    if any(k.lower() == "robot" for k, _ in parse_qsl(urlsplit(url).query)):
        return  # a robot shared in this process: only the running program knows it
    try:
        robot_from_url(url)
    except serial.SerialException as exc:
        raise PortURLError(f"cannot open {url}: {exc}",
                           hint="check the sim:// URL ('p2cfg sim --help' lists models, options "
                           "and faults)") from exc


def resolve_port(url: str, base: Path) -> str:
    """``url`` with the files a sim:// URL names (``flash=``, ``truth=``) relative to ``base``
    (the fleet file's directory), as the fleet file's other paths are."""
    from urllib.parse import quote, unquote_plus

    from p2cfg.link import scheme_of

    if scheme_of(url) != "sim" or "?" not in url:
        return url
    head, query = url.split("?", 1)
    pieces = []
    for piece in query.split("&"):
        key, eq, value = piece.partition("=")
        if eq and value and key.lower() in SIM_FILE_OPTIONS:
            piece = f"{key}={quote(str(_resolve(base, unquote_plus(value))), safe='/:~')}"
        pieces.append(piece)
    return head + "?" + "&".join(pieces)


def fleet_dir(source: str | os.PathLike[str]) -> Path:
    """The directory a fleet file's relative paths are relative to: the directory of the file
    itself, also when ``source`` is a symlink to it (a link elsewhere does not change what the
    file names; validate and every fleet command use this one)."""
    if os.path.islink(source):
        return Path(os.path.realpath(source)).parent
    return Path(source).parent


def _resolve(base: Path, value: str) -> Path:
    path = Path(os.path.expanduser(value))
    return path if path.is_absolute() else base / path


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
    from p2cfg.validation.runner import check_file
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
