"""The CONFIG fields of a FLASH image, from ``schemas/flash-image.schema.json``.

The schema is the single source of truth for every field's type, unit, range, group
and the client command that changes its working value (:func:`field_specs`).
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any

from p2cfg.errors import SchemaError

SCHEMA_FILE = "flash-image.schema.json"
IMAGE_KIND = "flash-image"
IMAGE_VERSION = 1

Value = Any  # int or str


# ---------------------------------------------------------------- the schema


@dataclass(frozen=True)
class FieldSpec:
    """One CONFIG field as the schema describes it."""

    name: str
    index: int
    wire: str
    minimum: int | None
    maximum: int | None
    max_length: int | None
    unit: str | None
    group: str
    description: str
    firmware: str
    settable: bool
    command: int | None = None
    command_name: str | None = None
    arg: str | None = None  # positive | negative | signed
    push_minimum: int | None = None
    push_maximum: int | None = None
    top: str | None = None
    command_since: str | None = None
    not_settable: str | None = None
    read_only: bool = False

    @property
    def is_string(self) -> bool:
        return self.wire == "str"

    def encode(self, value: int) -> int:
        """The int argument of this field's command for ``value``."""
        if self.arg == "negative":
            return -int(value)
        return int(value)


@lru_cache(maxsize=4)
def _load_schema(path: str) -> dict[str, Any]:
    try:
        with open(path, "rb") as fh:
            data = json.loads(fh.read())
    except FileNotFoundError as exc:
        raise SchemaError(f"schema not found: {path}") from exc
    except (OSError, ValueError) as exc:
        raise SchemaError(f"cannot read schema {path}: {exc}") from exc
    if not isinstance(data, dict):
        raise SchemaError(f"schema {path} is not a JSON object")
    return data


def schema_path() -> Path:
    from p2cfg.resources import schemas_dir

    return schemas_dir() / SCHEMA_FILE


def image_schema() -> dict[str, Any]:
    """The FLASH image schema (``schemas/flash-image.schema.json``)."""
    return _load_schema(str(schema_path()))


@lru_cache(maxsize=4)
def _specs(path: str) -> dict[str, FieldSpec]:
    schema = _load_schema(path)
    defs = schema.get("$defs", {})
    props = schema["properties"]["flash"]["properties"]
    out: dict[str, FieldSpec] = {}
    for name in schema["x-config-order"]:
        ref = props[name]["$ref"].rsplit("/", 1)[-1]
        d = defs[ref]
        out[name] = FieldSpec(
            name=name,
            index=d["x-index"],
            wire=d["x-wire"],
            minimum=d.get("minimum"),
            maximum=d.get("maximum"),
            max_length=d.get("maxLength"),
            unit=d.get("x-unit"),
            group=d["x-group"],
            description=d.get("description", ""),
            firmware=d.get("x-firmware", "all"),
            settable=bool(d.get("x-settable")),
            command=d.get("x-command"),
            command_name=d.get("x-command-name"),
            arg=d.get("x-arg"),
            push_minimum=d.get("x-push-minimum"),
            push_maximum=d.get("x-push-maximum"),
            top=d.get("x-top"),
            command_since=d.get("x-command-since"),
            not_settable=d.get("x-not-settable"),
            read_only=bool(d.get("x-read-only")),
        )
    return out


def field_specs() -> dict[str, FieldSpec]:
    """Every CONFIG field, in ARIA's order, from the schema."""
    return _specs(str(schema_path()))


def groups() -> list[tuple[str, str]]:
    """``(group id, title)`` in display order."""
    return list(image_schema()["x-groups"].items())


def grouped_names(values: Mapping[str, Any]) -> list[tuple[str, str, list[str]]]:
    """``(group id, title, the group's fields in values)`` for every group, in display order."""
    specs = field_specs()
    return [(gid, title, [n for n, s in specs.items() if s.group == gid and n in values])
            for gid, title in groups()]


# ---------------------------------------------------------------- validation


def image_problems(data: Any) -> list[str]:
    """Schema problems of a FLASH image document (empty when it is valid)."""
    from p2cfg.validation.messages import plain_message
    from p2cfg.validation.schema import validator_class

    validator = validator_class()(image_schema())
    out = []
    for err in sorted(validator.iter_errors(data), key=lambda e: [str(p) for p in e.absolute_path]):
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        out.append(f"{where}: {plain_message(err)}")
    if not out:
        out = [f"{'.'.join(str(p) for p in path)}: {message}" for path, message in whole_number_problems(data)]
    return out


def whole_number_problems(data: Any) -> list[tuple[tuple[Any, ...], str]]:
    """``(path, message)`` for each float (``164.0``) where the image schema says integer.

    JSON Schema counts 164.0 as an integer, but a FLASH or ``.rop`` value is a whole number
    that robot push, ``sim://...?flash=`` and robot convert refuse as a float; validate
    says so too (one verdict), through :func:`image_problems` and the validation runner.
    """
    out: list[tuple[tuple[Any, ...], str]] = []
    _whole(image_schema(), image_schema(), data, (), out)
    return out


def _whole(root: dict[str, Any], node: Any, value: Any, path: tuple[Any, ...],
           out: list[tuple[tuple[Any, ...], str]]) -> None:
    while isinstance(node, dict) and isinstance(node.get("$ref"), str) and node["$ref"].startswith("#/$defs/"):
        node = root.get("$defs", {}).get(node["$ref"][len("#/$defs/"):])
    if not isinstance(node, dict):
        return
    if node.get("type") == "integer" and isinstance(value, float):
        whole = f"; write {int(value)}" if value.is_integer() else ""
        out.append((path, f"{value!r} is not an integer (a FLASH value is a whole number{whole})"))
    elif isinstance(value, dict):
        props = node.get("properties", {})
        for key, item in value.items():
            _whole(root, props.get(key, node.get("additionalProperties")), item, path + (key,), out)
    elif isinstance(value, list):
        for i, item in enumerate(value):
            _whole(root, node.get("items"), item, path + (i,), out)


def iter_fields(names: Iterable[str]) -> list[FieldSpec]:
    specs = field_specs()
    return [specs[n] for n in names if n in specs]


def safe_range(spec: FieldSpec) -> tuple[int | None, int | None]:
    """The working values p2cfg sends for a field: the schema's push range, else its range.

    The one table of safe ranges: ``robot push`` and the change-working-value
    commands of ``command`` and ``console`` are all checked against it.
    """
    lo = spec.push_minimum if spec.push_minimum is not None else spec.minimum
    hi = spec.push_maximum if spec.push_maximum is not None else spec.maximum
    return lo, hi


def _safe_range_problems(spec: FieldSpec, value: int) -> list[str]:
    lo, hi = safe_range(spec)
    unit = f" {spec.unit}" if spec.unit else ""
    out = []
    if lo is not None and value < lo:
        out.append(f"{spec.name}: {value}{unit} is below the minimum p2cfg sends ({lo})")
    if hi is not None and value > hi:
        out.append(f"{spec.name}: {value}{unit} is above the maximum of {hi}")
    return out


def working_value_problems(number: int, arg: int) -> list[str]:
    """Why command ``number`` with integer ``arg`` would set a working value out of its safe range.

    The field it sets is found through the schema's ``x-command``/``x-arg``
    (SETA +N sets TransAccel, SETA -N TransDecel); commands that set no
    CONFIG field give no problems.
    """
    specs = [s for s in field_specs().values() if s.settable and s.command == number]
    if not specs:
        return []
    spec = next((s for s in specs if s.arg == "negative"), None) if arg < 0 else None
    if spec is None:
        spec = next((s for s in specs if s.arg != "negative"), specs[0])
    return _safe_range_problems(spec, -arg if spec.arg == "negative" else arg)
