"""Where the shipped params directory and schemas live.

An installed wheel carries them as ``p2cfg/_data/params`` and
``p2cfg/_data/schemas``; an editable install or a source checkout uses the
``params/`` and ``schemas/`` folders at the project root.
"""

from __future__ import annotations

import os
from pathlib import Path

_PKG = Path(__file__).resolve().parent


def _find(name: str) -> Path:
    installed = _PKG / "_data" / name
    if installed.is_dir():
        return installed
    return _PKG.parent / name


def default_params_dir() -> Path:
    """The params directory shipped with p2cfg."""
    return _find("params")


def schemas_dir() -> Path:
    """The directory holding p2cfg's JSON Schemas."""
    return _find("schemas")


def params_dir(explicit: str | os.PathLike[str] | None = None) -> Path:
    """The params directory in force: ``--params-dir``, ``$P2CFG_PARAMS``, the default."""
    if explicit:
        return Path(explicit)
    env = os.environ.get("P2CFG_PARAMS")
    if env:
        return Path(env)
    return default_params_dir()


def shipped_type_file(name: str) -> Path | None:
    """The shipped robot-type file a bare subclass name (``p3dx-sh``, in any case, as ARIA
    lower-cases it) stands for, or None: ``name`` is a path, or no shipped type has it."""
    if not name or any(ch in name for ch in "/\\.:") or name != name.strip():
        return None
    candidate = default_params_dir() / f"{name.lower()}.yaml"
    return candidate if candidate.is_file() else None
