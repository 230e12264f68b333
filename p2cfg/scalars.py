"""A setting's value as given on the command line, and as YAML text.

:func:`parse_value` types a command-line value by the schema at its key;
:func:`render_scalar` writes a scalar as YAML text (a string keeps the quoting style
it had), :func:`plain_ok` says whether a string may be written unquoted.  Used by
editing (:mod:`p2cfg.editing`) and by the settings view (:func:`p2cfg.reading.show_text`).
"""

from __future__ import annotations

import json
import math
import re
from typing import Any

from p2cfg.errors import SettingError
from p2cfg.yamlio import load_yaml, type_plain_scalar


def _types(sub: Any) -> list[str]:
    if not isinstance(sub, dict):
        return []
    t = sub.get("type")
    if isinstance(t, str):
        return [t]
    if isinstance(t, list):
        return [x for x in t if isinstance(x, str)]
    if "enum" in sub and all(isinstance(e, str) for e in sub["enum"]):
        return ["string"]
    if "const" in sub and isinstance(sub["const"], str):
        return ["string"]
    return []


def parse_value(text: str, sub: Any, where: str) -> Any:
    """A value given on the command line, typed by the schema at that key."""
    types = _types(sub)
    stripped = text.strip()
    if stripped[:1] in ("'", '"'):
        doc = load_yaml(f"v: {stripped}\n", "<value>")
        if doc.problems or not isinstance(doc.data, dict):
            raise SettingError(f"{where}: cannot read the quoted value {text!r}")
        return doc.data["v"]
    if types == ["string"]:
        return text
    value, ambiguous = type_plain_scalar(stripped)
    if ambiguous:
        raise SettingError(f"{where}: {stripped!r} is ambiguous; write true/false, a plain number, or quote it")
    if isinstance(value, str) and types and "string" not in types:
        words = {"number": "a number", "integer": "an integer", "boolean": "true or false",
                 "null": "empty (null)", "array": "a list", "object": "a mapping"}
        expected = " or ".join(words.get(t, t) for t in types)
        raise SettingError(f"{where}: {text!r} is not {expected}")
    if types == ["number"] and isinstance(value, int) and not isinstance(value, bool):
        value = float(value)
    return value


def _float_text(value: float) -> str:
    if math.isnan(value):
        return ".nan"
    if math.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    try:
        from p2cfg.params.model import yaml_float

        return yaml_float(value)
    except ImportError:  # pragma: no cover
        text = repr(value)
        return text if "." in text else text + ".0"


def plain_ok(s: str) -> bool:
    """``s`` reads back as itself when written unquoted (a key or a plain string)."""
    if not re.fullmatch(r"[A-Za-z/][A-Za-z0-9_./+-]*(?: [A-Za-z0-9_./+-]+)*", s):
        return False
    value, ambiguous = type_plain_scalar(s)
    return not ambiguous and value == s and not s.endswith((":", "-"))


def render_scalar(value: Any, *, style: str | None = None, given: str | None = None) -> str:
    """YAML text for a scalar; strings keep the old quoting style when there was one."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if given is not None and "e" not in given.lower():  # as typed, but never with an exponent
            v, amb = type_plain_scalar(given.strip())
            if not amb and isinstance(v, float) and (v == value or (math.isnan(v) and math.isnan(value))):
                return given.strip()
        return _float_text(value)
    if isinstance(value, str):
        if style == "'" and "\n" not in value and all(ch.isprintable() for ch in value):
            return "'" + value.replace("'", "''") + "'"
        if style == '"' or not plain_ok(value):
            return json.dumps(value, ensure_ascii=False)
        return value
    raise SettingError(f"cannot write a {type(value).__name__} here; set one value at a time")
