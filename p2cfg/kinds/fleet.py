"""``kind: fleet``: the fleet file (``fleet.yaml``), every robot of a lab with its port and image.

Read and written by :mod:`p2cfg.fleet.model` (``load_fleet``, ``render_fleet``); written by
``fleet init``.  What its schema cannot say is checked here (:func:`fleet_problems`): two
robots with one name, one port or one image file, an image that is the fleet file, a port
URL that names no port p2cfg can open.  Relative paths are relative to the fleet file's
directory (the real file's, through a symlink: :func:`fleet_dir`).  The write guard never
replaces a fleet file with a file of another kind.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from p2cfg.kinds.base import Kind

FLEET = "fleet"
DEFAULT_IMAGES = "images"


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
    from p2cfg.kinds.flash_image import default_image_name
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


KIND = Kind(FLEET, "a fleet file", precious=True, check=fleet_problems)
