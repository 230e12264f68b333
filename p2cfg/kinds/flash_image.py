"""``kind: flash-image``: a robot's FLASH values as YAML (``Rover.flash.yaml``).

Read with :func:`p2cfg.flash.read_image`, written by ``robot pull``, ``fleet pull``,
``robot convert`` and ``calibrate --image`` (:mod:`p2cfg.flash.image`).  Named
``NAME.flash.yaml`` (:func:`default_image_name`); beyond its schema, every CONFIG value
must be a whole number (:func:`p2cfg.flash.fields.whole_number_problems`).  One that does
not read is never replaced without ``--force``: it may hold what a new pull would lose.
"""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

from p2cfg.kinds.base import Kind

if TYPE_CHECKING:
    from p2cfg.yamlio import Problem, YamlDoc

FLASH = "flash-image"
IMAGE_SUFFIX = ".flash.yaml"
#: file names derived from robot names are capped at this many characters (before the suffix)
MAX_STEM = 64

_STEM_BAD = re.compile(r"[^A-Za-z0-9_.+-]+")
#: names Windows reserves for devices, with any extension (``CON.flash.yaml`` is CON)
WINDOWS_RESERVED = frozenset(["CON", "PRN", "AUX", "NUL", *(f"COM{i}" for i in range(10)),
                              *(f"LPT{i}" for i in range(10))])


def safe_stem(name: str, *, fallback: str = "robot") -> str:
    """A file-name stem from an untrusted robot name: no separators, ``..``, NUL or controls,
    and no name Windows reserves (``CON`` becomes ``CON_``)."""
    stem = _STEM_BAD.sub("_", name)
    stem = re.sub(r"\.{2,}", "_", stem).strip("._-")
    stem = stem[:MAX_STEM].rstrip("._-") or fallback
    first, dot, rest = stem.partition(".")
    if first.upper() in WINDOWS_RESERVED:
        stem = f"{first}_{dot}{rest}"
    return stem


def default_image_name(robot_name: str) -> str:
    """``<name>.flash.yaml`` for a robot name, made safe."""
    return safe_stem(robot_name) + IMAGE_SUFFIX


def identity(data: dict[str, Any]) -> dict[str, str]:
    """The robot an image is for: its FLASH Name, SubType and SerialNumber (else ``identity:``)."""
    from p2cfg.writeguard import ident

    flash: dict[str, Any] = data["flash"] if isinstance(data.get("flash"), dict) else {}
    given: dict[str, Any] = data["identity"] if isinstance(data.get("identity"), dict) else {}
    return ident(flash.get("Name", given.get("name")), flash.get("SubType", given.get("subclass")),
                 flash.get("SerialNumber"))


def image_identity(image: Any) -> dict[str, str]:
    """The identity of a read :class:`p2cfg.flash.Image` (a FLASH image or a ``.rop`` file)."""
    from p2cfg.writeguard import ident

    values = image.values
    return ident(values.get("Name", image.identity.get("name")),
                 values.get("SubType", image.identity.get("subclass")),
                 values.get("SerialNumber", values.get("SerNum")))


def check(doc: YamlDoc) -> list[Problem]:
    """CONFIG values that are not whole numbers (the schema says only "number")."""
    from p2cfg.flash.fields import whole_number_problems
    from p2cfg.yamlio import Problem

    if not isinstance(doc.data, dict):
        return []
    return [Problem(*doc.position(path), path, "not-integer", message)
            for path, message in whole_number_problems(doc.data)]


def robot_name(doc: YamlDoc, path: str) -> tuple[str | None, tuple[int, int]]:
    """``name:``, ``robot: {name: ...}``, or the ``Name`` key of any section."""
    data = doc.data if isinstance(doc.data, dict) else {}
    if isinstance(data.get("name"), str):
        return data["name"], doc.position(("name",))
    robot = data.get("robot")
    if isinstance(robot, dict) and isinstance(robot.get("name"), str):
        return robot["name"], doc.position(("robot", "name"))
    for section, body in data.items():
        if isinstance(body, dict) and isinstance(body.get("Name"), str):
            return body["Name"], doc.position((section, "Name"))
    return None, (1, 1)


KIND = Kind(FLASH, "a FLASH image", suffixes=(".flash.yaml", ".flash.yml"), strict=True,
            new_hint="pull one first: p2cfg robot pull FILE.flash.yaml", noun="the image",
            identity=identity, check=check, robot_name=robot_name, image=True,
            wants_name_file=True)
