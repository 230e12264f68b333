"""Wanted values, differences, and pushing working values (plan, run, verify)."""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from p2cfg.errors import LinkError, ParamFileError, RefusedCommand, SchemaError, SettingError

from .fields import IMAGE_KIND, FieldSpec, Value, _safe_range_problems, field_specs
from .image import Image, _read_doc, image_from_data

ROP_KIND = "rop"

WORKING_NOTE = (
    "These are working values, not FLASH: a reset brings back the FLASH values. Whether a real "
    "controller keeps them after the client disconnects is not documented for most of them, so "
    "do not count on either (p2cfg's simulator restores its FLASH values on CLOSE). FLASH itself "
    "is written only "
    "by the vendor's configuration tool (ARCOScf for ARCOS, uARCScf for uARCS, AROScf for AROS); "
    "p2cfg never writes a real controller's FLASH."
)

# ---------------------------------------------------------------- wanted values


PARAMS_MOVEMENT = "Movement control parameters"
#: params keys ARIA sends at connect (if |value| > 1), with the CONFIG field each sets
PARAMS_KEYS = ("TransVelMax", "RotVelMax", "TransAccel", "TransDecel", "RotAccel", "RotDecel")
PARAMS_PID = ("RotKP", "RotKV", "RotKI", "TransKP", "TransKV", "TransKI")


@dataclass
class Wanted:
    """The values a file asks the robot to have."""

    path: str
    kind: str  # flash-image | rop | robot-type | robot-name
    values: dict[str, Value]
    #: notes on keys that were left out (ARIA would not send them)
    notes: list[str] = field(default_factory=list)
    image: Image | None = None
    #: .rop keys without a client command: FLASH only, applied with the vendor tool
    flash_only: list[str] = field(default_factory=list)
    #: how many keys the .rop file has (None for other files)
    rop_keys: int | None = None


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
    """The wanted values from a FLASH image, a ``.rop`` file or a params file (robot-type /
    robot-name).

    A file ``p2cfg validate`` rejects is refused here too (push and show --diff
    judge a file as validate does).
    """
    where = str(path)
    from .rop import is_rop

    if is_rop(path):
        return _wanted_from_rop(path)
    doc = _read_doc(path)
    data = doc.data
    if isinstance(data, dict) and data.get("kind") in ("robot-type", "robot-name", IMAGE_KIND):
        refuse_invalid(doc, where)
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


def refuse_invalid(doc: Any, where: str) -> None:
    """Raise :class:`ParamFileError` with the first error ``p2cfg validate`` reports for ``doc``."""
    from p2cfg.kinds import check_doc

    errors = [p for p in check_doc(doc) if p.severity == "error"]
    if not errors:
        return
    first = errors[0]
    label = f"{first.dotted}: " if first.path else ""
    more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
    raise ParamFileError(f"does not validate: {label}{first.message}{more}; nothing was sent",
                         path=where, line=first.line, column=first.column,
                         hint=f"fix the file; p2cfg validate {where} lists every problem")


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
#: PushReport.verdict's states: the link was lost, or fields the robot does not have as wanted
VERDICT_LOST = "link-lost"
VERDICT_READ_ONLY = "read-only"
VERDICT_FLASH_ONLY = "flash-only"
VERDICTS = {
    STATUS_REFUSED: "refused by the robot (the read-back differs)",
    VERDICT_READ_ONLY: "read-only (fixed at the factory or by the firmware)",
    VERDICT_FLASH_ONLY: "flash-only (no client command sets it; the vendor's cf tool does)",
    STATUS_ABSENT: "absent (the robot does not report it)",
    STATUS_UNVERIFIED: "sent, not verified",
    STATUS_NOT_SENT: "not sent",
}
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
    out = _safe_range_problems(spec, value)
    unit = f" {spec.unit}" if spec.unit else ""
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
                f"FLASH only: {spec.command_name} {spec.command} does not set it" if spec.command
                else "FLASH only")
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

    def verdict(self) -> tuple[str, str]:
        """What kept the robot from the wanted values, named for what happened: ``("", "")``
        when nothing did, else a state (``link-lost``, ``refused``, ``read-only``,
        ``flash-only``, ``absent``: the first that applies) and a message naming the fields of
        each.  A dry run says what a push would leave different."""
        if self.error:
            return VERDICT_LOST, f"push incomplete: {self.error}"
        specs = field_specs()
        found: dict[str, list[str]] = {}
        for s in self.steps:
            state = s.status
            if state == STATUS_NOT_SETTABLE:
                state = VERDICT_READ_ONLY if s.name in specs and specs[s.name].read_only else \
                    VERDICT_FLASH_ONLY
            if state in VERDICTS:
                found.setdefault(state, []).append(s.name)
        if not found:
            return "", ""
        parts = "; ".join(f"{VERDICTS[k]}: {', '.join(found[k])}" for k in VERDICTS if k in found)
        first = next(k for k in VERDICTS if k in found)
        if self.dry_run:
            return first, f"dry run, nothing sent; a push would leave values different: {parts}"
        return first, f"push incomplete: {parts}"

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


def with_config(link: Any, info: Any, timeout: float) -> tuple[Any, Any]:
    """``(info, CONFIG)`` for a connected link: CONFIG asked for when the handshake brought
    none, and then put in the RobotInfo too (its serial and firmware come from CONFIG).
    LinkTimeout when no CONFIG comes."""
    import dataclasses

    if info.config is not None:
        return info, info.config
    config = read_config(link, timeout)
    return dataclasses.replace(info, config=config), config


def connect_with_config(url: str, *, baud_rates: list[int] | None, timeout: float,
                        trace: Callable[[str], None] | None = None,
                        log: Callable[[str], None] | None = None) -> tuple[Any, Any, dict[str, Any]]:
    """A new connection to ``url`` with its CONFIG: ``(link, RobotInfo, CONFIG values)``.

    What a run that drives (calibrate, doctor --allow-motion) opens at its start and again
    after the link was lost mid-run, to stop the robot and put its speed limit back.  The
    link is closed when the handshake or the CONFIG fails."""
    from p2cfg.link import Link

    link = Link(url, baud_rates=baud_rates, timeout=timeout, trace=trace, log=log)
    try:
        info, config = with_config(link, link.connect(), min(timeout, 2.0))
    except BaseException:
        link.close()
        raise
    return link, info, dict(config.values)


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


def _wanted_from_rop(path: str | os.PathLike[str]) -> Wanted:
    from .convert import wanted_from_rop
    from .rop import read_valid

    rop = read_valid(path)
    values, flash_only = wanted_from_rop(rop)
    notes = [f"partial .rop: {len(rop.missing)} of {len(rop.missing) + len(rop.entries)} keys "
             "missing"] if rop.partial else []
    return Wanted(str(path), ROP_KIND, values, notes, flash_only=flash_only,
                  rop_keys=len(rop.entries))
