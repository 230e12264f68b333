"""FLASH images and the robot's CONFIG values: show, pull, push, rename.

The controller reports its FLASH parameters (or the *working* values a client
changed in this session) in the CONFIG packet.  This module

* describes every CONFIG field from ``schemas/flash-image.schema.json``, the
  single source of truth for their types, units, ranges, groups and the
  client commands that change their working values (:func:`field_specs`);
* reads, validates and writes FLASH image files (YAML, one per robot;
  format in ``docs/flash-images.md``);
* plans and runs a *push*: the change-working-value commands for the fields
  that differ, range-checked against the schema and the robot's own Top
  limits before anything is sent, then verified by reading CONFIG back;
* renames a robot in an image and its parameter override file.

What it never does: write a real controller's FLASH.  No public source
documents how the vendor tools (ARCOScf, uARCScf, AROScf) do that, so p2cfg
only sets working values -- a reset restores FLASH; whether a real
controller keeps them after the client disconnects is not documented -- and
prints the values to enter in the vendor's tool.
"""

from __future__ import annotations

import contextlib
import json
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from p2cfg.errors import (
    LinkError,
    ParamFileError,
    RefusedCommand,
    SchemaError,
    SettingError,
)

SCHEMA_FILE = "flash-image.schema.json"
IMAGE_KIND = "flash-image"
IMAGE_VERSION = 1
#: bytes the controller holds for its name, NUL included
NAME_BYTES = 20
MAX_NAME = NAME_BYTES - 1
#: file names derived from robot names are capped at this many characters (before the suffix)
MAX_STEM = 64
IMAGE_SUFFIX = ".flash.yaml"

WORKING_NOTE = (
    "These are working values, not FLASH: a reset brings back the FLASH values. Whether a real "
    "controller keeps them after the client disconnects is not documented for most of them, so "
    "do not count on either (p2cfg's simulator restores its FLASH values on CLOSE). FLASH itself "
    "is written only "
    "by the vendor's configuration tool (ARCOScf for ARCOS, uARCScf for uARCS, AROScf for AROS); "
    "p2cfg never writes a real controller's FLASH."
)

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


# ---------------------------------------------------------------- validation


def image_problems(data: Any) -> list[str]:
    """Schema problems of a FLASH image document (empty when it is valid)."""
    import jsonschema

    validator = jsonschema.Draft202012Validator(image_schema())
    out = []
    for err in sorted(validator.iter_errors(data), key=lambda e: [str(p) for p in e.absolute_path]):
        where = ".".join(str(p) for p in err.absolute_path) or "(top level)"
        out.append(f"{where}: {err.message}")
    return out


@dataclass
class Image:
    """A FLASH image: CONFIG values, identity, where it came from."""

    values: dict[str, Value]
    identity: dict[str, str] = field(default_factory=dict)
    source: dict[str, Any] = field(default_factory=dict)
    path: str = ""
    comment: str | None = None

    @property
    def name(self) -> str | None:
        value = self.values.get("Name", self.identity.get("name"))
        return value if isinstance(value, str) else None

    @property
    def absent(self) -> list[str]:
        return list(self.source.get("absent", []))


def _read_doc(path: str | os.PathLike[str]) -> Any:
    from p2cfg.yamlio import read_yaml

    return _first_error(read_yaml(path), str(path))


def _first_error(doc: Any, where: str) -> Any:
    """``doc``, unless it has an error: then the first one, as a ParamFileError."""
    errors = [p for p in doc.problems if p.severity == "error"]
    if errors:
        first = errors[0]
        raise ParamFileError(first.message, path=where, line=first.line, column=first.column)
    return doc


def image_from_data(data: Any, where: str = "<image>") -> Image:
    """An :class:`Image` from a parsed document; invalid ones raise ParamFileError."""
    problems = image_problems(data)
    if problems:
        more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
        raise ParamFileError(
            f"not a valid FLASH image: {problems[0]}{more}",
            path=where,
            hint="; ".join(problems[1:6]) if len(problems) > 1 else "",
        )
    return Image(
        values=dict(data.get("flash", {})),
        identity=dict(data.get("identity", {})),
        source=dict(data.get("source", {})),
        path=where,
        comment=data.get("comment"),
    )


def read_image(path: str | os.PathLike[str]) -> Image:
    """Read and validate a FLASH image file."""
    doc = _read_doc(path)
    return image_from_data(doc.data, str(path))


# ---------------------------------------------------------------- writing images

_PLAIN = re.compile(r"^[A-Za-z][A-Za-z0-9_.+/-]*$")
_RESERVED = {"y", "n", "yes", "no", "on", "off", "true", "false", "null", "nan", "inf"}


def yaml_str(text: str) -> str:
    """``text`` as a YAML scalar every YAML 1.1 and 1.2 reader reads as this string."""
    if _PLAIN.match(text) and text.lower() not in _RESERVED and not text.endswith((".", "-")):
        return text
    return json.dumps(text, ensure_ascii=True)


def _scalar(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    return yaml_str(str(value))


def _comment(text: str) -> str:
    from p2cfg.text import safe

    return safe(text).replace("\n", " ")


def _field_comment(spec: FieldSpec) -> str:
    parts = []
    if spec.unit:
        parts.append(spec.unit)
    if spec.settable:
        parts.append(f"push: {spec.command_name} {spec.command}")
    elif spec.read_only:
        parts.append("read-only")
    else:
        parts.append("FLASH only")
    return ", ".join(parts)


def render_image(
    values: dict[str, Value],
    *,
    identity: dict[str, str] | None = None,
    source: dict[str, Any] | None = None,
    comment: str | None = None,
) -> str:
    """The text of a FLASH image file: deterministic, grouped, units as comments."""
    specs = field_specs()
    identity = identity or {}
    source = source or {}
    title_name = identity.get("name") or str(values.get("Name", "")) or "robot"
    cls = identity.get("class") or str(values.get("Type", ""))
    sub = identity.get("subclass") or str(values.get("SubType", ""))
    lines = [f"# p2cfg FLASH image: {_comment(title_name)} ({_comment(cls)} {_comment(sub)})".rstrip()]
    lines.append("# Values pushed with 'p2cfg robot push' are working values, not FLASH: a reset")
    lines.append("# brings back the FLASH values (whether a disconnect does is not documented).")
    lines.append("# FLASH itself is written only by the vendor's cf tool (ARCOScf for ARCOS).")
    lines.append(f"kind: {IMAGE_KIND}")
    lines.append(f"version: {IMAGE_VERSION}")
    if comment is not None:
        lines.append(f"comment: {json.dumps(comment, ensure_ascii=True)}")
    if identity:
        lines.append("identity:")
        for key in ("name", "class", "subclass"):
            if key in identity:
                lines.append(f"  {key}: {_scalar(identity[key])}")
    if source:
        lines.append("source:")
        for key in ("tool", "port", "date", "simulator"):
            if key in source:
                lines.append(f"  {key}: {_scalar(source[key])}")
        if "absent" in source:
            absent = [str(a) for a in source["absent"]]
            lines.append(f"  absent: [{', '.join(absent)}]")
    lines.append("flash:" + ("" if values else " {}"))
    for gid, title in groups():
        names = [n for n, s in specs.items() if s.group == gid and n in values]
        if not names:
            continue
        lines.append(f"  # {title}")
        for name in names:
            text = f"  {name}: {_scalar(values[name])}"
            lines.append(text.ljust(34) + f" # {_field_comment(specs[name])}")
    unknown = [n for n in values if n not in specs]
    for name in unknown:  # never produced by p2cfg; kept so nothing is lost silently
        lines.append(f"  {yaml_str(name)}: {_scalar(values[name])}")
    return "\n".join(lines) + "\n"


def write_new(path: str | os.PathLike[str], text: str, *, force: bool = False) -> None:
    """Write a file atomically, refusing to replace an existing one unless ``force``."""
    from p2cfg.fileio import write_text

    write_text(path, text, force=force, new_only=not force)


_STEM_BAD = re.compile(r"[^A-Za-z0-9_.+-]+")


def safe_stem(name: str, *, fallback: str = "robot") -> str:
    """A file-name stem from an untrusted robot name: no separators, ``..``, NUL or controls."""
    stem = _STEM_BAD.sub("_", name)
    stem = re.sub(r"\.{2,}", "_", stem).strip("._-")
    stem = stem[:MAX_STEM].rstrip("._-")
    return stem or fallback


def default_image_name(robot_name: str) -> str:
    """``<name>.flash.yaml`` for a robot name, made safe."""
    return safe_stem(robot_name) + IMAGE_SUFFIX


# ---------------------------------------------------------------- pulling


def image_values(config: Any) -> tuple[dict[str, Value], list[str]]:
    """The CONFIG values the robot sent (in order) and the fields it did not send."""
    values = {n: v for n, v in config.values.items() if n in field_specs()}
    return values, list(config.absent)


def pull_text(info: Any, config: Any, *, date: str, tool: str) -> tuple[str, Image]:
    """The image text for a connected robot (``info``: a :class:`p2cfg.link.RobotInfo`)."""
    values, absent = image_values(config)
    ident = info.identity
    identity = {"name": ident.name, "class": ident.robot_class, "subclass": ident.subclass}
    sim, _why = info.simulator
    source: dict[str, Any] = {"tool": tool, "port": info.port, "date": date, "simulator": sim}
    if absent:
        source["absent"] = absent
    text = render_image(values, identity=identity, source=source)
    return text, Image(values, identity, source)


# ---------------------------------------------------------------- wanted values


PARAMS_MOVEMENT = "Movement control parameters"
#: params keys ARIA sends at connect (if |value| > 1), with the CONFIG field each sets
PARAMS_KEYS = ("TransVelMax", "RotVelMax", "TransAccel", "TransDecel", "RotAccel", "RotDecel")
PARAMS_PID = ("RotKP", "RotKV", "RotKI", "TransKP", "TransKV", "TransKI")


@dataclass
class Wanted:
    """The values a file asks the robot to have."""

    path: str
    kind: str  # flash-image | robot-type | robot-name
    values: dict[str, Value]
    #: notes on keys that were left out (ARIA would not send them)
    notes: list[str] = field(default_factory=list)
    image: Image | None = None


def wanted_from_params(data: dict[str, Any], where: str) -> Wanted:
    """What a params file's movement section makes ARIA send at connect time."""
    kind = str(data.get("kind"))
    section = data.get(PARAMS_MOVEMENT) or {}
    if not isinstance(section, dict):
        raise ParamFileError(f"'{PARAMS_MOVEMENT}' must be a mapping", path=where)
    values: dict[str, Value] = {}
    notes: list[str] = []
    vel_ok = section.get("SettableVelMaxes", True) is not False
    acc_ok = section.get("SettableAccsDecs", True) is not False
    for key in PARAMS_KEYS + PARAMS_PID:
        if key not in section:
            continue
        value = section[key]
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParamFileError(f"{PARAMS_MOVEMENT}.{key} must be a number, not {value!r}", path=where)
        if key in PARAMS_PID:
            # 0: "if these are 0 the parameters from robot flash will be used" (ARIA's
            # comment on this section); negative: "use the robot's default" (Player)
            if value > 0:
                if value != int(value):
                    raise ParamFileError(f"{PARAMS_MOVEMENT}.{key} must be a whole number, "
                                         f"not {value!r}", path=where)
                values[key] = int(value)
            else:
                notes.append(f"{key} {value:g}: 0 or negative means the robot's FLASH value; "
                             "not sent")
            continue
        if abs(value) <= 1:
            notes.append(f"{key} {value:g}: |value| <= 1, ARIA uses the robot's FLASH value")
            continue
        if value < 0:  # ArRobot::setTransVelMax and the others log and ignore a value <= 0
            notes.append(f"{key} {value:g}: negative, ARIA ignores it and uses the robot's "
                         "FLASH value")
            continue
        if key in ("TransVelMax", "RotVelMax") and not vel_ok:
            notes.append(f"{key}: SettableVelMaxes is false, ARIA never sends it")
            continue
        if key not in ("TransVelMax", "RotVelMax") and not acc_ok:
            notes.append(f"{key}: SettableAccsDecs is false, ARIA never sends it")
            continue
        if value != int(value):
            raise ParamFileError(f"{PARAMS_MOVEMENT}.{key} must be a whole number, not {value!r}", path=where)
        values[key] = int(value)
    return Wanted(where, kind, values, notes)


def read_wanted(path: str | os.PathLike[str]) -> Wanted:
    """The wanted values from a FLASH image or a params file (robot-type / robot-name)."""
    where = str(path)
    doc = _read_doc(path)
    data = doc.data
    kind = data.get("kind") if isinstance(data, dict) else None
    if kind in ("robot-type", "robot-name"):
        return wanted_from_params(data, where)
    if kind != IMAGE_KIND:
        raise ParamFileError(
            f"expected a FLASH image (kind: {IMAGE_KIND}) or a params file "
            f"(kind: robot-type or robot-name), found kind {kind!r}",
            path=where,
        )
    image = image_from_data(data, where)
    return Wanted(where, IMAGE_KIND, dict(image.values), image=image)


# ---------------------------------------------------------------- differences


@dataclass
class Difference:
    name: str
    live: Value | None
    wanted: Value
    unit: str | None
    settable: bool
    absent: bool = False

    def as_dict(self) -> dict[str, Any]:
        return {"name": self.name, "live": self.live, "wanted": self.wanted, "unit": self.unit,
                "settable": self.settable, "absent": self.absent}


def differences(live: dict[str, Value], wanted: dict[str, Value]) -> list[Difference]:
    """Fields whose wanted value differs from the live one (or that the robot did not send)."""
    specs = field_specs()
    out = []
    for name in [n for n in specs if n in wanted]:
        spec = specs[name]
        if name not in live:
            out.append(Difference(name, None, wanted[name], spec.unit, spec.settable, absent=True))
        elif live[name] != wanted[name]:
            out.append(Difference(name, live[name], wanted[name], spec.unit, spec.settable))
    return out


# ---------------------------------------------------------------- push plan

STATUS_CHANGED = "changed"
STATUS_UNCHANGED = "unchanged"
STATUS_REFUSED = "refused"  # sent, the read-back differs
STATUS_NOT_SETTABLE = "not-settable"
STATUS_ABSENT = "absent"  # the robot does not report the field
STATUS_UNVERIFIED = "unverified"  # sent, no read-back (link lost)
STATUS_NOT_SENT = "not-sent"  # planned, the link was lost first
STATUS_WOULD_SEND = "would-send"  # --dry-run
STATUS_ORDER = (STATUS_CHANGED, STATUS_UNCHANGED, STATUS_REFUSED, STATUS_NOT_SETTABLE, STATUS_ABSENT,
                STATUS_UNVERIFIED, STATUS_NOT_SENT, STATUS_WOULD_SEND)
OK_STATUSES = (STATUS_CHANGED, STATUS_UNCHANGED, STATUS_WOULD_SEND)
#: CONFIG read-backs before a value that differs counts as refused
READBACKS = 3


@dataclass
class Step:
    """One field of a push."""

    name: str
    old: Value | None
    wanted: Value
    status: str = ""
    readback: Value | None = None
    command: int | None = None
    command_name: str | None = None
    arg: int | None = None
    frame: bytes = b""
    note: str = ""

    @property
    def sends(self) -> bool:
        return self.command is not None

    def as_dict(self) -> dict[str, Any]:
        out: dict[str, Any] = {"name": self.name, "old": self.old, "wanted": self.wanted,
                               "readback": self.readback, "status": self.status}
        if self.command is not None:
            out["command"] = {"name": self.command_name, "number": self.command, "arg": self.arg,
                              "frame": self.frame.hex(" ").upper()}
        if self.note:
            out["note"] = self.note
        return out


@dataclass
class Plan:
    steps: list[Step]
    warnings: list[str] = field(default_factory=list)

    @property
    def to_send(self) -> list[Step]:
        return [s for s in self.steps if s.sends]


def _range_problems(spec: FieldSpec, value: Any, live: dict[str, Value]) -> list[str]:
    if spec.is_string:
        return []
    if isinstance(value, bool) or not isinstance(value, int):
        return [f"{spec.name}: {value!r} is not an integer"]
    out = []
    lo = spec.push_minimum if spec.push_minimum is not None else spec.minimum
    hi = spec.push_maximum if spec.push_maximum is not None else spec.maximum
    unit = f" {spec.unit}" if spec.unit else ""
    if lo is not None and value < lo:
        out.append(f"{spec.name}: {value}{unit} is below the minimum p2cfg pushes ({lo})")
    if hi is not None and value > hi:
        out.append(f"{spec.name}: {value}{unit} is above the maximum of {hi}")
    if spec.top and spec.top in live:
        top = int(live[spec.top])
        if value > top:
            out.append(f"{spec.name}: {value}{unit} is above the robot's {spec.top} of {top}{unit}")
    return out


def _check_push_command(spec: FieldSpec, arg: int) -> None:
    """A push sends only change-working-value commands: never motion, never the link's baud.

    The schema says which command sets a field; the command table says what the
    command does.  They must agree, or nothing is sent.
    """
    from p2cfg.commandtable import BY_NUMBER

    cmd = BY_NUMBER.get(int(spec.command)) if spec.command is not None else None
    why = ""
    if cmd is None:
        why = "it is not in p2cfg's command table"
    elif cmd.moves_with(arg):
        why = f"{cmd.name} ({cmd.number}) can move the robot"
    elif cmd.danger:
        why = f"{cmd.name} ({cmd.number}) needs --raw: {cmd.danger}"
    elif spec.name not in cmd.working_for(arg):
        why = f"{cmd.name} ({cmd.number}) {arg} does not change {spec.name}"
    if why:
        raise SchemaError(
            f"{spec.name}: the schema's x-command {spec.command} ({spec.command_name}) cannot be "
            f"used in a push: {why}; nothing was sent"
        )


def plan_push(wanted: dict[str, Value], live: dict[str, Value]) -> Plan:
    """What a push would do; out-of-range values raise :class:`RefusedCommand` (nothing sent)."""
    from p2cfg.protocol import encode_command, encode_frame

    specs = field_specs()
    unknown = [n for n in wanted if n not in specs]
    if unknown:
        raise SettingError(f"unknown CONFIG field(s): {', '.join(unknown)}")
    steps: list[Step] = []
    problems: list[str] = []
    warnings: list[str] = []
    for name in [n for n in specs if n in wanted]:
        spec = specs[name]
        value = wanted[name]
        old = live.get(name)
        step = Step(name, old, value)
        steps.append(step)
        if name not in live:
            step.status = STATUS_ABSENT
            step.note = "the robot does not report it; not sent"
            continue
        if old == value:
            step.status = STATUS_UNCHANGED
            continue
        if not spec.settable:
            step.status = STATUS_NOT_SETTABLE
            step.note = "read-only" if spec.read_only else (
                f"{spec.command_name} {spec.command} not used in a push" if spec.command else "FLASH only")
            continue
        found = _range_problems(spec, value, live)
        if found:
            problems.extend(found)
            continue
        assert spec.command is not None  # every settable field has an x-command in the schema
        arg = spec.encode(value)
        _check_push_command(spec, arg)
        step.command = spec.command
        step.command_name = spec.command_name
        step.arg = arg
        step.frame = encode_frame(encode_command(spec.command, step.arg))
        if spec.command_since:
            step.note = f"needs {spec.command_since} or later"
    ticks = wanted.get("TicksMM")
    if ticks is not None and ticks != live.get("TicksMM") and ticks == live.get("RevCount"):
        warnings.append(
            f"TicksMM {ticks} equals the robot's RevCount: RevCount and TicksMM are different "
            "calibrations (rosaria once mixed them up); check the value"
        )
    if problems:
        raise RefusedCommand(
            "push refused, nothing was sent: " + "; ".join(problems),
            hint="fix the values in the file; the robot's Top limits and the ranges in "
            "schemas/flash-image.schema.json bound what can be pushed",
        )
    return Plan(steps, warnings)


@dataclass
class PushReport:
    steps: list[Step]
    sent: list[str] = field(default_factory=list)
    verified: bool = False
    error: str = ""
    warnings: list[str] = field(default_factory=list)
    dry_run: bool = False

    @property
    def ok(self) -> bool:
        return not self.error and all(s.status in OK_STATUSES for s in self.steps)

    def counts(self) -> dict[str, int]:
        out: dict[str, int] = {}
        for s in self.steps:
            out[s.status] = out.get(s.status, 0) + 1
        return out

    def cf_values(self) -> list[Step]:
        """Fields whose wanted value is only a working value (or not set at all).

        Read-only fields (class, serial number, firmware versions, the Top limits) are left
        out: no tool p2cfg knows of lets anyone enter them.
        """
        specs = field_specs()
        return [s for s in self.steps if s.status not in (STATUS_UNCHANGED, STATUS_ABSENT)
                and not (s.name in specs and specs[s.name].read_only)]


def read_config(link: Any, timeout: float) -> Any:
    """Ask a connected link for CONFIG (LinkTimeout when none comes)."""
    # Link's constructor stores a ``request_config`` flag on the instance, which
    # hides the method of the same name: call it through the class.
    method = getattr(type(link), "request_config", None)
    if callable(method):
        return method(link, timeout=timeout)
    return link.request_config(timeout=timeout)


def _refused_note(step: Step) -> str:
    """What a read-back that differs from the wanted value says (and no more)."""
    if step.readback is None:
        return f"CONFIG no longer reports {step.name}; the value could not be verified"
    if step.readback == step.old:
        return (f"the robot kept {step.readback}: it ignored {step.command_name} or does not "
                "support it")
    return (f"the robot now reports {step.readback}, not {step.wanted}: it clamped or altered "
            "the value")


def run_push(link: Any, plan: Plan, *, readback_timeout: float = 2.0,
             dry_run: bool = False) -> PushReport:
    """Send the plan's commands over ``link`` (a connected :class:`p2cfg.link.Link`), verify.

    Never raises for a lost link: the report says what was sent and verified.
    """
    report = PushReport(plan.steps, warnings=list(plan.warnings), dry_run=dry_run)
    to_send = plan.to_send
    if dry_run:
        for step in to_send:
            step.status = STATUS_WOULD_SEND
        return report
    if not to_send:
        report.verified = True
        return report
    for step in to_send:
        step.status = STATUS_NOT_SENT
    try:
        for step in to_send:
            assert step.command is not None
            link.send(step.command, step.arg)
            step.status = STATUS_UNVERIFIED
            report.sent.append(step.name)
        # read back; a stale or slow CONFIG is re-read (at most READBACKS times)
        config = read_config(link, readback_timeout)
        for _ in range(READBACKS - 1):
            if all(config.get(s.name) == s.wanted for s in to_send):
                break
            config = read_config(link, readback_timeout)
        for step in to_send:
            step.readback = config.get(step.name)
            step.status = STATUS_CHANGED if step.readback == step.wanted else STATUS_REFUSED
            if step.status == STATUS_REFUSED:
                step.note = _refused_note(step)
        for step in plan.steps:
            if not step.sends:
                step.readback = config.get(step.name)
        report.verified = True
    except LinkError as exc:
        report.error = f"the link was lost during the push: {exc}"
    return report


# ---------------------------------------------------------------- vendor tool


def cf_tool(subclass: str | None, firmware: str | None = None, *, simulator: bool = False) -> str:
    """Which vendor tool writes this controller's FLASH (as far as the name tells)."""
    if simulator:
        return ("none: this is a simulator; boot p2cfg's simulator from an image with "
                "sim://MODEL?flash=FILE")
    sub = (subclass or "").lower()
    if "uarcs" in sub or sub.startswith("patrolbot"):
        # uARCScf is not interchangeable with ARCOScf (README-ARCOS)
        return "uARCScf (uARCS firmware; ARCOScf will not manage it)"
    if sub.startswith(("seekur", "pioneer-lx", "lx", "marc", "mtx")):
        return ("the vendor's configuration tool for this controller (Seekur / MTX firmware; "
                "which tool, and how it writes FLASH, is not documented in any public source)")
    if sub.endswith("-sh") or "-sh-" in sub:
        return "ARCOScf (ARCOS firmware)"
    if sub.startswith(("pion1", "pionat", "psos")):
        return ("the vendor's tool for PSOS (Pioneer 1) controllers, if there is one: no public "
                "source names it")
    return ("AROScf for AROS firmware (the name of the P2OS-era tool is not confirmed by any "
            "public source), ARCOScf if the controller runs ARCOS")


# ---------------------------------------------------------------- naming


def check_robot_name(name: str) -> str:
    """A name the controller can hold: printable ASCII, 1..19 characters."""
    if not name:
        raise SettingError("the robot name is empty")
    bad = [ch for ch in name if not " " <= ch <= "~"]
    if bad:
        from p2cfg.text import safe

        raise SettingError(
            f"the robot name {safe(name)!r} contains {safe(bad[0])!r}: only printable ASCII "
            "characters are allowed"
        )
    if len(name) > MAX_NAME:
        raise SettingError(
            f"the robot name {name!r} is {len(name)} characters long; the controller holds at "
            f"most {MAX_NAME} ({NAME_BYTES} bytes with the NUL)"
        )
    if name != name.strip():
        raise SettingError(f"the robot name {name!r} has leading or trailing spaces")
    return name


def _params_stem(name: str) -> str:
    try:
        from p2cfg.params.names import check_name
    except ImportError:  # pragma: no cover - the params package is part of p2cfg
        if safe_stem(name, fallback="") != name:
            raise SettingError(f"the robot name {name!r} cannot be used as a file name") from None
        return name
    return check_name(name)


@dataclass
class RenameResult:
    old: str | None
    new: str
    image: str
    params_old: str | None = None
    params_new: str = ""
    params_action: str = ""  # renamed | created | updated | kept
    messages: list[str] = field(default_factory=list)


def _override_text(new: str, old_text: str | None) -> str:
    if old_text is None:
        return f"# p2cfg robot parameters: {_comment(new)} (robot name)\nkind: robot-name\nname: {yaml_str(new)}\n"
    lines = old_text.splitlines(keepends=True)
    out = []
    done = False
    for line in lines:
        if not done and re.match(r"^name\s*:", line):
            out.append(f"name: {yaml_str(new)}\n")
            done = True
        elif line.startswith("# p2cfg robot parameters:") and not out:
            out.append(f"# p2cfg robot parameters: {_comment(new)} (robot name)\n")
        else:
            out.append(line)
    if not done:
        raise ParamFileError("has no top-level 'name:' line to change")
    return "".join(out)


def rename(image_path: str | os.PathLike[str], new: str, params_dir: str | os.PathLike[str],
           *, force: bool = False) -> RenameResult:
    """Set the name in a FLASH image and rename (or create) the robot's override file.

    The override file is ``<params dir>/<name>.yaml`` (``kind: robot-name``).  The
    new override file is written first, then the image, then the old override file
    is removed, so a failure leaves the old pair consistent.  The image is read,
    changed and written under its write lock (:func:`p2cfg.fileio.update_text`);
    ``force`` replaces an existing override file for ``new`` and a read-only image.
    """
    from p2cfg.fileio import check_writable, update_text

    check_robot_name(new)
    _params_stem(new)
    pdir = Path(params_dir)
    results: list[RenameResult] = []

    def transform(current: str | None) -> str:
        if current is None:
            raise ParamFileError("no such file", path=str(image_path))
        check_writable(image_path, force=force)  # before the override file is touched
        image = image_from_data(_parse_image_text(current, str(image_path)), str(image_path))
        results.append(_rename_override(image, new, pdir, str(image_path), force=force))
        return _renamed_image_text(image, new)

    try:
        update_text(image_path, transform, force=force)
    except ParamFileError:
        if results and results[-1].params_action in ("created", "renamed"):
            with contextlib.suppress(OSError):
                os.unlink(results[-1].params_new)
        raise
    result = results[-1]
    if result.params_old is not None:
        try:
            os.unlink(result.params_old)
        except OSError as exc:
            result.messages.append(f"could not remove {result.params_old}: {exc}")
    return result


def _renamed_image_text(image: Image, new: str) -> str:
    values = dict(image.values)
    values["Name"] = new
    identity = dict(image.identity)
    identity["name"] = new
    text = render_image(values, identity=identity, source=image.source or None,
                        comment=image.comment)
    problems = image_problems(_parse_text(text))
    if problems:  # pragma: no cover - defensive: the name was checked
        raise SettingError(f"the renamed image would not validate: {problems[0]}")
    return text


def _rename_override(image: Image, new: str, pdir: Path, image_path: str, *,
                     force: bool) -> RenameResult:
    """Write the override file for ``new`` (renamed from the old name's, or a new one)."""
    from p2cfg.fileio import write_text
    from p2cfg.params.names import safe_join

    old = image.name
    new_path = safe_join(pdir, _params_stem(new) + ".yaml")
    old_path = None
    if old is not None and old != new:
        try:
            candidate = safe_join(pdir, _params_stem(old) + ".yaml")
        except (SettingError, ParamFileError, ValueError):
            candidate = None  # the old name could not name a file: nothing to rename
        if candidate is not None and candidate.is_file():
            old_path = candidate
    result = RenameResult(old, new, image_path, str(old_path) if old_path else None, str(new_path))
    if old_path is not None:
        old_text = old_path.read_text(encoding="utf-8")
        if os.path.lexists(new_path) and not force:
            raise ParamFileError(
                "already exists; not replacing it with the renamed override file",
                path=str(new_path),
                hint=f"merge it with {old_path} by hand, or give --force",
            )
        write_text(new_path, _override_text(new, old_text), force=force)
        result.params_action = "renamed"
    elif new_path.exists():
        result.params_action = "kept"
    else:
        if not pdir.is_dir():
            raise ParamFileError("the params directory does not exist", path=str(pdir))
        write_text(new_path, _override_text(new, None), new_only=True)
        result.params_action = "created"
    return result


def _parse_image_text(text: str, where: str) -> Any:
    from p2cfg.yamlio import load_yaml

    return _first_error(load_yaml(text.encode("utf-8", "surrogateescape"), where), where).data


def _parse_text(text: str) -> Any:
    from p2cfg.yamlio import load_yaml

    return load_yaml(text).data


def iter_fields(names: Iterable[str]) -> list[FieldSpec]:
    specs = field_specs()
    return [specs[n] for n in names if n in specs]
