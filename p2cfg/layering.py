"""Parameter sets as wholes: layered as ARIA applies them, and compared by section and key.

:func:`layer` merges a type file and name files in order (:func:`merge`, ARIA's rules
from :mod:`p2cfg.params.model`), :func:`layering_warnings` says what in an order of
files is unlike ARIA, and :func:`semantic_diff` lists the differences of two sets
(``params diff``).  Re-exported by :mod:`p2cfg.editing`, where they were.
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from typing import Any

from p2cfg.validation.fast import json_equal


def merge(base: dict[str, Any], overlay: dict[str, Any]) -> tuple[dict[str, Any], list[str]]:
    """``overlay`` (a name file) over ``base`` (a type file), as ARIA applies them."""
    try:
        from p2cfg.params.model import merge as params_merge

        return params_merge(base, overlay)
    except ImportError:  # pragma: no cover - fallback: by section and key
        out = {k: (dict(v) if isinstance(v, dict) else v) for k, v in base.items()}
        for s, body in overlay.items():
            if s in ("kind", "name") or not isinstance(body, dict):
                continue
            out.setdefault(s, {}).update(body)
        return out, []


def layer(layers: Iterable[dict[str, Any]]) -> tuple[dict[str, Any], list[str]]:
    """Parameter sets merged in order (a type file, then name files), as ARIA applies them.

    Each later set replaces the keys it holds (:func:`merge`); returns the result and
    the notes about values ARIA would not apply.  ``layers`` is read one set at a time
    (a generator that reads files reads each just before it is merged) and must not be
    empty.
    """
    sets = iter(layers)
    data = next(sets)
    notes: list[str] = []
    for other in sets:
        data, more = merge(data, other)
        notes.extend(more)
    return data, notes


def layering_warnings(files: list[tuple[str, Any]]) -> list[str]:
    """What is unlike ARIA in layering ``files`` (path, kind) in this order.

    ARIA applies at most one robot-type file (``params/<subclass>.p``), first, and
    then at most one robot-name file (``params/<name>.p``) on top of it.
    """
    out: list[str] = []
    types = [i for i, (_, kind) in enumerate(files) if kind == "robot-type"]
    names = [i for i, (_, kind) in enumerate(files) if kind == "robot-name"]
    if len(types) > 1:
        out.append(f"{files[types[1]][0]} is a second robot-type file (after {files[types[0]][0]}); "
                   "ARIA loads one type file per robot, so this mix is not what any robot gets")
    if types and names and names[0] < types[0]:
        out.append(f"the name file {files[names[0]][0]} comes before the type file "
                   f"{files[types[0]][0]}; ARIA applies the type file first and the name file "
                   "on top: give the type file first")
    if len(names) > 1:
        out.append(f"{files[names[1]][0]} is a second robot-name file (after {files[names[0]][0]}); "
                   "ARIA loads one name file per robot")
    return out


def semantic_diff(a: Any, b: Any) -> list[tuple[str, str, Any, Any]]:
    """Differences by section and key: ``(op, key, old, new)`` with op ``-``, ``+`` or ``~``.

    List records (SonarUnit/IRUnit) are compared by their ``index``.
    """
    out: list[tuple[str, str, Any, Any]] = []
    _MISSING = object()

    def walk(x: Any, y: Any, prefix: str) -> None:
        if x is _MISSING and isinstance(y, dict):
            x = {}
        elif y is _MISSING and isinstance(x, dict):
            y = {}
        if isinstance(x, dict) and isinstance(y, dict):
            for k in list(x) + [k for k in y if k not in x]:
                name = f"{prefix}.{k}" if prefix else str(k)
                walk(x.get(k, _MISSING), y.get(k, _MISSING), name)
            return
        if (isinstance(x, list) and isinstance(y, list)
                and all(isinstance(e, dict) and "index" in e for e in x + y)):
            xi = {e["index"]: e for e in x}
            yi = {e["index"]: e for e in y}
            for idx in sorted(set(xi) | set(yi), key=lambda i: (str(type(i)), i)):
                walk(xi.get(idx, _MISSING), yi.get(idx, _MISSING), f"{prefix}[{idx}]")
            return
        if x is _MISSING:
            out.append(("+", prefix, None, y))
        elif y is _MISSING:
            out.append(("-", prefix, x, None))
        elif not json_equal(x, y) and not (_is_nan(x) and _is_nan(y)):
            out.append(("~", prefix, x, y))

    walk(a, b, "")
    return out


def _is_nan(v: Any) -> bool:
    return isinstance(v, float) and math.isnan(v)
