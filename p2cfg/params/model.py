"""The parameter model: the key catalog (read from the JSON Schemas) and the YAML form.

A parameter set is a plain ``dict`` in the YAML shape::

    {"kind": "robot-type", "General settings": {"Class": "Pioneer", ...}, ...}
    {"kind": "robot-name", "name": "Rover", "General settings": {"RobotRadius": 260.0}}

Sections and keys are named exactly as ARIA names them.  List keys (``SonarUnit``,
``IRUnit``) hold lists of dicts with the field names of the schema (``index``, ``x``,
...).  Everything about sections, keys and types comes from the schemas in
:func:`p2cfg.resources.schemas_dir` (``x-aria-*`` annotations); nothing is hard-coded
here except the YAML rendering.
"""

from __future__ import annotations

import functools
import json
import math
import re
from dataclasses import dataclass, field
from decimal import Decimal
from typing import Any

from p2cfg.errors import SchemaError

KIND_TYPE = "robot-type"
KIND_NAME = "robot-name"
KINDS = (KIND_TYPE, KIND_NAME)
LIST_KEYS = ("SonarUnit", "IRUnit")


@dataclass(frozen=True)
class KeyInfo:
    section: str
    key: str
    aria_type: str  # INT DOUBLE BOOL STRING CPPSTRING FUNCTOR
    comment: str  # ARIA's comment text
    aria_range: tuple[Any, Any] | None = None
    unit: str | None = None
    max_length: int | None = None
    fields: tuple[str, ...] = ()

    @property
    def is_list(self) -> bool:
        return self.aria_type == "FUNCTOR"


@dataclass
class SectionInfo:
    name: str
    comment: str | None
    keys: dict[str, KeyInfo] = field(default_factory=dict)
    by_lower: dict[str, KeyInfo] = field(default_factory=dict)

    @property
    def scalar_keys(self) -> list[str]:
        return [k for k, v in self.keys.items() if not v.is_list]


@dataclass
class Catalog:
    sections: dict[str, SectionInfo]
    header_comment: str
    config_version: str
    section_by_lower: dict[str, SectionInfo]
    #: lower-case key name -> the sections that register it
    key_homes: dict[str, list[str]]

    def section(self, name: str) -> SectionInfo | None:
        """The section for a name, matched case-insensitively with whitespace collapsed."""
        return self.section_by_lower.get(" ".join(name.split()).lower())

    def key(self, section: str, key: str) -> KeyInfo | None:
        sec = self.section(section)
        if sec is None:
            return None
        return sec.by_lower.get(key.lower())

    def all_keys(self) -> list[tuple[str, str]]:
        """Every (section, key) pair, in ARIA's order."""
        return [(s.name, k) for s in self.sections.values() for k in s.keys]


def _schema_path(kind: str):
    from p2cfg.resources import schemas_dir

    return schemas_dir() / f"{kind}.schema.json"


@functools.lru_cache(maxsize=4)
def load_schema(kind: str) -> dict[str, Any]:
    """The JSON Schema of a file kind (``robot-type`` or ``robot-name``)."""
    if kind not in KINDS:
        raise SchemaError(f"no schema for kind {kind!r}; expected one of {', '.join(KINDS)}")
    path = _schema_path(kind)
    try:
        schema: dict[str, Any] = json.loads(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise SchemaError(f"cannot read schema {path}: {exc.strerror or exc}") from exc
    except ValueError as exc:
        raise SchemaError(f"schema {path} is not valid JSON: {exc}") from exc
    return schema


@functools.lru_cache(maxsize=1)
def load_catalog() -> Catalog:
    """The key catalog, built from the ``x-aria-*`` annotations of the robot-type schema."""
    schema = load_schema(KIND_TYPE)
    try:
        defs = schema["$defs"]
        sections: dict[str, SectionInfo] = {}
        key_homes: dict[str, list[str]] = {}
        for name in schema["x-aria-order"]:
            ref = schema["properties"][name]["$ref"]
            sdef = defs[ref.rsplit("/", 1)[-1]]
            sec = SectionInfo(name=name, comment=sdef.get("x-aria-comment"))
            for key in sdef["x-aria-order"]:
                kdef = sdef["properties"][key]
                fields: tuple[str, ...] = ()
                if kdef["x-aria-type"] == "FUNCTOR":
                    item = defs[kdef["items"]["$ref"].rsplit("/", 1)[-1]]
                    fields = tuple(item["x-aria-fields"])
                rng = kdef.get("x-aria-range")
                info = KeyInfo(
                    section=name,
                    key=key,
                    aria_type=kdef["x-aria-type"],
                    comment=kdef["x-aria-comment"],
                    aria_range=tuple(rng) if rng else None,
                    unit=kdef.get("x-unit"),
                    max_length=kdef.get("maxLength"),
                    fields=fields,
                )
                sec.keys[key] = info
                sec.by_lower[key.lower()] = info
                key_homes.setdefault(key.lower(), []).append(name)
            sections[name] = sec
        return Catalog(
            sections=sections,
            header_comment=schema.get("x-aria-header-comment", ""),
            config_version=schema.get("x-aria-config-version", "2.0"),
            section_by_lower={s.lower(): v for s, v in sections.items()},
            key_homes=key_homes,
        )
    except (KeyError, TypeError, AttributeError, IndexError) as exc:
        raise SchemaError(
            f"schema {_schema_path(KIND_TYPE)} lacks the x-aria annotations: {exc!r}"
        ) from exc


@functools.lru_cache(maxsize=4)
def validator(kind: str):
    """A cached Draft 2020-12 validator for a file kind."""
    from p2cfg.validation.schema import validator_class

    return validator_class()(load_schema(kind))


def schema_errors(data: dict[str, Any], kind: str | None = None) -> list[str]:
    """Schema problems of a parameter set, as ``where: message`` strings (empty if valid)."""
    from p2cfg.validation.messages import plain_message

    kind = kind or data.get("kind")
    if kind not in KINDS:
        return [f"kind: must be one of {', '.join(KINDS)}, not {kind!r}"]
    out = []
    for err in sorted(
        validator(kind).iter_errors(data), key=lambda e: list(map(str, e.absolute_path))
    ):
        where = "/".join(str(p) for p in err.absolute_path) or "(top level)"
        out.append(f"{where}: {plain_message(err)}")
    return out


# -- YAML rendering -------------------------------------------------------------------

# YAML 1.1 booleans and nulls (any case), which a plain scalar must never spell
_RESERVED = {
    "y",
    "n",
    "yes",
    "no",
    "on",
    "off",
    "true",
    "false",
    "null",
    "~",
    "",
}
_PLAIN_SAFE = re.compile(r"^[A-Za-z/][A-Za-z0-9_./+-]*(?: [A-Za-z0-9_./+-]+)*$")


def yaml_string(value: str) -> str:
    """A string as a YAML scalar that YAML 1.1 and 1.2 readers both read as this string."""
    if (
        _PLAIN_SAFE.match(value)
        and value.lower() not in _RESERVED
        and not value.endswith(("-", "."))
    ):
        return value
    return json.dumps(value, ensure_ascii=True)


def yaml_float(value: float) -> str:
    if math.isnan(value):
        return ".nan"
    if math.isinf(value):
        return ".inf" if value > 0 else "-.inf"
    text = format(Decimal(repr(float(value))), "f")
    if "." not in text:
        text += ".0"
    return text


def yaml_scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return yaml_float(value)
    if isinstance(value, str):
        return yaml_string(value)
    if value is None:
        return "null"
    raise TypeError(f"cannot write {type(value).__name__} as a YAML scalar")


def _key(name: str) -> str:
    return yaml_string(name)


def dump_yaml(data: dict[str, Any], *, title: str | None = None) -> str:
    """Render a parameter set in the compact house YAML form (see docs/params-format.md).

    Sections and keys are written in ARIA's order when the catalog knows them;
    anything else keeps the order of ``data``.
    """
    cat = load_catalog()
    kind = data.get("kind", KIND_TYPE)
    lines: list[str] = []
    if title is None:
        if kind == KIND_NAME:
            title = f"{data.get('name', '')} (robot name)"
        else:
            gen = data.get("General settings", {})
            title = f"{gen.get('Subclass', '')} ({gen.get('Class', '')})"
    lines.append(f"# p2cfg robot parameters: {_comment_safe(title)}")
    lines.append(f"kind: {yaml_scalar(kind)}")
    if "name" in data:
        lines.append(f"name: {yaml_scalar(data['name'])}")
    order = [s for s in cat.sections if s in data] + [
        s for s in data if s not in ("kind", "name") and s not in cat.sections
    ]
    for sname in order:
        sec = data[sname]
        lines.append(f"{_key(sname)}:" + ("" if sec else " {}"))
        if not sec:
            continue
        info = cat.sections.get(sname)
        keys = [k for k in (info.keys if info else ()) if k in sec] + [
            k for k in sec if not info or k not in info.keys
        ]
        for key in keys:
            value = sec[key]
            kinfo = info.keys.get(key) if info else None
            if isinstance(value, list):
                if not value:
                    lines.append(f"  {_key(key)}: []")
                    continue
                lines.append(f"  {_key(key)}:")
                for item in value:
                    if isinstance(item, dict):
                        body = ", ".join(
                            f"{_key(str(k))}: {yaml_scalar(v)}" for k, v in item.items()
                        )
                        lines.append(f"    - {{{body}}}")
                    else:
                        lines.append(f"    - {yaml_scalar(item)}")
                continue
            text = f"  {_key(key)}: {yaml_scalar(value)}"
            if kinfo is not None and kinfo.unit:
                text = text.ljust(31) + f" # {kinfo.unit}"
            lines.append(text)
    return "\n".join(lines) + "\n"


def _comment_safe(text: str) -> str:
    from p2cfg.text import safe

    return safe(text).replace("\n", " ")


# -- merging --------------------------------------------------------------------------


def merge(base: dict[str, Any], overlay: dict[str, Any]) -> tuple[dict[str, Any], list[str]]:
    """``overlay`` applied on top of ``base`` the way ARIA applies a second file.

    Scalars replace; list entries merge by ``index`` (a classic-form SonarUnit entry
    replaces only x, y, th); an empty string for a CPPSTRING key keeps the earlier value.
    A layer with MTX-form SonarUnit entries sets ``SonarNum`` as ARIA's MTX handler
    does: to the sonar units known so far (the highest unit number in ``base`` + 1)
    or the layer's highest MTX unit number + 1, whichever is more; the layer's own
    ``SonarNum`` (written before the SonarUnit lines on export) does not count.
    Returns the merged set (a new dict; ``kind``/``name`` are taken from ``base``) and
    notes about values ARIA would not apply.
    """
    cat = load_catalog()
    out: dict[str, Any] = {}
    notes: list[str] = []
    for sname, sec in base.items():
        if isinstance(sec, dict):
            out[sname] = {k: (list(v) if isinstance(v, list) else v) for k, v in sec.items()}
        else:
            out[sname] = sec
    for sname, sec in overlay.items():
        if sname in ("kind", "name") or not isinstance(sec, dict):
            continue
        target = out.setdefault(sname, {})
        known_units = _unit_count(target.get("SonarUnit"))
        for key, value in sec.items():
            kinfo = cat.key(sname, key)
            if _records(value) and _records(target.get(key, [])):
                target[key] = merge_units(target.get(key, []), value)
            elif (
                kinfo is not None
                and kinfo.aria_type == "CPPSTRING"
                and value == ""
                and target.get(key)
            ):
                notes.append(
                    f"{sname}/{key}: an empty value does not clear {target[key]!r} in ARIA; the earlier value stays"
                )
            else:
                target[key] = value
        mtx = [
            u["index"]
            for u in _as_list(sec.get("SonarUnit"))
            if isinstance(u, dict) and "mtxBoard" in u and isinstance(u.get("index"), int)
        ]
        if mtx:
            count = max(known_units, max(mtx) + 1)
            own = sec.get("SonarNum")
            if own is not None and own != count:
                notes.append(
                    f"{sname}/SonarNum: ARIA's MTX SonarUnit lines set SonarNum to {count}; "
                    f"the {own} given with them has no effect"
                )
            target["SonarNum"] = count
    return out, notes


def _unit_count(units: Any) -> int:
    """Highest unit number + 1 of a SonarUnit list (0 for none)."""
    idx = [u["index"] for u in _as_list(units) if isinstance(u, dict) and isinstance(u.get("index"), int)]
    return max(idx) + 1 if idx else 0


def _as_list(value: Any) -> list[Any]:
    """``value`` if it is a list, else no entries (an invalid file is drawn, not crashed on)."""
    return value if isinstance(value, list) else []


def _records(value: Any) -> bool:
    """True for a list of mappings (SonarUnit-like records, merged by index)."""
    return isinstance(value, list) and all(isinstance(v, dict) for v in value)


def merge_units(base: list[dict[str, Any]], overlay: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """List entries merged by index, as ARIA's SonarUnit/IRUnit handlers do."""
    by_index: dict[Any, dict[str, Any]] = {}
    for item in base:
        if isinstance(item, dict):
            by_index[item.get("index")] = dict(item)
    for item in overlay:
        if not isinstance(item, dict):
            continue
        idx = item.get("index")
        old = by_index.get(idx)
        if old is not None and set(item) == {"index", "x", "y", "th"}:
            old.update(item)  # classic form: only the pose
        else:
            by_index[idx] = dict(item)
    return [
        by_index[k]
        for k in sorted(
            by_index, key=lambda i: (not isinstance(i, int), i if isinstance(i, int) else 0)
        )
    ]
