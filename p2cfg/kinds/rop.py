"""``.rop``: the vendor's FLASH backup (``Rover.rop``), a robot's FLASH image in its own text.

Recognised by its name (``*.rop``); read and written by :mod:`p2cfg.flash.rop` (the
grammar, keys and ranges from the schema, byte-preserving edits), written by ``robot
pull FILE.rop``, ``robot convert`` and ``fleet pull`` (:mod:`p2cfg.flash.image`).  It
names its robot with its ``Name`` key.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from p2cfg.kinds.base import Kind, Recognised

if TYPE_CHECKING:
    from p2cfg.validation.runner import FileResult

ROP = "rop"


def recognise(path: str, raw: bytes) -> Recognised:
    """A ``.rop`` that parses, with its robot's identity; else ``"unreadable"`` and why."""
    from p2cfg.flash.rop import decode, parse
    from p2cfg.writeguard import ident

    rop = parse(decode(raw), path)
    if rop.errors:
        first = rop.errors[0]
        key = f"{first.path[0]}: " if first.path else ""
        return "unreadable", {}, f"{key}{first.message}"
    values = rop.values
    return ROP, ident(values.get("Name"), values.get("SubType"), values.get("SerNum")), ""


def check_path(path: str) -> FileResult:
    """Its grammar, keys and ranges (:func:`p2cfg.flash.rop.read_rop`), and its Name."""
    from p2cfg.errors import ParamFileError
    from p2cfg.flash.rop import read_rop
    from p2cfg.validation.runner import FileResult
    from p2cfg.yamlio import Problem

    try:
        rop = read_rop(path)
    except ParamFileError as exc:
        return FileResult(path, [Problem(1, 1, (), "unreadable", exc.bare_message)])
    entry = rop.entry("Name")
    pos = (entry.line, entry.column) if entry is not None else (1, 1)
    return FileResult(path, sorted(rop.problems, key=lambda p: (p.line, p.column)), ROP,
                      rop.name, pos)


KIND = Kind(ROP, "a .rop file", suffixes=(".rop",), yaml=False,
            new_hint="pull one first: p2cfg robot pull FILE.rop (or copy the vendor's backup)",
            noun="the .rop", recognise=recognise, check_path=check_path, image=True,
            name_path=("Name",))
