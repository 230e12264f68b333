"""ARIA's robot subtypes and their built-in defaults: the names lookup and import share.

ARIA (``ArRobot::madeConnection``) knows 53 subtype strings; for each it has
built-in defaults (``ArRobotTypes.cpp``), and it loads ``params/<subtype>.p``
(the subtype lower-cased with C ``tolower``) on top of them.  p2cfg's built-in
defaults are its shipped type files, which are dumps of ARIA's.  This module
imports nothing else of :mod:`p2cfg.params` but the model, so the reader
(:mod:`p2cfg.params.aria`) and the lookup (:mod:`p2cfg.params.lookup`) both
build on it without importing each other.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

from p2cfg.params.model import KIND_TYPE, load_catalog, load_schema

#: every subtype ARIA has built-in defaults for -> stem of the shipped type file
#: holding those defaults (None: ARIA has them but p2cfg does not know them)
BUILTIN_SUBTYPES: dict[str, str | None] = {
    **{
        s: s
        for s in (
            "p2dx",
            "p2ce",
            "p2de",
            "p2df",
            "p2d8",
            "p2d8+",
            "p2at",
            "p2at8",
            "p2at8+",
            "p2it",
            "p2pb",
            "p2pp",
            "p3dx",
            "p3at",
            "p3dx-sh",
            "p3at-sh",
            "p3atiw-sh",
            "p3dx-sh-lms1xx",
            "p3at-sh-lms1xx",
            "p3dx-sh-lms500",
            "p3at-sh-lms500",
            "amigo",
            "amigo-sh",
            "amigo-sh-tim3xx",
            "perfpb",
            "perfpb+",
            "peoplebot-sh",
            "peoplebot-sh-lms1xx",
            "peoplebot-sh-lms500",
            "pion1m",
            "pion1x",
            "pionat",
            "psos1m",
            "psos1x",
            "psos43m",
            "powerbot",
            "powerbot-sh",
            "powerbot-sh-uarcs",
            "powerbot-sh-lms500",
            "patrolbot-sh",
            "wheelchair-sh",
            "seekur",
            "seekurjr",
            "mt400",
            "pioneer-lx",
            "pioneer-lx-ld",
        )
    },
    "amigo-sh-tim5xx": "amigo-sh-tim3xx",
    "researchpb": "researchPB",
    "researchpb-lms500": "researchPB-lms500",
    "marc_devel": "pioneer-lx",
    "lx": "pioneer-lx",
    "lynx": "pioneer-lx",
    "mappr": None,
}

#: ARIA's one special case of file name: the subtype marc_devel reads pioneer-lx.p
FILE_ALIASES = {"marc_devel": "pioneer-lx"}

MAX_SUBTYPE = 254  # ARIA copies the subtype into a 255-byte buffer

_LOWER = str.maketrans("ABCDEFGHIJKLMNOPQRSTUVWXYZ", "abcdefghijklmnopqrstuvwxyz")


def ascii_lower(text: str) -> str:
    """Lower-case A-Z only, as C ``tolower`` in the "C" locale."""
    return text.translate(_LOWER)


def file_stem(subclass: str) -> str:
    """The stem of the file ARIA loads for a subclass: ``params/<stem>.p``."""
    sub = ascii_lower(subclass[:MAX_SUBTYPE])
    return FILE_ALIASES.get(sub, sub)


def is_known(subclass: str) -> bool:
    """Whether ARIA has built-in defaults for a subclass (any case)."""
    return ascii_lower(subclass[:MAX_SUBTYPE]) in BUILTIN_SUBTYPES


def generic_defaults() -> dict[str, Any]:
    """ARIA's generic defaults (``ArRobotGeneric``): the schema's ``default`` values."""
    schema = load_schema(KIND_TYPE)
    out: dict[str, Any] = {"kind": KIND_TYPE}
    for sname in load_catalog().sections:
        sdef = schema["$defs"][schema["properties"][sname]["$ref"].rsplit("/", 1)[-1]]
        out[sname] = {k: v["default"] for k, v in sdef["properties"].items() if "default" in v}
    return out


def builtin_defaults(
    subclass: str, defaults_dir: str | os.PathLike[str] | None = None
) -> tuple[dict[str, Any], str]:
    """(the built-in defaults ARIA starts from for a subclass, where p2cfg read them).

    A known subclass with a shipped type file gives that file (read from
    ``defaults_dir``, the shipped params directory unless given); any other
    subclass gives :func:`generic_defaults` and ``"generic"``.  A shipped file
    that cannot be read raises :class:`p2cfg.errors.ParamFileError`.
    """
    from p2cfg.params.io import load_param_file_shared
    from p2cfg.params.names import safe_join
    from p2cfg.resources import default_params_dir

    dstem = BUILTIN_SUBTYPES.get(ascii_lower(subclass[:MAX_SUBTYPE]))
    if dstem is None:
        return generic_defaults(), "generic"
    ddir = Path(defaults_dir) if defaults_dir is not None else default_params_dir()
    path = safe_join(ddir, f"{dstem}.yaml")
    return load_param_file_shared(path), str(ddir / f"{dstem}.yaml")


