"""``ros check``: hand-written robot descriptions compared with what the parameter files say.

:func:`check` reads each description file (:mod:`p2cfg.ros.read`: URDF, xacro, Nav2 or
ros2_control YAML) and compares it with the expected description of the robot
(:func:`p2cfg.ros.frames.describe`):

* each laser frame (``laser``, ``laser_2``, ...; or the frame ``--frame laser=NAME`` names)
  with LaserX/Y/Z (LaserZ only when the files give it) and its orientation with
  LaserTh and LaserFlipped (roll pi; an upside-down laser turned by yaw is a mismatch with
  a hint);
* each ``sonar_N`` frame with SonarUnit N (x, y and heading; ARIA gives no sonar height);
* the wheel joints: a joint whose name says left must be at +y (REP 103), right at -y,
  and their separation, and every drive plugin's ``wheelSeparation`` or controller's
  ``wheel_separation``, with the separation ``wheel_separation`` gives (a mismatch) or the
  files derive (2/DiffConvFactor: a difference from a derivation is a note, not a mismatch,
  but the description's own separations must agree with each other);
* each ``footprint`` (its front, rear, left and right extents, and a polygon's cover of the
  corners) with ARIA's rectangle and
  each ``robot_radius`` with RobotRadius.

Heights (ARIA's LaserZ: above the floor) are measured from ``base_footprint`` when the
description has one (REP 105: base_link projected on the floor), else from ``base_link``.
Positions are compared within ``tolerance_mm``, orientations (the whole rotation, so
``rpy`` spellings of one rotation agree) within ``tolerance_deg``.  What ARIA's files do
not give (sonar height, laser height when LaserZ is 0, wheel radius) is not compared, and
the result says so (:attr:`CheckResult.not_compared`).
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

from p2cfg.params.plot import Where

if TYPE_CHECKING:
    from p2cfg.ros.frames import Description, Frame, Value
    from p2cfg.ros.read import Document, Pose

DEFAULT_TOLERANCE_MM = 10.0
DEFAULT_TOLERANCE_DEG = 2.0
#: ARIA's key for each value of a frame kind, for the messages
KEYS = {"laser": {"x": "LaserX", "y": "LaserY", "z": "LaserZ", "yaw": "LaserTh", "roll": "LaserFlipped"},
        "sonar": {"x": "SonarUnit {i} x", "y": "SonarUnit {i} y", "z": "sonar height",
                  "yaw": "SonarUnit {i} th"}}
#: the frame names ARIA's lasers and sonars get (a frame so named must be one of them)
ARIA_NAME = re.compile(r"\A(?:laser(?:_(?:[2-9]|[1-9]\d+))?|sonar_(?:0|[1-9]\d*))\Z")
_LASERISH = re.compile(r"laser|lidar|scan|lms|hokuyo|urg|sick|tim\d", re.IGNORECASE)


@dataclass(frozen=True)
class Mismatch:
    """One thing a description says differently from the parameter files."""

    code: str  # laser-pose, laser-orientation, sonar-pose, ..., footprint, robot-radius
    what: str  # "laser x", "footprint front"
    where: Where  # the description's file and line
    given: str  # the description's value, in both unit systems
    expected: str  # the files' value, in both unit systems
    source: str  # where the files' value comes from (file:line, derived: ...)
    off: str = ""  # by how much, and the tolerance
    hint: str = ""
    frame: str = ""
    #: the numbers compared, for scripts: metres (positions) or radians (``rpy``), None if none
    numbers: tuple[Any, Any, str] = (None, None, "")

    @property
    def text(self) -> str:
        """The line without the description's file:line (an annotation on that line)."""
        off = f": {self.off}" if self.off else ""
        hint = f"; hint: {self.hint}" if self.hint else ""
        return f"{self.what} {self.given}, but {self.source} says {self.expected}{off}{hint}"

    def __str__(self) -> str:
        return f"{_where(self.where)}: {self.text}"

    def to_dict(self) -> dict[str, Any]:
        return {"code": self.code, "what": self.what, "frame": self.frame or None,
                "file": self.where.file, "line": self.where.line or None, "given": self.given,
                "expected": self.expected, "source": self.source, "off": self.off or None,
                "hint": self.hint or None, "given_value": self.numbers[0],
                "expected_value": self.numbers[1], "unit": self.numbers[2] or None,
                "message": str(self)}


def _where(where: Where) -> str:
    return f"{where.file}:{where.line}" if where.line else where.file


@dataclass
class CheckResult:
    """What :func:`check` found: mismatches, and what was and was not compared."""

    descriptions: list[str]
    params: list[str]
    robot: str
    tolerance_mm: float
    tolerance_deg: float
    mismatches: list[Mismatch] = field(default_factory=list)
    compared: list[str] = field(default_factory=list)
    not_compared: list[str] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)

    @property
    def ok(self) -> bool:
        return not self.mismatches

    def to_dict(self) -> dict[str, Any]:
        return {"ok": self.ok, "robot": self.robot, "descriptions": self.descriptions,
                "params": self.params, "tolerance_mm": self.tolerance_mm,
                "tolerance_deg": self.tolerance_deg,
                "mismatches": [m.to_dict() for m in self.mismatches], "compared": self.compared,
                "not_compared": self.not_compared, "notes": self.notes}


# -- numbers in both unit systems ------------------------------------------------------------


def _g(value: float) -> str:
    """4 significant digits; never ``-0``."""
    text = f"{value:.4g}"
    return "0" if text in ("-0", "0") else text


def length(metres: float) -> str:
    return f"{_g(metres)} m ({_g(metres * 1000)} mm)"


def angles(rad: Sequence[float]) -> str:
    shown = " ".join(_g(a) for a in rad)
    return f"{shown} rad ({' '.join(_g(math.degrees(a)) for a in rad)} deg)"


class _Checker:
    def __init__(self, expected: Description, tol_mm: float, tol_deg: float,
                 rename: dict[str, str], result: CheckResult) -> None:
        self.exp = expected
        self.tol_m = tol_mm / 1000.0
        self.tol_rad = math.radians(tol_deg)
        self.rename = rename
        self.result = result
        self.skipped: dict[str, list[str]] = {}
        #: the description's first wheel separation: the others must agree with it
        self.first_separation: tuple[float, Where, str] | None = None

    def skip(self, what: str, name: str, why: str) -> None:
        """Something not compared, grouped by ``what``: ``z (...) of sonar_0 .. sonar_15``."""
        self.skipped.setdefault(what + why, []).append(name)

    def finish(self) -> None:
        result = self.result
        for what, names in self.skipped.items():
            shown = ", ".join(names) if len(names) <= 3 else f"{names[0]} .. {names[-1]} ({len(names)})"
            result.not_compared.append(f"{what} {shown}")
        result.notes = list(dict.fromkeys(result.notes))
        result.not_compared = list(dict.fromkeys(result.not_compared))
        result.compared = list(dict.fromkeys(result.compared))

    def add(self, mismatch: Mismatch) -> None:
        self.result.mismatches.append(mismatch)

    def off_m(self, diff: float) -> str:
        return f"off by {_g(abs(diff) * 1000)} mm (tolerance {self.tol_m * 1000:g} mm)"

    def compare_length(self, code: str, what: str, given: float, where: Where, value: Value,
                       key: str, *, frame: str = "", hint: str = "") -> bool:
        if abs(given - value.si) <= self.tol_m + 1e-9:
            return True
        self.add(Mismatch(code, what, where, length(given), length(value.si), _source(value, key),
                          self.off_m(given - value.si), hint, frame, (given, value.si, "m")))
        return False

    # -- frames --

    def frames(self, doc: Document) -> None:
        poses = doc.frames
        for frame in self.exp.frames:
            if frame.kind not in ("laser", "sonar"):
                continue
            name = self.rename.get(frame.name, frame.name)
            pose = poses.get(name)
            if pose is None:
                self.missing(doc, frame, name)
                continue
            self.frame(frame, pose, _floor(doc))
        for name, pose in poses.items():
            if ARIA_NAME.match(name) and self.exp.frame(name) is None and name not in \
                    self.rename.values():
                self.extra(name, pose)

    def missing(self, doc: Document, frame: Frame, name: str) -> None:
        if frame.kind == "laser":
            like = [n for n in doc.frames if _LASERISH.search(n)]
            give = f"; give --frame {frame.name}=NAME (frames like it: {', '.join(like[:4])})" if like else ""
            self.result.not_compared.append(f"{doc.source}: no frame {name!r} for "
                                            f"{frame.comment.split(':')[0]}{give}")
        elif frame.kind == "sonar":
            self.skip(f"{doc.source}: no frame for", f"SonarUnit {frame.index}", "")

    def extra(self, name: str, pose: Pose) -> None:
        if name.startswith("laser"):
            number = 1 if name == "laser" else int(name.split("_")[1])
            what = "Laser parameters" if number == 1 else f"Laser {number} parameters"
            expected = f"no laser there (no {what} with a LaserType)"
        else:
            expected = f"no SonarUnit {name.split('_')[1]}"
        self.add(Mismatch("unknown-frame", f"{name} at", pose.where, length_xyz(pose.xyz), expected,
                          ", ".join(self.exp.files), frame=name))

    def frame(self, frame: Frame, pose: Pose, floor: float) -> None:
        keys = KEYS[frame.kind]
        what = frame.name if pose.name == frame.name else f"{frame.name} ({pose.name})"
        heights = (pose.xyz[0], pose.xyz[1], pose.xyz[2] - floor)
        hint = self.swapped_hint(frame, pose)
        for axis, given, value in zip("xyz", heights, (frame.x, frame.y, frame.z), strict=True):
            key = keys[axis].format(i=frame.index)
            if value.how in ("assumed", "given"):
                self.skip(f"z (ARIA's files give no {'LaserZ' if frame.kind == 'laser' else 'sonar height'}) of",
                          frame.name, "")
                continue
            if not self.compare_length(f"{frame.kind}-pose", f"{what} {axis}", given, pose.where,
                                       value, key, frame=frame.name, hint=hint):
                hint = ""  # said once, on the first axis that is off (x, or y for a mirror)
        self.orientation(frame, pose, what)
        self.result.compared.append(frame.name)

    def orientation(self, frame: Frame, pose: Pose, what: str) -> None:
        from p2cfg.ros.read import angle_between, rot_rpy

        want = rot_rpy(*frame.rpy)
        apart = angle_between(want, pose.rot)
        if apart <= self.tol_rad + 1e-9:
            return
        keys = KEYS[frame.kind]
        sources = [_source(frame.yaw, keys["yaw"].format(i=frame.index))]
        if frame.kind == "laser":
            sources.append(_source(frame.roll, keys["roll"]))
        self.add(Mismatch(f"{frame.kind}-orientation", f"{what} rpy", pose.where, angles(pose.rpy),
                          angles(frame.rpy), " and ".join(sources),
                          f"{_g(math.degrees(apart))} deg apart (tolerance "
                          f"{math.degrees(self.tol_rad):g} deg)", _flip_hint(frame, pose), frame.name,
                          (list(pose.rpy), list(frame.rpy), "rad")))

    def swapped_hint(self, frame: Frame, pose: Pose) -> str:
        """A sonar frame that sits where another SonarUnit is: say which."""
        if frame.kind != "sonar":
            return ""
        for other in self.exp.of_kind("sonar"):
            if other is not frame and math.hypot(other.x.si - pose.xyz[0],
                                                 other.y.si - pose.xyz[1]) <= self.tol_m:
                mirror = "left/right" if abs(other.x.si - frame.x.si) <= self.tol_m else "front/back"
                return (f"it is where SonarUnit {other.index} is ({other.x.aria:g}, "
                        f"{other.y.aria:g} mm): frames swapped ({mirror})?")
        return ""

    # -- wheels --

    def wheels(self, doc: Document) -> None:
        wheels = [(j, doc.frames[j.child]) for j in doc.joints if _is_wheel(j.name, j.child, j.kind)]
        if not wheels:
            if doc.kind != "yaml":
                self.result.not_compared.append(f"{doc.source}: no wheel joints (continuous or "
                                                "revolute, named *wheel* or *hub*)")
            self.separations(doc)
            return
        sides: dict[str, list[tuple[Any, Pose]]] = {"left": [], "right": []}
        for joint, pose in wheels:
            side = _side(joint.name, joint.child)
            if side is None:
                self.result.not_compared.append(f"{_where(joint.where)}: wheel {joint.child}: its "
                                                "name says neither left nor right (side not checked)")
                continue
            sides[side].append((joint, pose))
            if (pose.xyz[1] > 0) != (side == "left") or abs(pose.xyz[1]) < 1e-9:
                self.add(Mismatch("wheel-side", f"{side} wheel {joint.child} at y", joint.where,
                                  length(pose.xyz[1]), f"{side} of the robot, y {'>' if side == 'left' else '<'} 0",
                                  "REP 103 (x forward, y left)", "",
                                  "the left and right wheels are swapped" if side == "left" else
                                  "ROS's left is +y: the wheels are on the wrong sides",
                                  joint.child))
        self.result.compared.append("wheel sides")
        if self.exp.wheel_radius.how != "file":
            self.result.not_compared.append("wheel radius: ARIA's files give none")
        if sides["left"] and sides["right"]:
            left = sum(abs(p.xyz[1]) for _, p in sides["left"]) / len(sides["left"])
            right = sum(abs(p.xyz[1]) for _, p in sides["right"]) / len(sides["right"])
            self.separation(left + right, sides["left"][0][0].where, "wheel separation (joints)")
        self.separations(doc)

    def separations(self, doc: Document) -> None:
        for setting in doc.separations:
            value = setting.value
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                from p2cfg.ros.read import DescriptionError

                raise DescriptionError(f"{setting.key} is not a number", path=setting.where.file,
                                       line=setting.where.line)
            self.separation(float(value), setting.where, setting.key)

    def separation(self, given: float, where: Where, what: str) -> None:
        value = self.exp.wheel_separation
        if value.how != "given":  # no measurement to compare with: each must agree with the first
            self.agree(given, where, what)
        if value.how == "assumed":
            self.result.not_compared.append(f"{what}: the files give no wheel separation "
                                            "(no DiffConvFactor); give --wheel-separation M")
            return
        self.result.compared.append(what)
        if value.how != "derived":
            self.compare_length("wheel-separation", what, given, where, value, "wheel separation")
            return
        self.result.notes.append(f"wheel separation {length(value.si)} is derived "
                                 f"({value.rule}), not measured")
        if abs(given - value.si) > self.tol_m + 1e-9:  # a derivation, not a measurement: a note
            differs = Mismatch("wheel-separation", what, where, length(given), length(value.si),
                               _source(value, "wheel separation"), self.off_m(given - value.si))
            self.result.notes.append(f"{differs}; not a mismatch: {value.rule} is a derivation, "
                                     "not a measurement (compare strictly with --wheel-separation M)")

    def agree(self, given: float, where: Where, what: str) -> None:
        """A wheel separation the description contradicts itself with (attackpolish #2): the
        spec's P3-DX drive plugin (0.158 m) against its own hubs (0.30 m) is a mismatch,
        whatever a derived value says."""
        if self.first_separation is None:
            self.first_separation = (given, where, what)
            return
        first, first_where, first_what = self.first_separation
        if abs(given - first) > self.tol_m + 1e-9:
            self.add(Mismatch("wheel-separation", what, where, length(given), length(first),
                              f"{_where(first_where)} {first_what}", self.off_m(given - first),
                              "the description's own wheel separations disagree",
                              numbers=(given, first, "m")))

    # -- footprint and radius --

    def corners(self, key: str, points: list[tuple[float, float]], where: Where,
                sides: tuple[Value, Value, Value]) -> None:
        """A polygon with the rectangle's extents may still cut its corners off (a diamond)."""
        front, rear, half = sides
        for x, xv, xk in ((front.si, front, "RobotLengthFront"), (-rear.si, rear, "RobotLengthRear")):
            for y in (half.si, -half.si):
                off = _outside((x, y), points)
                if off <= self.tol_m + 1e-9:
                    continue
                self.add(Mismatch("footprint", key, where, f"leaves out the corner {_corner_text(x, y)}",
                                  "it is inside the robot's rectangle",
                                  f"{_source(xv, xk)} and {_source(half, 'RobotWidth/2')}",
                                  self.off_m(off), numbers=(off, 0.0, "m")))

    def footprints(self, doc: Document) -> None:
        from p2cfg.ros.read import DescriptionError, footprint_points

        for setting in doc.footprints:
            points = footprint_points(setting.value)
            if points is None or 0 < len(points) < 3:
                raise DescriptionError(f"{setting.key} is not a footprint: give \"[[x, y], ...]\" "
                                       "(three points or more, metres)", path=setting.where.file,
                                       line=setting.where.line)
            if not points:
                self.result.notes.append(f"{_where(setting.where)}: {setting.key} is empty: Nav2 "
                                         "uses robot_radius")
                continue
            self.footprint(setting.key, points, setting.where)
        for setting in doc.radii:
            value = setting.value
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise DescriptionError(f"{setting.key} is not a number", path=setting.where.file,
                                       line=setting.where.line)
            self.compare_length("robot-radius", setting.key, float(value), setting.where,
                                self.exp.robot_radius, "RobotRadius")
            self.result.compared.append(setting.key)

    def footprint(self, key: str, points: list[tuple[float, float]], where: Where) -> None:
        from p2cfg.ros.frames import Value

        if len(points) > 3 and _close(points[0], points[-1]):  # a closed ring: the same polygon
            points = points[:-1]
        xs, ys = [p[0] for p in points], [p[1] for p in points]
        rectangle = not (len(points) != 4 or len({round(x, 6) for x in xs}) != 2 or len({round(y, 6) for y in ys}) != 2)
        if not rectangle:
            self.result.notes.append(f"{_where(where)}: {key} is not an axis-aligned rectangle: "
                                     "its bounding box and whether it covers ARIA's corners "
                                     "are compared")
        e = self.exp
        half = Value(e.width.si / 2, None if e.width.aria is None else e.width.aria / 2, "mm",
                     e.width.how, e.width.where, "RobotWidth/2")
        front, rear = max(xs), -min(xs)
        hint = ""
        if (front - rear) * (e.front.si - e.rear.si) < 0 and abs(front - rear) > self.tol_m:
            hint = (f"the asymmetry is reversed: the files make the robot reach further "
                    f"{'forward' if e.front.si > e.rear.si else 'back'} (front {e.front.si * 1000:g} mm, "
                    f"rear {e.rear.si * 1000:g} mm)")
        before = len(self.result.mismatches)
        extents = (front, rear, max(ys), -min(ys))
        for what, given, value, name in zip(("front", "rear", "left", "right"), extents,
                                            (e.front, e.rear, half, half),
                                            ("RobotLengthFront", "RobotLengthRear", "RobotWidth/2",
                                             "RobotWidth/2"), strict=True):
            self.compare_length("footprint", f"{key} {what}", given, where, value, name,
                                hint=hint if what in ("front", "rear") else "")
        if not rectangle:
            self.corners(key, points, where, (e.front, e.rear, half))
        if len(self.result.mismatches) > before:
            owners = _whose(extents, self.tol_m)
            if owners:
                shown = ", ".join(owners[:10]) + (f" and {len(owners) - 10} more" if len(owners) > 10 else "")
                self.result.notes.append(f"{_where(where)}: {key} is the rectangle of the shipped "
                                         f"type{'s' if len(owners) > 1 else ''} {shown}: another "
                                         "robot's footprint?")
        self.result.compared.append(key)


def _close(a: tuple[float, float], b: tuple[float, float]) -> bool:
    return abs(a[0] - b[0]) < 1e-9 and abs(a[1] - b[1]) < 1e-9


def _outside(point: tuple[float, float], polygon: list[tuple[float, float]]) -> float:
    """How far ``point`` is outside ``polygon`` (metres; 0 inside or on it)."""
    x, y = point
    inside = False
    nearest = math.inf
    for (x1, y1), (x2, y2) in zip(polygon, polygon[1:] + polygon[:1], strict=True):
        if (y1 > y) != (y2 > y) and x < x1 + (y - y1) * (x2 - x1) / (y2 - y1):
            inside = not inside
        dx, dy = x2 - x1, y2 - y1
        t = max(0.0, min(1.0, ((x - x1) * dx + (y - y1) * dy) / (dx * dx + dy * dy or 1.0)))
        nearest = min(nearest, math.hypot(x - x1 - t * dx, y - y1 - t * dy))
    return 0.0 if inside else nearest


def _corner_text(x: float, y: float) -> str:
    return f"{_g(x)}, {_g(y)} m ({_g(x * 1000)}, {_g(y * 1000)} mm)"


def _whose(extents: tuple[float, float, float, float], tol_m: float) -> list[str]:
    """The shipped types whose rectangle (front, rear, left, right; metres) these extents are."""
    from p2cfg.params.plot import GENERAL
    from p2cfg.resources import default_params_dir
    from p2cfg.yamlio import read_yaml

    found = []
    for path in sorted(default_params_dir().glob("*.yaml")):
        data = read_yaml(path).data
        general = data.get(GENERAL) if isinstance(data, dict) else None
        try:
            length, width = float(general["RobotLength"]), float(general["RobotWidth"])  # type: ignore[index]
            front = float(general.get("RobotLengthFront") or 0) or length / 2  # type: ignore[union-attr]
            rear = float(general.get("RobotLengthRear") or 0) or length / 2  # type: ignore[union-attr]
        except (KeyError, TypeError, ValueError):
            continue
        rectangle = (front / 1000, rear / 1000, width / 2000, width / 2000)
        if all(abs(a - b) <= tol_m + 1e-9 for a, b in zip(extents, rectangle, strict=True)):
            found.append(path.stem)
    return found


def _floor(doc: Document) -> float:
    """The floor's z in ``base_link``: ``base_footprint``'s (REP 105: base_link projected on
    the floor) when the description has one, else 0 (base_link on the floor, as p2cfg writes it)."""
    footprint = doc.frames.get("base_footprint")
    return footprint.xyz[2] if footprint is not None else 0.0


def length_xyz(xyz: Sequence[float]) -> str:
    return f"{' '.join(_g(v) for v in xyz)} m ({' '.join(_g(v * 1000) for v in xyz)} mm)"


def _source(value: Value, key: str) -> str:
    """``params/p3dx-sh.yaml:40 LaserX``; ``wheel separation derived: 2/DiffConvFactor (...)``."""
    if value.how == "derived" and key == "wheel separation":
        return f"{key} {value.source}"
    if value.how == "fixed" or value.where is None:
        return f"{key} ({value.source})"
    if value.how == "default":
        return f"{key} (ARIA's default; {value.where.file} does not set it)"
    return f"{value.where} {key}"


def _flip_hint(frame: Frame, pose: Pose) -> str:
    if frame.kind != "laser":
        return ""
    upside_down = pose.rot[2][2] < 0
    flipped = abs(frame.roll.si) > math.pi / 2
    if flipped and not upside_down:
        return ("LaserFlipped true (mounted upside down) is roll pi, not yaw pi: "
                f"rpy=\"{math.pi:.6g} 0 {frame.yaw.si:.6g}\"")
    if upside_down and not flipped:
        return "the frame is upside down (roll pi) but LaserFlipped is false"
    return ""


_WHEEL = re.compile(r"wheel|hub", re.IGNORECASE)
_NOT_DRIVE = re.compile(r"caster|swivel", re.IGNORECASE)


def _is_wheel(joint: str, child: str, kind: str) -> bool:
    names = f"{joint} {child}"
    return kind in ("continuous", "revolute") and bool(_WHEEL.search(names)) and not _NOT_DRIVE.search(names)


def _side(joint: str, child: str) -> str | None:
    names = f"{joint} {child}".lower()
    left, right = "left" in names, "right" in names
    return "left" if left and not right else "right" if right and not left else None


def parse_renames(pairs: Sequence[str]) -> dict[str, str]:
    """``laser=NAME`` options as a mapping; a malformed one is an :class:`ArgumentError`."""
    from p2cfg.errors import ArgumentError

    out: dict[str, str] = {}
    for pair in pairs:
        name, sep, frame = pair.partition("=")
        if not sep or not ARIA_NAME.match(name.strip()) or not frame.strip():
            raise ArgumentError(f"--frame {pair!r}: give ARIANAME=FRAME, ARIANAME one of laser, "
                                "laser_2, ..., sonar_0, ...",
                                hint="--frame laser=laser_frame checks the frame laser_frame "
                                     "against Laser parameters")
        out[name.strip()] = frame.strip()
    return out


def parse_xacro_args(pairs: Sequence[str]) -> dict[str, str]:
    """``NAME:=VALUE`` options (as xacro's command line takes them) as a mapping."""
    from p2cfg.errors import ArgumentError

    out: dict[str, str] = {}
    for pair in pairs:
        name, sep, value = pair.partition(":=")
        if not sep or not re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", name):
            raise ArgumentError(f"--xacro-arg {pair!r}: give NAME:=VALUE",
                                hint="--xacro-arg prefix:=p3dx_ sets $(arg prefix)")
        out[name] = value
    return out


def check(descriptions: str | Sequence[str], params: str | Sequence[str], *,
          tolerance_mm: float = DEFAULT_TOLERANCE_MM, tolerance_deg: float = DEFAULT_TOLERANCE_DEG,
          frames: dict[str, str] | Sequence[str] | None = None, wheel_separation: float | None = None,
          params_dir: str | None = None,
          xacro_args: dict[str, str] | Sequence[str] | None = None) -> CheckResult:
    """Compare description files with the robot the parameter files ``params`` describe
    (paths layered as ARIA does, or a subclass name looked up in ``params_dir``).

    ``frames`` maps ARIA's frame names to the description's (``{"laser": "laser_frame"}``,
    or ``["laser=laser_frame"]``); ``xacro_args`` the xacro files' ``$(arg NAME)`` values
    (``{"prefix": "p3dx_"}`` or ``["prefix:=p3dx_"]``).  Problems with the inputs (a file that does not read, a
    broken tree, no xacro package, a bad option) raise :class:`p2cfg.errors.P2cfgError`
    with exit code 2; mismatches are results (:attr:`CheckResult.mismatches`).
    """
    from p2cfg.errors import EXIT_USAGE, ArgumentError, P2cfgError
    from p2cfg.ros.frames import describe_inputs
    from p2cfg.ros.read import read_description

    files = [descriptions] if isinstance(descriptions, str) else list(descriptions)
    try:
        if not files:
            raise ArgumentError("no DESCRIPTION: give URDF, xacro or Nav2 YAML files")
        _check_numbers(tolerance_mm=tolerance_mm, tolerance_deg=tolerance_deg,
                       wheel_separation=wheel_separation)
        rename = dict(frames) if isinstance(frames, dict) else parse_renames(frames or ())
        expected = describe_inputs(params, params_dir=params_dir, wheel_separation=wheel_separation)
        args = dict(xacro_args) if isinstance(xacro_args, dict) else parse_xacro_args(xacro_args or ())
        docs = [read_description(f, args) for f in files]
        result = CheckResult(files, list(expected.files), expected.name, float(tolerance_mm),
                             float(tolerance_deg))
        result.notes += expected.notes
        _run(_Checker(expected, tolerance_mm, tolerance_deg, rename, result), docs)
    except P2cfgError as exc:
        exc.exit_code = EXIT_USAGE
        raise
    return result


def _check_numbers(**numbers: float | None) -> None:
    """Each number option finite, at least 0 (a wheel separation above 0; None: not given)."""
    from p2cfg.errors import ArgumentError

    for name, value in numbers.items():
        if value is None and name == "wheel_separation":
            continue
        low = "above 0" if name == "wheel_separation" else "at least 0"
        if (not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(value)
                or value < 0 or (value == 0 and name == "wheel_separation")):
            raise ArgumentError(f"{name} (--{name.replace('_', '-')}) must be a finite number "
                                f"{low}, not {value!r}")


def _run(checker: _Checker, docs: list[Document]) -> None:
    from p2cfg.errors import ArgumentError

    for wanted, name in checker.rename.items():
        if checker.exp.frame(wanted) is None:
            raise ArgumentError(f"--frame {wanted}={name}: the parameter files have no {wanted} "
                                "(no such laser or SonarUnit)")
        if not any(name in d.frames for d in docs):
            shown = sorted({n for d in docs for n in d.frames})[:12]
            raise ArgumentError(f"--frame {wanted}={name}: no description has a frame {name!r}",
                                hint=f"its frames: {', '.join(shown) or '(none)'}")
    for doc in docs:
        if doc.kind != "yaml":
            checker.frames(doc)
        checker.wheels(doc)
        checker.footprints(doc)
    checker.finish()
