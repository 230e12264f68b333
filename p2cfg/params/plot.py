"""A top-view drawing of what the parameter files say: geometry, SVG, and hints.

* :func:`geometry` takes the parsed files of one robot (a type file, then name
  files, layered as ARIA applies them: :func:`p2cfg.params.model.merge`) and
  extracts the footprint, sonars, IRs, bumpers and lasers, each value with the
  file and line it came from.
* :func:`render_svg` draws one or two of them (pure: text in, text out), to
  scale in millimetres, the robot's front up.  Every drawn thing is one element
  with a class (``footprint``, ``sonar``, ``laser``, ``bumper``, ``ir``) and a
  ``<title>`` with its values.
* :func:`check` returns geometric oddities as :class:`Finding` (file:line).

ARIA's conventions (robot frame, millimetres and degrees): x forward, y left,
headings counter-clockwise from x.  ``RobotLengthFront``/``Rear`` of 0 mean
half of ``RobotLength``.  Bumper segments are placed as ARIA's ``ArBumpers``
places them: ``NumFrontBumpers`` equal parts of a 135 degree arc on
``RobotRadius`` around the front (the rear ones around the back).  A laser's
field of view is ``LaserStartDegrees``..``LaserEndDegrees`` or, when those are
blank, its driver's default (``LASER_FOV``); ``LaserFlipped`` mirrors it.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

# the shapes are p2cfg.params.geometry's (plotsvg draws them); their names stay here too
from p2cfg.params.geometry import ACCESSORIES as ACCESSORIES
from p2cfg.params.geometry import BUMPER_ARC as BUMPER_ARC
from p2cfg.params.geometry import CONVERSIONS as CONVERSIONS
from p2cfg.params.geometry import DEFAULT_LASER_SIZE as DEFAULT_LASER_SIZE
from p2cfg.params.geometry import GENERAL as GENERAL
from p2cfg.params.geometry import IR as IR
from p2cfg.params.geometry import LASER_FOV as LASER_FOV
from p2cfg.params.geometry import LASER_SIZE as LASER_SIZE
from p2cfg.params.geometry import LMS2XX_CHOICES as LMS2XX_CHOICES
from p2cfg.params.geometry import SONAR as SONAR
from p2cfg.params.geometry import Finding as Finding
from p2cfg.params.geometry import Geometry as Geometry
from p2cfg.params.geometry import Infrared as Infrared
from p2cfg.params.geometry import Laser as Laser
from p2cfg.params.geometry import Sonar as Sonar
from p2cfg.params.geometry import Where as Where
from p2cfg.params.geometry import bumper_angles as bumper_angles
from p2cfg.params.geometry import laser_family as laser_family
from p2cfg.params.geometry import laser_size as laser_size
from p2cfg.text import safe
from p2cfg.yamlio import YamlDoc, YPath

# -- where values come from -----------------------------------------------------------


def _line(doc: YamlDoc, path: YPath) -> int:
    node = doc.node(path)
    return node.start_mark.line + 1 if node is not None else 0


def _entry_pos(doc: YamlDoc, section: str, key: str, index: int) -> int | None:
    sec = doc.data.get(section) if isinstance(doc.data, dict) else None
    units = sec.get(key) if isinstance(sec, dict) else None
    if not isinstance(units, list):
        return None
    found = None
    for pos, unit in enumerate(units):  # the last entry of an index given twice: its numbers win
        if isinstance(unit, dict) and unit.get("index") == index:
            found = pos
    return found


def where_key(docs: Sequence[YamlDoc], section: str, key: str) -> Where:
    """The last file (and line) that sets ``section.key``; the first file when none does."""
    for doc in reversed(docs):
        line = _line(doc, (section, key))
        if line:
            return Where(doc.source, line)
    return Where(docs[0].source if docs else "<defaults>", 0)


def where_entry(docs: Sequence[YamlDoc], section: str, key: str, index: int) -> Where:
    """The last file (and line) with a ``key`` list entry numbered ``index``."""
    for doc in reversed(docs):
        pos = _entry_pos(doc, section, key, index)
        if pos is not None:
            return Where(doc.source, _line(doc, (section, key, pos)))
    return where_key(docs, section, key)


# -- extraction ------------------------------------------------------------------------


#: the largest coordinate or size (mm) drawn: 100 m; anything beyond is a broken file
MAX_MM = 100_000.0
#: the most sonars or IRs (SonarNum, IRNum) and bumper segments the schemas allow
MAX_UNITS, MAX_BUMPERS = 255, 32


def _number(value: Any, limit: float | None = MAX_MM) -> float | None:
    """A finite number (within ``limit``), else None."""
    return None if _unusable(value, limit) else float(value)


def _unusable(value: Any, limit: float | None = MAX_MM, minimum: float | None = None,
              exclusive: bool = False, unit: str = "mm", maximum: float | None = None) -> str | None:
    """Why ``value`` cannot be drawn (None when it can)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return "is not a number"
    if isinstance(value, float) and not math.isfinite(value):
        return "is not a finite number"
    if limit is not None and abs(value) > limit:
        return f"is beyond {limit:g} {unit} ({limit / 1000:g} m), more than any robot measures"
    if minimum is not None and (value < minimum or (exclusive and value <= minimum)):
        return f"is not {'greater than' if exclusive else 'at least'} {minimum:g}"
    if maximum is not None and value > maximum:
        return f"is more than {maximum:g}"
    return None


class _Reader:
    """Values of the merged data, with a note (and a finding) for each one that is not usable."""

    def __init__(self, data: dict[str, Any], docs: Sequence[YamlDoc]) -> None:
        self.data = data
        self.docs = docs
        self.notes: list[str] = []
        self.bad: list[Finding] = []
        self.origin: dict[tuple[str, str], Where] = {}

    def section(self, name: str) -> dict[str, Any]:
        sec = self.data.get(name)
        return sec if isinstance(sec, dict) else {}

    def raw(self, section: str, key: str) -> Any:
        self.origin[(section, key)] = where_key(self.docs, section, key)
        return self.section(section).get(key)

    def num(self, section: str, key: str, default: float, *, minimum: float | None = None,
            exclusive: bool = False, unit: str = "mm", maximum: float | None = None) -> float:
        """The value of ``section.key``; ``default`` (with a note) when it cannot be drawn:
        not a finite number, beyond :data:`MAX_MM` (lengths), outside ``minimum``..``maximum``."""
        value = self.raw(section, key)
        if value is None:
            return default
        limit = MAX_MM if unit == "mm" else None
        bounds = (minimum, exclusive, unit, maximum)
        why = _unusable(value, limit, *bounds)
        if why is None:
            return float(value)
        where = where_key(self.docs, section, key)
        shown = safe(repr(value)) + (f" {unit}" if unit and isinstance(value, (int, float)) and
                                      not isinstance(value, bool) else "")
        for doc in reversed(self.docs):  # an earlier file's usable value, else the default
            sec = doc.data.get(section) if isinstance(doc.data, dict) else None
            earlier = sec.get(key) if isinstance(sec, dict) else None
            if earlier is not None and _unusable(earlier, limit, *bounds) is None:
                default = float(earlier)
                break
        message = f"{section}.{key}: {shown} {why}; drawn as {default:g}"
        self.notes.append(f"{where}: {message}")
        self.bad.append(Finding(where.file, where.line, "bad-value", message))
        return default

    def text(self, section: str, key: str) -> str:
        value = self.raw(section, key)
        return value if isinstance(value, str) else ""

    def flag(self, section: str, key: str) -> bool:
        return self.raw(section, key) is True


def geometry(docs: Sequence[YamlDoc], data: dict[str, Any]) -> Geometry:
    """The geometry in ``data``, the merged parameters of ``docs`` (in layering order)."""
    r = _Reader(data, docs)
    length = r.num(GENERAL, "RobotLength", 500.0, minimum=0, exclusive=True)
    front = r.num(GENERAL, "RobotLengthFront", 0.0, minimum=0) or length / 2
    rear = r.num(GENERAL, "RobotLengthRear", 0.0, minimum=0) or length / 2
    geo = Geometry(
        robot_class=r.text(GENERAL, "Class"),
        subclass=r.text(GENERAL, "Subclass"),
        files=[doc.source for doc in docs],
        width=r.num(GENERAL, "RobotWidth", 400.0, minimum=0, exclusive=True),
        length=length,
        front=front,
        rear=rear,
        radius=r.num(GENERAL, "RobotRadius", 250.0, minimum=0, exclusive=True),
        sonar_num=int(r.num(SONAR, "SonarNum", 0.0, minimum=0, unit="", maximum=MAX_UNITS)),
        ir_num=int(r.num(IR, "IRNum", 0.0, minimum=0, unit="", maximum=MAX_UNITS)),
        diff_conv=r.num(CONVERSIONS, "DiffConvFactor", 0.0, minimum=0, unit="", maximum=1.0),
    )
    geo.sonars = [Sonar(i, x, y, th, where_entry(docs, SONAR, "SonarUnit", i))
                  for i, x, y, th in _units(r, SONAR, "SonarUnit", ("x", "y", "th"))]
    geo.irs = _irs(r, docs)
    if r.flag(ACCESSORIES, "FrontBumpers"):
        geo.front_bumpers = int(r.num(ACCESSORIES, "NumFrontBumpers", 0.0, minimum=0, unit="",
                                         maximum=MAX_BUMPERS))
    if r.flag(ACCESSORIES, "RearBumpers"):
        geo.rear_bumpers = int(r.num(ACCESSORIES, "NumRearBumpers", 0.0, minimum=0, unit="",
                                        maximum=MAX_BUMPERS))
    geo.lasers = [laser for name, number in laser_sections(data)
                  if (laser := _laser(r, name, number)) is not None]
    geo.origin = r.origin
    geo.notes = r.notes
    geo.bad = r.bad
    return geo


def _units(r: _Reader, section: str, key: str, fields: tuple[str, ...]) -> list[tuple[Any, ...]]:
    """``(index, *fields)`` of each list entry whose fields are all numbers."""
    out = []
    units = r.section(section).get(key)
    for unit in units if isinstance(units, list) else ():
        if not isinstance(unit, dict) or not isinstance(unit.get("index"), int):
            continue
        values = [_number(unit.get(f), None if f == "th" else MAX_MM) for f in fields]
        if any(v is None for v in values):
            where = where_entry(r.docs, section, key, unit["index"])
            message = (f"{section}.{key}[{unit['index']}]: not drawn: {'/'.join(fields)} must be "
                       f"finite numbers{f' (x and y within {MAX_MM:g} mm)' if 'x' in fields else ''}")
            r.notes.append(f"{where}: {message}")
            r.bad.append(Finding(where.file, where.line, "bad-value", message))
            continue
        out.append((unit["index"], *values))
    return out


def _irs(r: _Reader, docs: Sequence[YamlDoc]) -> list[Infrared]:
    units = {u.get("index"): u for u in r.section(IR).get("IRUnit") or () if isinstance(u, dict)}
    return [Infrared(i, x, y, units[i].get("irType"), units[i].get("persistenceCycles"),
                     where_entry(docs, IR, "IRUnit", i))
            for i, x, y in _units(r, IR, "IRUnit", ("x", "y"))]


#: the sections ARIA reads: "Laser parameters" (laser 1), "Laser N parameters" for N from 2
_LASER_SECTION = re.compile(r"\ALaser (?:([2-9]|[1-9]\d+) )?parameters\Z")


def laser_sections(data: dict[str, Any]) -> list[tuple[str, int]]:
    """``(section, number)`` of every laser section, in number order."""
    found = []
    for name, body in data.items():
        m = _LASER_SECTION.match(name) if isinstance(body, dict) else None
        if m:
            found.append((name, int(m.group(1) or 1)))
    return sorted(found, key=lambda item: item[1])


def _degrees(r: _Reader, section: str, key: str) -> float | None:
    text = r.text(section, key).strip()
    if not text:
        return None
    try:
        value = float(text)
    except ValueError:
        value = math.nan
    if not math.isfinite(value) or abs(value) > 360.0:
        r.notes.append(f"{where_key(r.docs, section, key)}: {section}.{key}: {safe(text)!r} "
                       "is not a number of degrees; the driver's default is drawn")
        return None
    return value


def default_fov(laser_type: str, degrees_choice: str) -> tuple[float, float]:
    family = laser_family(laser_type)
    if family == "lms2xx" and degrees_choice in LMS2XX_CHOICES:
        half = LMS2XX_CHOICES[degrees_choice] / 2
        return -half, half
    return LASER_FOV.get(family, (-90.0, 90.0))


def _laser(r: _Reader, section: str, number: int) -> Laser | None:
    laser_type = r.text(section, "LaserType")
    autoconnect = r.flag(section, "LaserAutoConnect")
    if not laser_type and not autoconnect:
        return None
    start, end = default_fov(laser_type, r.text(section, "LaserDegreesChoice").strip())
    given_start = _degrees(r, section, "LaserStartDegrees")
    given_end = _degrees(r, section, "LaserEndDegrees")
    start = start if given_start is None else given_start
    end = end if given_end is None else given_end
    flipped = r.flag(section, "LaserFlipped")
    if flipped:
        start, end = -end, -start
    return Laser(section, number, laser_type, r.num(section, "LaserX", 0.0), r.num(section, "LaserY", 0.0),
                 r.num(section, "LaserTh", 0.0, unit="deg"), start, end, flipped, autoconnect,
                 where_key(r.docs, section, "LaserX"), r.num(section, "LaserZ", 0.0))


# -- checks ------------------------------------------------------------------------------


def inside_footprint(geo: Geometry, x: float, y: float) -> bool:
    return -geo.rear < x < geo.front and abs(y) < geo.width / 2


def outside_distance(geo: Geometry, x: float, y: float) -> float:
    """How far (mm) the point is outside the footprint rectangle (0 inside)."""
    dx = max(-geo.rear - x, 0.0, x - geo.front)
    dy = max(-geo.width / 2 - y, 0.0, y - geo.width / 2)
    return math.hypot(dx, dy)


def check(geo: Geometry) -> list[Finding]:
    """Geometric oddities of one robot, in file order."""
    findings = geo.bad + _inward_sonars(geo) + _duplicate_sonars(geo) + _far_lasers(geo)
    findings += _count_mismatch(geo, SONAR, "SonarNum", "SonarUnit", geo.sonar_num,
                                [s.index for s in geo.sonars])
    findings += _count_mismatch(geo, IR, "IRNum", "IRUnit", geo.ir_num, [i.index for i in geo.irs])
    findings += _length_mismatch(geo)
    order = {name: n for n, name in enumerate(geo.files)}
    return sorted(findings, key=lambda f: (order.get(f.file, len(order)), f.line, f.code))


def _inward_sonars(geo: Geometry) -> list[Finding]:
    out = []
    for s in geo.sonars:
        facing = math.cos(math.radians(s.th)) * s.x + math.sin(math.radians(s.th)) * s.y
        if (s.x or s.y) and inside_footprint(geo, s.x, s.y) and facing < 0:
            out.append(Finding(s.where.file, s.where.line, "sonar-inward",
                               f"SonarUnit[{s.index}] at x={s.x:g} y={s.y:g} is inside the footprint and "
                               f"faces inward (th={s.th:g}); check the sign of th, x or y"))
    return out


def _duplicate_sonars(geo: Geometry) -> list[Finding]:
    seen: dict[tuple[float, float, float], Sonar] = {}
    out = []
    for s in geo.sonars:
        pose = (s.x, s.y, s.th % 360.0)
        first = seen.setdefault(pose, s)
        if first is not s:
            out.append(Finding(s.where.file, s.where.line, "sonar-duplicate",
                               f"SonarUnit[{s.index}] has the same position and heading as "
                               f"SonarUnit[{first.index}] (x={s.x:g} y={s.y:g} th={s.th:g})"))
    return out


def _far_lasers(geo: Geometry) -> list[Finding]:
    out = []
    for laser in geo.lasers:
        off = outside_distance(geo, laser.x, laser.y)
        if off > laser.size:
            out.append(Finding(laser.where.file, laser.where.line, "laser-outside",
                               f"{laser.section}: the laser at x={laser.x:g} y={laser.y:g} is {off:.0f} mm "
                               f"outside the footprint, more than its own size ({laser.size:g} mm); "
                               "check LaserX/LaserY and RobotLength/RobotWidth"))
    return out


def _count_mismatch(geo: Geometry, section: str, num_key: str, list_key: str, num: int,
                    indexes: list[int]) -> list[Finding]:
    have = set(indexes)
    missing = [i for i in range(num) if i not in have]
    beyond = sorted(i for i in have if i >= num or i < 0)
    if not missing and not beyond:
        return []
    where = geo.origin.get((section, num_key)) or Where(geo.files[0] if geo.files else "", 0)
    default = "" if where.line else " (not set: ARIA's default)"
    entries = "entry" if len(have) == 1 else "entries"
    parts = [f"{num_key} is {num}{default} but there {'is' if len(have) == 1 else 'are'} {len(have)} "
             f"{list_key} {entries}"]
    if missing:
        parts.append(f"no entry for {_list(missing)} (ARIA puts those at 0,0 heading 0)")
    if beyond:
        slots = f"slots 0..{num - 1} only" if num > 0 else "no slots"
        parts.append(f"{_list(beyond)} not used (ARIA makes {slots})")
    return [Finding(where.file, where.line, f"{list_key.lower()}-count", "; ".join(parts))]


def _list(numbers: list[int]) -> str:
    shown = ", ".join(str(n) for n in numbers[:8])
    return shown + (f" and {len(numbers) - 8} more" if len(numbers) > 8 else "")


def _length_mismatch(geo: Geometry) -> list[Finding]:
    given = [geo.origin.get((GENERAL, k)) for k in ("RobotLengthFront", "RobotLengthRear")]
    if abs(geo.front + geo.rear - geo.length) < 0.5:
        return []
    where = given[0] or Where(geo.files[0] if geo.files else "", 0)
    return [Finding(where.file, where.line, "length-mismatch",
                    f"RobotLengthFront + RobotLengthRear is {geo.front + geo.rear:g} mm but "
                    f"RobotLength is {geo.length:g} mm; the drawing uses front and rear")]


# -- one call for the command line ---------------------------------------------------------


@dataclass
class PlotResult:
    geometries: list[Geometry]
    findings: list[Finding]
    svg: str
    #: the path the SVG was written to (None: not written)
    written: str | None = None
    notes: list[str] = field(default_factory=list)

    def summary(self) -> list[dict[str, Any]]:
        return [{"class": g.robot_class, "subclass": g.subclass, "files": g.files,
                 "width": g.width, "length": g.front + g.rear, "radius": g.radius,
                 "sonars": len(g.sonars), "irs": len(g.irs), "lasers": len(g.lasers),
                 "bumpers": g.front_bumpers + g.rear_bumpers} for g in self.geometries]


def effective(docs: Sequence[YamlDoc]) -> tuple[dict[str, Any], list[str]]:
    """The parameters ARIA ends up with: built-in defaults, then each file in order."""
    from p2cfg.params.model import merge
    from p2cfg.params.subtypes import generic_defaults

    data = generic_defaults()
    notes: list[str] = []
    for doc in docs:
        if isinstance(doc.data, dict):
            data, more = merge(data, doc.data)
            notes += more
    return data, notes


def robots_of(docs: Sequence[YamlDoc]) -> list[list[YamlDoc]]:
    """Files grouped into robots: each robot-type file starts one, the files after it layer on it."""
    robots: list[list[YamlDoc]] = []
    for doc in docs:
        if doc.kind == "robot-type" or not robots:
            robots.append([])
        robots[-1].append(doc)
    return robots


def plot(files: Sequence[YamlDoc], compare: Sequence[YamlDoc] = (), *, svg_path: str | None = None,
         force: bool = False, with_checks: bool = False) -> PlotResult:
    """Draw the robot ``files`` describe (and ``compare``, overlaid), check them when asked.

    The SVG is written to ``svg_path`` when given.  Without ``with_checks`` exactly one robot
    may come from ``files`` (a type file, then name files); checks take any number.
    """
    from p2cfg.errors import SettingError
    from p2cfg.params.plotsvg import render_svg

    first, second = robots_of(files), robots_of(compare)
    drawing = svg_path is not None or not with_checks
    if len(second) > 1 or (drawing and len(first) > 1):
        many, what = (second, "--compare FILE...") if len(second) > 1 else (first, "FILE...")
        raise SettingError(f"{what} describe {len(many)} robots (each robot-type file starts one); "
                           "a drawing shows one robot in each: a type file, then name files",
                           hint="use --compare FILE to overlay a second robot; --check takes many FILEs")
    robots = first + second
    geos, notes = [], []
    for docs in robots:
        data, more = effective(docs)
        geo = geometry(docs, data)
        geos.append(geo)
        notes += more + ([] if with_checks else geo.notes)  # --check reports them as findings
    findings = [f for g in geos for f in check(g)] if with_checks else []
    result = PlotResult(geos, findings, render_svg(geos) if drawing else "", notes=notes)
    if svg_path is not None:
        write_output(svg_path, result.svg, force=force)
        result.written = svg_path
    return result


def write_output(path: str, text: str, *, force: bool) -> None:
    """Write ``text`` with :func:`p2cfg.fileio.write_text`: atomic, locked; a non-regular
    file or a link is refused, a read-only one unless ``force``, and what the write guard
    refuses (an SVG replaces only an SVG).  ``-`` is standard output."""
    import sys

    from p2cfg.fileio import write_text
    from p2cfg.kinds import SVG

    if path == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
        return
    write_text(path, text, kind=SVG, force=force)
