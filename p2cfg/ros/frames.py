"""The expected ROS description of one robot, from its parameter files: the contract.

:func:`describe` (parsed files) and :func:`describe_inputs` (paths or a subclass name)
return a :class:`Description`.  Everything ``ros urdf``, ``ros nav2`` write and
``ros check`` compares comes from it; its names are stable.

Units and conventions
---------------------
* ARIA: x forward, y left, millimetres, headings in degrees counter-clockwise.
  ROS (REP 103): x forward, y left, z up, metres, radians.  A pose (x, y, th) is
  ``xyz = (x/1000, y/1000, z)``, ``rpy = (0, 0, radians(th))``.
* ``LaserFlipped true`` (mounted upside down) is roll = pi, never yaw = pi.
* ``base_link`` is the tree's root: ARIA's robot origin (the centre of rotation)
  on the floor, so every frame's z is its height above the floor.
  ``base_footprint`` is its child at zero offset.

Frames (:attr:`Description.frames`, in this order; each a :class:`Frame`)
-------------------------------------------------------------------------
``base_link`` (parent ``""``), ``base_footprint``, ``left_wheel``, ``right_wheel``
(kind ``wheel``: y = +/- separation/2, z = wheel radius), ``sonar_N`` for ARIA's
``SonarUnit`` N (kind ``sonar``, ``index`` N), ``laser`` for ``Laser parameters``
and ``laser_N`` for ``Laser N parameters`` (kind ``laser``, ``index`` N; only
lasers with a LaserType or LaserAutoConnect), ``ir_N`` for ``IRUnit`` N (kind
``ir``), ``front_bumper_N`` / ``rear_bumper_N`` (kind ``bumper``, N from 1, placed
as ARIA's ArBumpers: :func:`p2cfg.params.plot.bumper_angles` on RobotRadius).
Every frame but ``base_link`` has parent ``base_link``.

Values
------
Each number is a :class:`Value`: ``.si`` (metres or radians, what ROS gets),
``.aria`` (ARIA's number in ``.unit``: ``mm``, ``deg``, or ``""``; None when ARIA
has none), ``.how`` (``file``: the files give it; ``default``: ARIA's built-in
default, no file sets it; ``derived``: computed from file values by ``.rule``;
``given``: an option; ``assumed``: p2cfg's default, ARIA gives nothing;
``fixed``: zero by convention, e.g. a sonar's roll) and ``.where`` (a
:class:`p2cfg.params.plot.Where`, file:line, for file/default/derived).
``str(value.source)`` says it in words: ``params/p3dx-sh.yaml:94``,
``derived: 2/DiffConvFactor (params/p3dx-sh.yaml:25)``, ``assumed: default 0.2 m
(--sonar-z)``, ``given: --laser-z 0.3``.

Also: ``wheel_separation`` and ``wheel_radius`` (Values, metres); ``front``,
``rear``, ``width`` (ARIA's rectangle: RobotLengthFront, 0 meaning half of
RobotLength, likewise RobotLengthRear; RobotWidth centred), ``footprint`` (the
corners in metres, ``((x, y), ...)`` front-left, front-right, rear-right,
rear-left), ``robot_radius`` (RobotRadius); ``assumed`` (one :class:`Assumed`
per value nobody gave); ``notes`` (values that could not be used, layering and
lookup notes).  ``frame(name)`` finds a frame, ``of_kind(kind)`` lists them,
``to_dict()`` is the JSON form (``-o json``'s ``description``).

Reading (:func:`read_inputs`): YAML parameter files in layering order; a first
input that is no file and no path is a subclass name, looked up as ``p2cfg lookup
--subclass`` does (``params_dir``); an ARIA ``.p`` file is refused (no lines to cite).
Options (metres): ``sonar_z``, ``laser_z`` (only for lasers whose LaserZ is 0),
``wheel_radius``, ``wheel_separation`` (else ``2 / DiffConvFactor`` mm, derived),
``name`` (checked against :data:`URDF_NAME`; a name from the files is cleaned).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from p2cfg.params.plot import ACCESSORIES, CONVERSIONS, GENERAL, Where

if TYPE_CHECKING:
    from p2cfg.params.plot import Geometry, Laser
    from p2cfg.yamlio import YamlDoc

#: p2cfg's defaults for what ARIA's files do not give (metres)
DEFAULT_SONAR_Z = 0.2
DEFAULT_LASER_Z = 0.3
DEFAULT_WHEEL_RADIUS = 0.1
#: IR units and bumpers: ARIA gives no height (metres; not an option: they are rarely used)
DEFAULT_IR_Z = 0.05
DEFAULT_BUMPER_Z = 0.1
#: a URDF name p2cfg writes: letters, digits, ``_ . -``, starting with a letter or ``_``
URDF_NAME = re.compile(r"\A[A-Za-z_][A-Za-z0-9_.\-]{0,63}\Z")


@dataclass(frozen=True)
class Value:
    """One number of the description (see the module docstring)."""

    si: float
    aria: float | None = None
    unit: str = ""
    how: str = "file"
    where: Where | None = None
    #: ``derived``: how (``2/DiffConvFactor``); ``given``/``assumed``: the option
    rule: str = ""

    @property
    def source(self) -> str:
        if self.how == "given":
            return f"given: {self.rule} {self.si:g}"
        if self.how == "assumed":
            return f"assumed: default {self.si:g} m ({self.rule})" if self.rule else \
                f"assumed: default {self.si:g}"
        if self.how == "fixed":
            return "fixed: 0 (ARIA has no such angle)"
        where = str(self.where) if self.where else "?"
        if self.how == "derived":
            return f"derived: {self.rule} ({where})"
        return where

    def to_dict(self) -> dict[str, Any]:
        return {"si": self.si, "aria": self.aria, "unit": self.unit, "how": self.how,
                "source": self.source, "file": self.where.file if self.where else None,
                "line": self.where.line if self.where else None}


ZERO = Value(0.0, None, "", "fixed")


@dataclass(frozen=True)
class Frame:
    """One link of the description and the joint that places it in its parent."""

    name: str
    parent: str
    kind: str  # base | footprint | wheel | sonar | laser | ir | bumper
    x: Value = ZERO
    y: Value = ZERO
    z: Value = ZERO
    roll: Value = ZERO
    pitch: Value = ZERO
    yaw: Value = ZERO
    #: ARIA's number: SonarUnit/IRUnit index, laser section number, bumper segment (from 1)
    index: int | None = None
    #: what it is, for a comment (``Laser parameters: LaserType lms2xx, serial COM2``)
    comment: str = ""

    @property
    def xyz(self) -> tuple[float, float, float]:
        return (self.x.si, self.y.si, self.z.si)

    @property
    def rpy(self) -> tuple[float, float, float]:
        return (self.roll.si, self.pitch.si, self.yaw.si)

    @property
    def joint(self) -> str:
        """The joint's name: ``<name>_joint``."""
        return f"{self.name}_joint"

    def values(self) -> dict[str, Value]:
        return {"x": self.x, "y": self.y, "z": self.z, "roll": self.roll, "pitch": self.pitch,
                "yaw": self.yaw}

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "parent": self.parent, "kind": self.kind, "index": self.index,
                "xyz": list(self.xyz), "rpy": list(self.rpy), "comment": self.comment,
                "values": {k: v.to_dict() for k, v in self.values().items()}}


@dataclass(frozen=True)
class Assumed:
    """A value ARIA's files do not give, nobody gave, and p2cfg took a default for."""

    what: str  # "sonar height"
    value: float  # metres
    option: str  # "--sonar-z" ("" when there is none)
    frames: tuple[str, ...] = ()

    def __str__(self) -> str:
        used = f" for {_names(self.frames)}" if self.frames else ""
        give = f"; give {self.option} M" if self.option else ""
        return f"assumed: {self.what} {self.value:g} m{used} (ARIA's files do not say it{give})"

    def to_dict(self) -> dict[str, Any]:
        return {"what": self.what, "value": self.value, "option": self.option or None,
                "frames": list(self.frames)}


def _names(frames: Sequence[str]) -> str:
    return ", ".join(frames) if len(frames) <= 3 else f"{frames[0]} .. {frames[-1]} ({len(frames)} frames)"


@dataclass
class Description:
    """The expected description of one robot (see the module docstring)."""

    name: str
    robot_class: str
    subclass: str
    files: list[str]
    frames: list[Frame]
    wheel_separation: Value
    wheel_radius: Value
    front: Value
    rear: Value
    width: Value
    robot_radius: Value
    assumed: list[Assumed] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def footprint(self) -> tuple[tuple[float, float], ...]:
        f, r, w = self.front.si, self.rear.si, self.width.si / 2
        return ((f, w), (f, -w), (-r, -w), (-r, w))

    def frame(self, name: str) -> Frame | None:
        return next((f for f in self.frames if f.name == name), None)

    def of_kind(self, kind: str) -> list[Frame]:
        return [f for f in self.frames if f.kind == kind]

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "class": self.robot_class, "subclass": self.subclass,
                "files": self.files, "frames": [f.to_dict() for f in self.frames],
                "wheel_separation": self.wheel_separation.to_dict(),
                "wheel_radius": self.wheel_radius.to_dict(),
                "footprint": [list(p) for p in self.footprint],
                "front": self.front.to_dict(), "rear": self.rear.to_dict(),
                "width": self.width.to_dict(), "robot_radius": self.robot_radius.to_dict(),
                "assumed": [a.to_dict() for a in self.assumed], "notes": self.notes}


# -- building it -------------------------------------------------------------------------


def mm(value: float, where: Where | None, how: str = "file", rule: str = "") -> Value:
    """A length ARIA gives in millimetres."""
    return Value(value / 1000.0, value, "mm", _how(how, where), where, rule)


def deg(value: float, where: Where | None, how: str = "file", rule: str = "") -> Value:
    """An angle ARIA gives in degrees."""
    return Value(radians(value), value, "deg", _how(how, where), where, rule)


def radians(degrees: float) -> float:
    """``degrees`` in radians, in [-pi, pi] (ARIA's 270 is ROS's -pi/2)."""
    return math.remainder(math.radians(degrees), 2 * math.pi) + 0.0


def _how(how: str, where: Where | None) -> str:
    return "default" if how == "file" and where is not None and not where.line else how


def metres(value: float | None, default: float, option: str) -> Value:
    """What the user gave with ``option`` (metres), else p2cfg's default, assumed."""
    if value is None:
        return Value(default, None, "", "assumed", None, option)
    return Value(float(value), None, "", "given", None, option)


def check_name(name: str, what: str = "--name") -> str:
    """``name`` if it is a name p2cfg writes into URDF (:data:`URDF_NAME`), else ArgumentError."""
    from p2cfg.errors import ArgumentError
    from p2cfg.text import safe

    if not URDF_NAME.match(name):
        raise ArgumentError(f"{what} {safe(name)!r} is not a URDF name p2cfg writes",
                            hint="use letters, digits, '_', '.' and '-' (up to 64), starting "
                                 "with a letter or '_'")
    return name


def robot_name(given: str | None, geo: Geometry, notes: list[str]) -> str:
    """``--name``, else the files' Subclass, else the first file's stem; a name from a file
    that is no URDF name is cleaned (letters, digits, ``_.-``), with a note."""
    from p2cfg.text import safe

    if given is not None:
        return check_name(given)
    raw = geo.subclass or (Path(geo.files[0]).stem if geo.files else "") or "robot"
    if URDF_NAME.match(raw):
        return raw
    clean = re.sub(r"[^A-Za-z0-9_.\-]", "_", raw)[:64]
    clean = clean if URDF_NAME.match(clean) else f"robot_{clean}"[:64]
    notes.append(f"the robot name {safe(raw)!r} is no URDF name; written as {clean!r} "
                 "(give --name NAME)")
    return clean


def describe(docs: Sequence[YamlDoc], *, name: str | None = None, sonar_z: float | None = None,
             laser_z: float | None = None, wheel_radius: float | None = None,
             wheel_separation: float | None = None) -> Description:
    """The description of the robot ``docs`` describe (a type file, then name files, in
    layering order).  Options in metres; ``None``: the files' value or p2cfg's default.
    ``laser_z`` applies to lasers whose LaserZ is 0 (not given)."""
    from p2cfg.params.plot import effective, geometry

    data, notes = effective(docs)
    geo = geometry(docs, data)
    _refuse_unusable(docs, data, geo)
    notes = notes + geo.notes
    desc_name = robot_name(name, geo, notes)
    radius = metres(wheel_radius, DEFAULT_WHEEL_RADIUS, "--wheel-radius")
    separation = _separation(geo, wheel_separation)
    frames = [Frame("base_link", "", "base", comment="ARIA's robot origin on the floor"),
              Frame("base_footprint", "base_link", "footprint",
                    comment="base_link projected on the floor (they coincide)")]
    frames += _wheels(separation, radius)
    sz = metres(sonar_z, DEFAULT_SONAR_Z, "--sonar-z")
    frames += [Frame(f"sonar_{s.index}", "base_link", "sonar", mm(s.x, s.where), mm(s.y, s.where), sz,
                     yaw=deg(s.th, s.where), index=s.index, comment=f"SonarUnit {s.index}")
               for s in geo.sonars]
    lz = metres(laser_z, DEFAULT_LASER_Z, "--laser-z")
    frames += [_laser(geo, data, laser, lz) for laser in geo.lasers]
    iz = Value(DEFAULT_IR_Z, None, "", "assumed")
    frames += [Frame(f"ir_{u.index}", "base_link", "ir", mm(u.x, u.where), mm(u.y, u.where), iz,
                     index=u.index, comment=f"IRUnit {u.index} (irType {u.ir_type})")
               for u in geo.irs]
    frames += _bumpers(geo)
    frames = _unique(frames, notes)
    notes += _unused(frames, sonar_z=sonar_z, laser_z=laser_z)
    desc = Description(desc_name, geo.robot_class, geo.subclass, list(geo.files), frames, separation,
                       radius, *_rectangle(geo, data), notes=notes)
    desc.assumed = _assumed(desc)
    return desc


#: the true/false values a description depends on (section ``None``: every laser section)
_FLAGS = ((None, "LaserFlipped"), (None, "LaserAutoConnect"), (ACCESSORIES, "FrontBumpers"),
          (ACCESSORIES, "RearBumpers"))


def _refuse_unusable(docs: Sequence[YamlDoc], data: dict[str, Any], geo: Geometry) -> None:
    """ParamFileError (at its file:line) for a value the description would replace by a
    stand-in (a length that is no finite number, a flag that is no true/false, a wheel
    separation beyond 100 m): a description must not cite the file for what it made up."""
    from p2cfg.errors import ParamFileError
    from p2cfg.params.plot import MAX_MM, Finding, laser_sections, where_key
    from p2cfg.text import safe

    bad = [Finding(b.file, b.line, b.code, b.message.split("; drawn as ")[0]) for b in geo.bad]
    for section, key in _FLAGS:
        for sec in [section] if section else [name for name, _ in laser_sections(data)]:
            value = (data.get(sec) or {}).get(key)
            if value is not None and not isinstance(value, bool):
                at = where_key(docs, sec, key)
                bad.append(Finding(at.file, at.line, "bad-value",
                                   f"{sec}.{key}: {safe(repr(value))} is not true or false"))
    if geo.diff_conv > 0 and 2.0 / geo.diff_conv > MAX_MM:
        at = where_key(docs, CONVERSIONS, "DiffConvFactor")
        bad.append(Finding(at.file, at.line, "bad-value", f"{CONVERSIONS}.DiffConvFactor: "
                           f"{geo.diff_conv:g} makes a wheel separation (2/DiffConvFactor) of "
                           f"{2.0 / geo.diff_conv:g} mm, more than any robot measures"))
    if bad:
        first, more = bad[0], len(bad) - 1
        raise ParamFileError(first.message + (f" (and {more} more)" if more else ""),
                             path=first.file, line=first.line or None,
                             hint="fix it in the file (p2cfg validate FILE lists every problem); "
                                  "p2cfg ros writes no description from a value it cannot use")


def _unused(frames: list[Frame], **given: float | None) -> list[str]:
    """A note for each height option given that no frame takes (it would be ignored unsaid)."""
    why = {"sonar_z": "the files give no SonarUnit", "laser_z": "every laser's LaserZ is given in "
           "the files"}
    kinds = {"sonar_z": "sonar", "laser_z": "laser"}
    out = []
    for key, value in given.items():
        option = "--" + key.replace("_", "-")
        if value is not None and not any(f.kind == kinds[key] and f.z.rule == option for f in frames):
            why_not = why[key] if any(f.kind == kinds[key] for f in frames) or key == "sonar_z" \
                else "the files give no laser"
            out.append(f"{option} {value:g} is not used: {why_not}")
    return out


def _unique(frames: list[Frame], notes: list[str]) -> list[Frame]:
    """One frame per name (a list entry whose index is given twice: the later one, as a
    later value wins in ARIA), so the URDF has no two links of one name."""
    last = {f.name: f for f in frames}
    out = [f for f in frames if last[f.name] is f]
    for name in sorted({f.name for f in frames if last[f.name] is not f}):
        notes.append(f"{name}: its index is given more than once; the last entry is used")
    return out


def _separation(geo: Geometry, given: float | None) -> Value:
    where = geo.origin.get((CONVERSIONS, "DiffConvFactor"))
    if given is not None:
        return Value(float(given), None, "", "given", None, "--wheel-separation")
    if geo.diff_conv > 0:
        sep = 2.0 / geo.diff_conv
        return Value(sep / 1000.0, sep, "mm", "derived", where, "2/DiffConvFactor")
    return Value(geo.width * 0.8 / 1000.0, None, "", "assumed", None, "--wheel-separation")


def _wheels(separation: Value, radius: Value) -> list[Frame]:
    half = separation.si / 2
    out = []
    for side, sign in (("left", 1.0), ("right", -1.0)):
        y = Value(sign * half, None if separation.aria is None else sign * separation.aria / 2,
                  separation.unit, separation.how, separation.where,
                  (separation.rule + "/2") if separation.how == "derived" else separation.rule)
        out.append(Frame(f"{side}_wheel", "base_link", "wheel", y=y, z=radius,
                         comment=f"{side} drive wheel (continuous, axis y)"))
    return out


def _laser(geo: Geometry, data: dict[str, Any], laser: Laser, lz: Value) -> Frame:
    sec = laser.section

    def at(key: str) -> Where | None:
        return geo.origin.get((sec, key))

    z = mm(laser.z, at("LaserZ")) if laser.z else lz
    flip = Value(math.pi if laser.flipped else 0.0, None, "", "derived",
                 at("LaserFlipped"), "LaserFlipped true: roll pi" if laser.flipped else
                 "LaserFlipped false: roll 0")
    port = " ".join(p for p in (_text(data, sec, "LaserPortType"), _text(data, sec, "LaserPort")) if p)
    comment = f"{sec}: LaserType {laser.laser_type or '(none)'}" + (f", port {port}" if port else "")
    comment += ", flipped" if laser.flipped else ""
    return Frame("laser" if laser.number == 1 else f"laser_{laser.number}", "base_link", "laser",
                 mm(laser.x, at("LaserX")), mm(laser.y, at("LaserY")), z, flip, ZERO,
                 deg(laser.th, at("LaserTh")), laser.number, comment)


def _text(data: dict[str, Any], section: str, key: str) -> str:
    """A text value the geometry does not keep (LaserPort ...), made printable."""
    from p2cfg.text import safe

    sec = data.get(section)
    value = sec.get(key) if isinstance(sec, dict) else None
    return safe(str(value)) if isinstance(value, str) else ""


def _bumpers(geo: Geometry) -> list[Frame]:
    from p2cfg.params.plot import bumper_angles

    out = []
    z = Value(DEFAULT_BUMPER_Z, None, "", "assumed")
    for side, count, rear in (("front", geo.front_bumpers, False), ("rear", geo.rear_bumpers, True)):
        where = geo.origin.get((ACCESSORIES, f"Num{side.capitalize()}Bumpers"))
        rule = f"segment of Num{side.capitalize()}Bumpers on RobotRadius (ArBumpers)"
        for i, angle in enumerate(bumper_angles(count, rear), 1):
            a = math.radians(angle)
            x, y = geo.radius * math.cos(a), geo.radius * math.sin(a)
            out.append(Frame(f"{side}_bumper_{i}", "base_link", "bumper", mm(x, where, "derived", rule),
                             mm(y, where, "derived", rule), z, yaw=deg(angle, where, "derived", rule),
                             index=i, comment=f"{side} bumper segment {i} of {count}"))
    return out


def _rectangle(geo: Geometry, data: dict[str, Any]) -> tuple[Value, Value, Value, Value]:
    sec = data.get(GENERAL)
    general: dict[str, Any] = sec if isinstance(sec, dict) else {}

    def side(key: str, value: float) -> Value:
        where = geo.origin.get((GENERAL, key))
        raw = general.get(key)
        if isinstance(raw, (int, float)) and not isinstance(raw, bool) and raw > 0:
            return mm(value, where)
        return mm(value, geo.origin.get((GENERAL, "RobotLength")), "derived",
                  f"{key} 0: RobotLength/2")

    return (side("RobotLengthFront", geo.front), side("RobotLengthRear", geo.rear),
            mm(geo.width, geo.origin.get((GENERAL, "RobotWidth"))),
            mm(geo.radius, geo.origin.get((GENERAL, "RobotRadius"))))


def _assumed(desc: Description) -> list[Assumed]:
    groups: dict[tuple[str, str, float], list[str]] = {}
    what = {"sonar": "sonar height", "laser": "laser height (LaserZ 0)", "ir": "IR height",
            "bumper": "bumper height", "wheel": "wheel radius"}
    for frame in desc.frames:
        if frame.z.how == "assumed" and frame.kind in what:
            groups.setdefault((what[frame.kind], frame.z.rule, frame.z.si), []).append(frame.name)
    out = [Assumed(w, v, opt, tuple(names)) for (w, opt, v), names in groups.items()]
    if desc.wheel_separation.how == "assumed":
        out.append(Assumed("wheel separation (no DiffConvFactor; 0.8 x RobotWidth)",
                           desc.wheel_separation.si, "--wheel-separation"))
    return out


# -- from the command line's inputs ------------------------------------------------------------


def read_inputs(inputs: str | Sequence[str], params_dir: str | None = None,
                notes: list[str] | None = None) -> list[YamlDoc]:
    """The parameter files ``inputs`` name: paths (layered in order), or, as the first input
    and no such file, a subclass name, looked up as ``p2cfg lookup --subclass`` does
    (``params_dir``), its files then layered under the other inputs.  What the lookup
    warns about is added to ``notes``."""
    from p2cfg.errors import ArgumentError
    from p2cfg.reading import read_param_set

    items = [inputs] if isinstance(inputs, str) else list(inputs)
    if not items:
        raise ArgumentError("no INPUT: give parameter files or a subclass name",
                            hint="p2cfg ros urdf p3dx-sh, or p2cfg ros urdf params/p3dx-sh.yaml my/Rover.yaml")
    paths = [*_looked_up(items[0], params_dir, [] if notes is None else notes), *items[1:]]
    for path in paths:
        _not_aria(path)
    docs = [read_param_set(p) for p in paths]
    _one_robot(docs, notes)
    return docs


def _one_robot(docs: Sequence[YamlDoc], notes: list[str] | None) -> None:
    """ArgumentError unless ``docs`` are one robot as ARIA layers it: a robot-type file first,
    no second one (a name file alone, or two type files, would describe a robot made of
    ARIA's generic defaults, or of two robots); :func:`p2cfg.layering.layering_warnings`
    says what else is unlike ARIA (a second name file), as notes."""
    from p2cfg.errors import ArgumentError
    from p2cfg.layering import layering_warnings
    from p2cfg.text import safe

    kinds = [doc.data.get("kind") if isinstance(doc.data, dict) else None for doc in docs]
    if kinds and kinds[0] == "robot-name":
        raise ArgumentError(f"{safe(docs[0].source)}: is a robot-name file; it layers over the "
                            "robot's type file", hint="give the type file (or the subclass) first, "
                            f"then {safe(docs[0].source)}")
    if "robot-type" in kinds[1:]:
        second = docs[kinds.index("robot-type", 1)].source
        raise ArgumentError(f"{safe(second)}: is a second robot-type file; ARIA layers one "
                            "type file, then name files", hint="give one type file (or subclass), "
                            "then the robot's name files")
    if notes is not None:
        notes += layering_warnings([(doc.source, kind) for doc, kind in zip(docs, kinds, strict=True)])


def _not_aria(path: str) -> None:
    from p2cfg.errors import ParamFileError

    if path.lower().endswith(".p"):
        raise ParamFileError("is an ARIA .p file; p2cfg ros reads YAML parameter files "
                             "(their lines are the provenance it writes)", path=path,
                             hint="convert it first: p2cfg aria import FILE.p --to DIR")


def _looked_up(item: str, params_dir: str | None, notes: list[str]) -> list[str]:
    import os

    if os.path.lexists(item) or any(ch in item for ch in "/\\") or item.lower().endswith((".yaml", ".yml")):
        return [item]
    from p2cfg.params.lookup import lookup

    found = lookup(None, item, None, params_dir)
    notes += found.warnings
    paths = [e.path for e in found.files if e.exists]
    if not paths and found.defaults != "generic":
        paths = [found.defaults]
    return paths


def describe_inputs(inputs: str | Sequence[str], *, params_dir: str | None = None,
                    **options: Any) -> Description:
    """:func:`describe` of :func:`read_inputs` (``options``: describe's)."""
    notes: list[str] = []
    desc = describe(read_inputs(inputs, params_dir, notes), **options)
    desc.notes[:0] = notes
    return desc
