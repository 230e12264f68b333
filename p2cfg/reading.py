"""Reading settings from parameter files, FLASH images and ``.rop`` files.

:func:`read_checked` reads a file that at least parses into a mapping,
:func:`read_param_set` one that is a parameter file (kind robot-type or robot-name),
:func:`read_values` and :func:`get_values` the values of addressed keys
(:mod:`p2cfg.addressing`), :func:`show_text` a compact YAML view of settings.
Nothing here writes (editing is :mod:`p2cfg.editing`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

# the domain gives the write guard the document kinds (it lies below them: p2cfg.writeguard)
from p2cfg import kinds as _kinds  # noqa: F401
from p2cfg.addressing import display_path, get_path, resolve, schema_of
from p2cfg.errors import ParamFileError, SettingError
from p2cfg.scalars import plain_ok, render_scalar
from p2cfg.validation.schema import Schema
from p2cfg.yamlio import YamlDoc, read_yaml


def read_checked(path: str | Path) -> YamlDoc:
    """A file that at least parses into a mapping (problems beyond that are allowed)."""
    doc = read_yaml(path)
    if not isinstance(doc.data, dict):
        first = doc.problems[0] if doc.problems else None
        why = f"{first.line}:{first.column}: {first.message}" if first else "not a mapping"
        raise ParamFileError(f"cannot read: {why}", path=str(path))
    return doc


#: the kinds that hold ARIA parameters, which are layered, drawn and loaded
PARAM_KINDS = ("robot-type", "robot-name")


def read_param_set(path: str | Path) -> YamlDoc:
    """A parameter file (kind robot-type or robot-name) that parses into a mapping.

    A ``.rop`` file, a FLASH image, a fleet file or a file without ``kind`` raises
    :class:`ParamFileError`: their keys are not ARIA parameters, so layering, drawing
    or loading them would invent a robot from the defaults.
    """
    from p2cfg.flash.rop import is_rop

    if is_rop(path):
        import shlex

        from p2cfg.text import safe

        shown = safe(shlex.quote(str(path)))
        raise ParamFileError("is a .rop file (the vendor tool's FLASH parameters), not a parameter "
                             "file (kind robot-type or robot-name)", path=str(path),
                             hint=f"p2cfg params show {shown} shows it; p2cfg robot show --diff {shown} "
                             "compares it with a robot")
    doc = read_checked(path)
    kind = doc.data.get("kind")
    if kind not in PARAM_KINDS:
        from p2cfg.text import safe

        what = f"a {safe(str(kind))} file" if isinstance(kind, str) else "a file without a kind: key"
        raise ParamFileError(f"is {what}, not a parameter file (kind robot-type or robot-name)",
                             path=str(path), hint="give the robot's type file, then its name file")
    return doc


def read_values(path: str | Path, keys: list[str]) -> list[tuple[str, Any]]:
    """``(key as shown, value)`` for ``keys`` of a parameter file, FLASH image or ``.rop`` file."""
    from p2cfg.flash.rop import is_rop

    if is_rop(path):
        return _rop_values(path, keys)
    doc = read_checked(path)
    return get_values(doc.data, schema_of(doc), keys)


def _rop_values(path: str | Path, keys: list[str]) -> list[tuple[str, Any]]:
    from p2cfg.flash.keys import lookup
    from p2cfg.flash.rop import read_valid

    values = read_valid(path).values
    out = []
    for key in keys:
        spec = lookup(key)
        if spec.key not in values:
            raise SettingError(f"{spec.key}: not in {path} (a partial .rop file)")
        out.append((spec.key, values[spec.key]))
    return out


def get_values(data: Any, schema: Schema | None, keys: list[str]) -> list[tuple[str, Any]]:
    out = []
    for key in keys:
        ypath = resolve(data, schema, key, editing=False)
        out.append((display_path(data, ypath), get_path(data, ypath)))
    return out


def show_text(data: Any) -> str:
    """A compact YAML view of settings (no comments), as p2cfg writes them."""
    lines: list[str] = []

    def scalar(v: Any) -> str:
        if isinstance(v, dict):
            return "{" + ", ".join(
                f"{k if plain_ok(k) else render_scalar(k)}: {scalar(x)}" for k, x in v.items()
            ) + "}"
        if isinstance(v, list):
            return "[" + ", ".join(scalar(x) for x in v) + "]"
        return render_scalar(v)

    for k, v in (data.items() if isinstance(data, dict) else []):
        key = k if plain_ok(k) else render_scalar(k)
        if isinstance(v, dict):
            lines.append(f"{key}:" + ("" if v else " {}"))
            for k2, v2 in v.items():
                key2 = k2 if plain_ok(k2) else render_scalar(k2)
                if isinstance(v2, list) and v2:
                    lines.append(f"  {key2}:")
                    lines.extend(f"    - {scalar(e)}" for e in v2)
                else:
                    lines.append(f"  {key2}: {scalar(v2)}")
        else:
            lines.append(f"{key}: {scalar(v)}")
    return "\n".join(lines) + ("\n" if lines else "")
