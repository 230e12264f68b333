"""Addressing settings in a parameter file or FLASH image as ARIA users name them.

``RobotRadius``, or ``Section.Key`` where a key name repeats in several sections
(``Laser 2 parameters.LaserX``), case-insensitively, and list records by their
``index`` field: ``SonarUnit[3].x``.  :func:`resolve` turns an address into the data
path it names (from the file and its schema), :func:`display_path` a path back into
the address the user writes, :func:`get_path` the value there.  Used by reading
(:mod:`p2cfg.reading`) and editing (:mod:`p2cfg.editing`) alike.
"""

from __future__ import annotations

import difflib
import re
from dataclasses import dataclass
from typing import Any, cast

from p2cfg.errors import SettingError
from p2cfg.validation.schema import Schema, schema_for_kind
from p2cfg.yamlio import YamlDoc, YPath, dotted_path

_ADDR = re.compile(
    r"\A(?:(?P<section>[^.\[\]=]+)\.)?(?P<key>[^.\[\]=]+)(?:\[(?P<index>-?\d+)\](?:\.(?P<field>[^.\[\]=]+))?)?\Z"
)


@dataclass(frozen=True)
class Address:
    text: str
    section: str | None
    key: str
    index: int | None = None
    field: str | None = None


def parse_address(text: str) -> Address:
    m = _ADDR.match(text.strip())
    if not m:
        raise SettingError(
            f"{text!r} is not a key; write Key, Section.Key or List[index].field "
            "(e.g. RobotRadius, 'Laser 2 parameters.LaserX', SonarUnit[3].x)"
        )
    idx = m.group("index")
    return Address(
        text,
        m.group("section").strip() if m.group("section") else None,
        m.group("key").strip(),
        int(idx) if idx is not None else None,
        m.group("field"),
    )


def _ci_find(name: str, names: list[str]) -> str | None:
    if name in names:
        return name
    low = name.lower()
    for n in names:
        if n.lower() == low:
            return n
    return None


def _suggest(name: str, names: list[str]) -> str:
    lower = {n.lower(): n for n in names}
    close = difflib.get_close_matches(name.lower(), list(lower), n=3, cutoff=0.6)
    return f"; did you mean {', '.join(lower[c] for c in close)}?" if close else ""


def _sections(data: Any, schema: Schema | None) -> list[str]:
    names: list[str] = []
    if isinstance(data, dict):
        names.extend(k for k, v in data.items() if isinstance(v, dict) or v is None)
    if schema is not None:
        for k in schema.known_keys(()):
            sub = schema.subschema((k,))
            if isinstance(sub, dict) and sub.get("type") == "object" and k not in names:
                names.append(k)
    return names


def _keys(data: Any, schema: Schema | None, section: str) -> list[str]:
    names: list[str] = []
    body = data.get(section) if isinstance(data, dict) else None
    if isinstance(body, dict):
        names.extend(body)
    if schema is not None:
        names.extend(k for k in schema.known_keys((section,)) if k not in names)
    return names


def resolve(data: Any, schema: Schema | None, addr: Address | str, *, editing: bool = True) -> YPath:
    """The data path an address names, case-insensitively; SettingError if unknown or ambiguous.

    ``editing`` False (reading) words a missing list entry as missing, not as one to add."""
    if isinstance(addr, str):
        addr = parse_address(addr)
    top = data if isinstance(data, dict) else {}
    if addr.section is None and addr.index is None:
        bare = _top_level(top, schema, addr.key)
        if bare is not None:
            return bare
    sections = _sections(data, schema)
    if addr.section is not None:
        path = _in_section(data, schema, sections, addr.section, addr.key)
    else:
        path = _in_some_section(data, schema, sections, addr.key)
    if addr.index is not None:
        path = _entry_path(top, schema, path, addr, editing)
    return path


def _top_level(top: dict[str, Any], schema: Schema | None, key: str) -> YPath | None:
    """A bare key that is not in a section: a FLASH image's CONFIG field, else a top-level
    scalar such as ``kind`` and ``name``; ``None`` if it is neither."""
    if top.get("kind") == "flash-image":
        field_path = _image_field(top, schema, key)
        if field_path is not None:
            return field_path
    scalars = [k for k, v in top.items() if not isinstance(v, dict) and v is not None] + ["kind", "name"]
    found = _ci_find(key, scalars)
    return (found,) if found is not None else None


def _in_section(data: Any, schema: Schema | None, sections: list[str], section_name: str,
                key_name: str) -> YPath:
    """``Section.Key``: both found case-insensitively, in the file or the schema."""
    section = _ci_find(section_name, sections)
    if section is None:
        raise SettingError(f"unknown section {section_name!r}{_suggest(section_name, sections)}")
    keys = _keys(data, schema, section)
    key = _ci_find(key_name, keys)
    if key is None:
        raise SettingError(f"section {section!r} has no key {key_name!r}{_suggest(key_name, keys)}")
    return (section, key)


def _in_some_section(data: Any, schema: Schema | None, sections: list[str], key: str) -> YPath:
    """A key without its section: the one section of the file (else of the schema) that has it."""
    top = data if isinstance(data, dict) else {}
    candidates = [
        (s, k) for s in sections if isinstance(top.get(s), dict)
        for k in [_ci_find(key, list(top[s]))] if k is not None
    ]
    if not candidates and schema is not None:
        candidates = [
            (s, k) for s in sections for k in [_ci_find(key, schema.known_keys((s,)))] if k is not None
        ]
    if not candidates:
        every = sorted({k for s in sections for k in _keys(data, schema, s)})
        raise SettingError(f"unknown key {key!r}{_suggest(key, every)}")
    if len(candidates) > 1:
        listed = ", ".join(f"{s}.{k}" for s, k in candidates)
        raise SettingError(
            f"{key!r} is in {len(candidates)} sections; say which: {listed}",
            hint=f"e.g. '{candidates[0][0]}.{candidates[0][1]}'",
        )
    return candidates[0]


def _entry_path(top: dict[Any, Any], schema: Schema | None, path: YPath, addr: Address,
                editing: bool = True) -> YPath:
    """``Key[index]`` (and ``.field``): the position of the list entry with that ``index``."""
    entries = top.get(path[0], {}).get(path[1]) if isinstance(top.get(path[0]), dict) else None
    if not isinstance(entries, list):
        raise SettingError(
            f"{dotted_path(path)} has no entries in this file, so there is no "
            f"{addr.key}[{addr.index}]" + (" to change" if editing else ""),
            hint="p2cfg edits list entries that exist; add the whole entry to the file by hand "
            "(e.g. '- {index: 3, x: 170, \"y\": 27, th: 10}'), then set its fields" if editing else
            "a name file holds only the entries it overrides; 'params show --effective TYPE NAME' "
            "shows the merged list",
        )
    pos = next((i for i, e in enumerate(entries) if isinstance(e, dict) and e.get("index") == addr.index), None)
    if pos is None:
        have = ", ".join(str(e.get("index")) for e in entries if isinstance(e, dict))
        raise SettingError(
            f"{dotted_path(path)} has no entry with index {addr.index} (indexes: {have or 'none'})",
            hint="p2cfg edits list entries that exist; add the whole entry to the file by hand, "
            "then set its fields" if editing else "",
        )
    path = path + (pos,)
    if addr.field is None:
        return path
    fields = list(entries[pos])
    if schema is not None:
        fields += [f for f in schema.known_keys(path) if f not in fields]
    fname = _ci_find(addr.field, fields)
    if fname is None:
        raise SettingError(f"{dotted_path(path)} has no field {addr.field!r}{_suggest(addr.field, fields)}")
    return path + (fname,)


def _image_field(top: dict[str, Any], schema: Schema | None, key: str) -> YPath | None:
    """In a FLASH image a bare key is a CONFIG field first (``Name`` is ``flash.Name``,
    not the top-level ``name`` of parameter files)."""
    body = top.get("flash")
    found = _ci_find(key, list(body) if isinstance(body, dict) else [])
    if found is None and schema is not None:
        found = _ci_find(key, schema.known_keys(("flash",)))
    return ("flash", found) if found is not None else None


def display_path(data: Any, path: YPath) -> str:
    """A path as the user addresses it: list positions shown as the entry's ``index``."""
    out: list[Any] = []
    node = data
    for elem in path:
        if isinstance(elem, int) and isinstance(node, list):
            entry = node[elem] if 0 <= elem < len(node) else None
            out.append(entry.get("index", elem) if isinstance(entry, dict) else elem)
        else:
            out.append(elem)
        # _has() makes sure a list is only indexed by an int
        node = cast(Any, node)[elem] if isinstance(node, (dict, list)) and _has(node, elem) else None
    return dotted_path(tuple(out))


def _has(node: Any, elem: Any) -> bool:
    if isinstance(node, dict):
        return elem in node
    return isinstance(elem, int) and 0 <= elem < len(node)


def get_path(data: Any, path: YPath) -> Any:
    node = data
    for elem in path:
        if not isinstance(node, (dict, list)) or not _has(node, elem):
            raise SettingError(f"{dotted_path(path)} is not set in this file")
        node = cast(Any, node)[elem]  # _has() makes sure a list is only indexed by an int
    return node


def schema_of(doc: YamlDoc, *, default_kind: str = "robot-name") -> Schema | None:
    kind = doc.kind or default_kind
    try:
        return schema_for_kind(kind)
    except Exception:  # noqa: BLE001 - unknown kind or no schema: edit without one
        return None
