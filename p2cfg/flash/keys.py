"""The key table of the vendor tool's ``.rop`` files, from the FLASH schema.

``schemas/flash-image.schema.json`` lists every ``.rop`` key in file order
(``x-rop-order``) and describes each in ``$defs/rop-keys``: value kind, range,
unit, meaning, the comment p2cfg writes after it, and the CONFIG field that
carries the same value (``x-config``; matched by name and meaning, not
confirmed by a vendor source).  Conversion, push, show and validation all read
this one table.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from p2cfg.errors import SettingError

from .fields import field_specs, image_schema

#: values ARCOScf's files hold: integers, strings, digit strings (sonar ping sequences)
INTEGER, STRING, DIGITS = "integer", "string", "digits"


@dataclass(frozen=True)
class RopKey:
    """One ``.rop`` key as the schema describes it."""

    key: str
    kind: str
    minimum: int | None
    maximum: int | None
    unit: str | None
    group: str
    description: str
    config: str | None
    comment: str
    max_length: int | None = None
    pattern: str | None = None
    #: what ``pattern`` allows, in words (the schema's ``x-pattern-message``)
    pattern_message: str | None = None
    command: int | None = None
    command_name: str | None = None
    command_arg: tuple[tuple[int, int], ...] = ()
    command_note: str | None = None

    @property
    def settable(self) -> bool:
        """A push can set (and verify) its working value: its CONFIG field is settable."""
        if self.config is None:
            return False
        return field_specs()[self.config].settable

    def parse(self, text: str) -> tuple[Any, str | None]:
        """``(value, None)`` for a good value text, ``(None, message)`` for a bad one."""
        if self.kind == INTEGER:
            if not re.fullmatch(r"[+-]?[0-9]+", text):
                return None, f"{text!r} is not an integer"
            value = int(text)
            if (self.minimum is not None and value < self.minimum) or (
                    self.maximum is not None and value > self.maximum):
                return None, f"{value} is outside range [{self.minimum}, {self.maximum}]"
            return value, None
        if text == "":
            return None, "empty: a .rop value needs at least one character"
        if self.max_length is not None and len(text) > self.max_length:
            return None, f"{_shown(text)} is {len(text)} characters long; at most {self.max_length}"
        if self.pattern is not None and not re.search(self.pattern, text):
            return None, f"{_shown(text)} is not allowed: {self.pattern_message or 'see the schema'}"
        return text, None

    def check(self, value: Any) -> str | None:
        """A problem with a typed value (None when it is good)."""
        if self.kind == INTEGER:
            if isinstance(value, bool) or not isinstance(value, int):
                return f"{value!r} is not an integer"
            return self.parse(str(value))[1]
        if not isinstance(value, str):
            return f"{value!r} is not a string"
        return self.parse(value)[1]

    def bumpstall_arg(self, value: int) -> int:
        """The BUMPSTALL #44 argument for a FLASH value (the two encodings differ)."""
        table = dict(self.command_arg)
        if value not in table:
            raise SettingError(f"{self.key}: no command argument for {value}")
        return table[value]


def _shown(text: str) -> str:
    """A value for a message: its repr, cut to 40 characters."""
    return repr(text) if len(text) <= 40 else repr(text[:37]) + "..."


def _key(name: str, d: dict[str, Any]) -> RopKey:
    return RopKey(
        key=name,
        kind=d["x-rop-value"],
        minimum=d.get("minimum"),
        maximum=d.get("maximum"),
        unit=d.get("x-unit"),
        group=d["x-group"],
        description=d.get("description", ""),
        config=d.get("x-config"),
        comment=d["x-rop-comment"],
        max_length=d.get("maxLength"),
        pattern=d.get("pattern"),
        pattern_message=d.get("x-pattern-message"),
        command=d.get("x-command"),
        command_name=d.get("x-command-name"),
        command_arg=tuple((int(k), int(v)) for k, v in (d.get("x-command-arg") or {}).items()),
        command_note=d.get("x-command-note"),
    )


@lru_cache(maxsize=1)
def _table() -> dict[str, RopKey]:
    schema = image_schema()
    props = schema["$defs"]["rop-keys"]["properties"]
    return {name: _key(name, props[name]) for name in schema["x-rop-order"]}


def rop_keys() -> dict[str, RopKey]:
    """Every ``.rop`` key, in the vendor tool's file order."""
    return _table()


def rop_groups() -> list[tuple[str, str]]:
    """``(group id, title)`` in display order."""
    return list(image_schema()["x-rop-groups"].items())


@lru_cache(maxsize=1)
def _folded() -> dict[str, str]:
    out: dict[str, str] = {}
    for name in _table():
        out[name.lower()] = name
    for name, spec in _table().items():
        if spec.config is not None:
            out.setdefault(spec.config.lower(), name)
    return out


def find_key(name: str) -> str | None:
    """The ``.rop`` key for ``name``: any case (as ArConfig matches), or a CONFIG field name."""
    return _folded().get(name.strip().lower())


def suggest(name: str) -> str:
    """``"; did you mean X?"`` for a close key, else ``""``."""
    import difflib

    close = difflib.get_close_matches(name.lower(), list(_folded()), n=3, cutoff=0.7)
    if not close:
        return ""
    return "; did you mean " + " or ".join(dict.fromkeys(_folded()[c] for c in close)) + "?"


def lookup(name: str) -> RopKey:
    """The :class:`RopKey` for ``name`` (see :func:`find_key`); unknown names raise SettingError."""
    found = find_key(name)
    if found is None:
        from p2cfg.text import safe

        raise SettingError(f"{safe(name)!r} is not a .rop key{suggest(name)}")
    return _table()[found]


def by_config() -> dict[str, RopKey]:
    """CONFIG field name -> the ``.rop`` key that carries the same value."""
    return {s.config: s for s in _table().values() if s.config is not None}


def grouped(values: dict[str, Any]) -> list[tuple[str, list[tuple[RopKey, Any]]]]:
    """``values`` (by .rop key) in display groups: ``[(title, [(key spec, value), ...]), ...]``."""
    table = _table()
    out = []
    for gid, title in rop_groups():
        rows = [(spec, values[k]) for k, spec in table.items() if spec.group == gid and k in values]
        if rows:
            out.append((title, rows))
    return out
