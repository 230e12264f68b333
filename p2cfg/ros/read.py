"""Reading hand-written robot descriptions: URDF, xacro and Nav2/costmap YAML.

:func:`read_description` reads one file into a :class:`Document`:

* **URDF** is parsed with the standard library's expat (``xml.parsers.expat``, the
  parser under ``xml.etree``) into a small tree that keeps every element's line.  A
  document type declaration (``<!DOCTYPE``), and so any entity declaration, is refused
  before anything is expanded; files over :data:`MAX_XML_BYTES` and documents of more than
  :data:`MAX_ELEMENTS` elements are refused too.  The kinematic tree is checked (unique
  link and joint names, joints naming existing links, one parent per link, one root, no
  cycle) and every link's pose in ``base_link`` is computed by chaining the joints'
  ``<origin xyz rpy>`` (URDF's fixed-axis roll, pitch, yaw: ``R = Rz(y) Ry(p) Rx(r)``),
  with every joint at its zero position.
* **xacro** is expanded with the ``xacro`` package when it is installed (the text, and
  every file it includes, refused as above first); the expanded URDF is read as above,
  and each frame's line is the line of the xacro file that names its joint, when one does.
* **YAML** (Nav2 costmap parameters, ros2_control's diff drive controller): every
  ``footprint`` (a string ``"[[x, y], ...]"`` or a list of pairs), ``robot_radius`` and
  ``wheel_separation`` at any depth, whatever namespaces they are nested in.

Every problem with a file is a :class:`DescriptionError` (a :class:`ParamFileError`, with
the file and line).
"""

from __future__ import annotations

import contextlib
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

from p2cfg.errors import EXIT_USAGE, ParamFileError
from p2cfg.params.plot import Where

#: URDF and xacro files larger than this are refused before they are parsed
MAX_XML_BYTES = 8 * 1024 * 1024
#: the most elements one document may have (a robot needs a few hundred)
MAX_ELEMENTS = 200_000
#: the largest joint origin coordinate accepted (m, rad): chained sums stay finite
MAX_COORDINATE = 1e4
#: the frame every pose is expressed in (REP 105)
BASE = "base_link"
#: the elements whose text is read (a Gazebo drive plugin's wheel separation)
TEXT_TAGS = frozenset({"wheelSeparation", "wheel_separation"})
JOINT_TYPES = ("revolute", "continuous", "prismatic", "fixed", "floating", "planar")

Vec = tuple[float, float, float]
Mat = tuple[Vec, Vec, Vec]


class DescriptionError(ParamFileError):
    """A robot description (URDF, xacro, YAML) that cannot be read or makes no robot (exit 2,
    as ``ros check`` documents: 1 is kept for a mismatch)."""

    exit_code = EXIT_USAGE


class XacroMissing(DescriptionError):
    """A xacro file was given but the ``xacro`` package is not installed."""


# -- rotations ---------------------------------------------------------------------------

IDENTITY: Mat = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def rot_rpy(roll: float, pitch: float, yaw: float) -> Mat:
    """URDF's rotation of ``rpy``: about fixed x by roll, then y by pitch, then z by yaw."""
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def rpy_of(r: Mat) -> Vec:
    """The ``rpy`` of a rotation (pitch in -pi/2..pi/2; at gimbal lock roll is 0)."""
    pitch = math.asin(max(-1.0, min(1.0, -r[2][0])))
    if abs(r[2][0]) > 1 - 1e-12:
        return 0.0, pitch, math.atan2(-r[0][1], r[1][1])
    return math.atan2(r[2][1], r[2][2]), pitch, math.atan2(r[1][0], r[0][0])


def matmul(a: Mat, b: Mat) -> Mat:
    return tuple(tuple(sum(a[i][k] * b[k][j] for k in range(3)) for j in range(3))
                 for i in range(3))  # type: ignore[return-value]


def transpose(a: Mat) -> Mat:
    return tuple(tuple(a[j][i] for j in range(3)) for i in range(3))  # type: ignore[return-value]


def apply(a: Mat, v: Vec) -> Vec:
    return tuple(sum(a[i][k] * v[k] for k in range(3)) for i in range(3))  # type: ignore[return-value]


def angle_between(a: Mat, b: Mat) -> float:
    """The angle (radians, 0..pi) of the rotation that takes ``a`` to ``b``."""
    r = matmul(transpose(a), b)
    # atan2 of the axis part's norm (2 sin) and the trace's (2 cos): exact near 0 and pi,
    # where acos of the trace alone turns rounding (1e-16) into 1e-8 rad
    sin2 = math.hypot(r[2][1] - r[1][2], r[0][2] - r[2][0], r[1][0] - r[0][1])
    return math.atan2(sin2, r[0][0] + r[1][1] + r[2][2] - 1)


# -- the XML tree ------------------------------------------------------------------------


@dataclass
class Node:
    """One XML element: tag, attributes, children, and the 1-based line it starts on."""

    tag: str
    attrib: dict[str, str]
    line: int
    children: list[Node] = field(default_factory=list)
    text: str = ""

    def find(self, tag: str) -> Node | None:
        return next((c for c in self.children if c.tag == tag), None)

    def findall(self, tag: str) -> list[Node]:
        return [c for c in self.children if c.tag == tag]

    def iter(self) -> Iterator[Node]:
        stack = [self]
        while stack:
            node = stack.pop()
            yield node
            stack.extend(reversed(node.children))


class _Refused(Exception):
    def __init__(self, message: str, hint: str = "") -> None:
        super().__init__(message)
        self.hint = hint


def parse_xml(text: str | bytes, source: str) -> Node:
    """The element tree of ``text``; refuses DTDs (so entities), oversized and malformed XML."""
    from xml.parsers import expat

    size = len(text.encode("utf-8", "replace") if isinstance(text, str) else text)
    if size > MAX_XML_BYTES:
        raise DescriptionError(f"file is too large ({size} bytes; the limit is {MAX_XML_BYTES})",
                               path=source)
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    stack: list[Node] = []
    roots: list[Node] = []
    count = [0]

    def doctype(*_: Any) -> None:
        raise _Refused("a document type declaration (<!DOCTYPE ...>) is not accepted",
                       "a URDF needs no DTD; entity declarations are refused so that nothing "
                       "is expanded (no 'billion laughs', no external entities)")

    def start(tag: str, attrib: dict[str, str]) -> None:
        count[0] += 1
        if count[0] > MAX_ELEMENTS:
            raise _Refused(f"more than {MAX_ELEMENTS} elements: not a robot description")
        node = Node(tag, attrib, parser.CurrentLineNumber)
        (stack[-1].children if stack else roots).append(node)
        stack.append(node)

    def end(_tag: str) -> None:
        stack.pop()

    def chars(data: str) -> None:  # kept only where a number is read, and short
        if stack and stack[-1].tag in TEXT_TAGS and len(stack[-1].text) < 100:
            stack[-1].text += data

    parser.StartDoctypeDeclHandler = doctype
    parser.EntityDeclHandler = doctype
    parser.ExternalEntityRefHandler = lambda *_: 0
    parser.StartElementHandler = start
    parser.EndElementHandler = end
    parser.CharacterDataHandler = chars
    try:
        parser.Parse(text, True)
    except _Refused as exc:
        raise DescriptionError(str(exc), path=source, line=parser.CurrentLineNumber,
                               hint=exc.hint) from None
    except expat.ExpatError as exc:
        raise DescriptionError(f"not well-formed XML: {expat.ErrorString(exc.code)}", path=source,
                               line=exc.lineno, column=exc.offset + 1) from None
    return roots[0]


# -- the description ---------------------------------------------------------------------


@dataclass(frozen=True)
class Pose:
    """A link's pose in ``base_link`` (metres, radians) and where the description sets it."""

    name: str
    xyz: Vec
    rot: Mat
    where: Where

    @property
    def rpy(self) -> Vec:
        return rpy_of(self.rot)


@dataclass(frozen=True)
class Joint:
    name: str
    kind: str
    parent: str
    child: str
    xyz: Vec
    rpy: Vec
    where: Where


@dataclass(frozen=True)
class Setting:
    """A number or footprint a YAML file or a drive plugin gives, with its key path."""

    key: str
    value: Any
    where: Where


@dataclass
class Document:
    """What one description file says: frames (URDF, xacro), footprints and radii (YAML)."""

    source: str
    kind: str
    frames: dict[str, Pose] = field(default_factory=dict)
    joints: list[Joint] = field(default_factory=list)
    footprints: list[Setting] = field(default_factory=list)
    radii: list[Setting] = field(default_factory=list)
    separations: list[Setting] = field(default_factory=list)


def _floats(text: str | None, source: str, line: int, what: str) -> Vec:
    if text is None:
        return 0.0, 0.0, 0.0
    parts = text.split()
    try:
        values = [float(p) for p in parts]
    except ValueError:
        values = []
    if len(values) != 3 or not all(math.isfinite(v) for v in values):
        raise DescriptionError(f"{what}={text[:60]!r} is not three finite numbers", path=source,
                               line=line)
    if any(abs(v) > MAX_COORDINATE for v in values):
        raise DescriptionError(f"{what}={text[:60]!r} is beyond {MAX_COORDINATE:g} (metres or "
                               "radians): no robot is that large", path=source, line=line)
    return values[0], values[1], values[2]


def _named(nodes: list[Node], what: str, source: str) -> dict[str, Node]:
    out: dict[str, Node] = {}
    for node in nodes:
        name = node.attrib.get("name")
        if not name:
            raise DescriptionError(f"a <{what}> without a name", path=source, line=node.line)
        if name in out:
            raise DescriptionError(f"two <{what}>s named {name!r} (lines {out[name].line} and "
                                   f"{node.line})", path=source, line=node.line)
        out[name] = node
    return out


def _joint(node: Node, name: str, links: dict[str, Node], source: str) -> Joint:
    kind = node.attrib.get("type", "")
    if kind not in JOINT_TYPES:
        raise DescriptionError(f"joint {name!r} has type {kind!r}; URDF's types are "
                               f"{', '.join(JOINT_TYPES)}", path=source, line=node.line)
    ends = []
    for end in ("parent", "child"):
        elem = node.find(end)
        link = elem.attrib.get("link") if elem is not None else None
        if not link:
            raise DescriptionError(f"joint {name!r} has no <{end} link=...>", path=source,
                                   line=node.line)
        if link not in links:
            raise DescriptionError(f"joint {name!r}: its {end} link {link!r} does not exist",
                                   path=source, line=elem.line if elem is not None else node.line,
                                   hint="a broken tree: every joint's parent and child must be "
                                        "<link>s of the file")
        ends.append(link)
    origin = node.find("origin")
    line = origin.line if origin is not None else node.line
    attrib = origin.attrib if origin is not None else {}
    return Joint(name, kind, ends[0], ends[1], _floats(attrib.get("xyz"), source, line, "xyz"),
                 _floats(attrib.get("rpy"), source, line, "rpy"), Where(source, node.line))


def urdf_tree(root: Node, source: str) -> tuple[dict[str, Node], list[Joint]]:
    """The links and joints of a ``<robot>``, refusing a broken tree."""
    if root.tag != "robot":
        raise DescriptionError(f"the root element is <{root.tag}>, not <robot>: not a URDF",
                               path=source, line=root.line)
    links = _named(root.findall("link"), "link", source)
    if not links:
        raise DescriptionError("the <robot> has no <link>", path=source, line=root.line)
    joints = [_joint(n, name, links, source)
              for name, n in _named(root.findall("joint"), "joint", source).items()]
    parent_of: dict[str, Joint] = {}
    for joint in joints:
        other = parent_of.get(joint.child)
        if other is not None:
            raise DescriptionError(f"link {joint.child!r} is the child of two joints ({other.name!r} "
                                   f"and {joint.name!r})", path=source, line=joint.where.line,
                                   hint="a URDF is a tree: each link has at most one parent joint")
        if joint.child == joint.parent:
            raise DescriptionError(f"joint {joint.name!r} joins link {joint.child!r} to itself",
                                   path=source, line=joint.where.line)
        parent_of[joint.child] = joint
    roots = [name for name in links if name not in parent_of]
    if len(roots) != 1:
        what = (f"{len(roots)} root links ({', '.join(roots[:5])})" if roots
                else "no root link (the joints make a cycle)")
        raise DescriptionError(f"the links do not make one tree: {what}", path=source,
                               line=root.line, hint="every link but one must be the child of a joint")
    return links, joints


def frames_in_base(links: dict[str, Node], joints: list[Joint], source: str) -> dict[str, Pose]:
    """Every link's pose in ``base_link``, by chaining joint origins from the root."""
    children: dict[str, list[Joint]] = {}
    for joint in joints:
        children.setdefault(joint.parent, []).append(joint)
    has_parent = {j.child for j in joints}
    root = next(name for name in links if name not in has_parent)
    pose: dict[str, tuple[Mat, Vec, Where]] = {
        root: (IDENTITY, (0.0, 0.0, 0.0), Where(source, links[root].line))}
    todo = [root]
    while todo:
        parent = todo.pop()
        rot, pos, _ = pose[parent]
        for joint in children.get(parent, ()):
            local = rot_rpy(*joint.rpy)
            moved = apply(rot, joint.xyz)
            pose[joint.child] = (matmul(rot, local),
                                 (pos[0] + moved[0], pos[1] + moved[1], pos[2] + moved[2]),
                                 joint.where)
            todo.append(joint.child)
    if len(pose) != len(links):  # pragma: no cover - urdf_tree refuses cycles and forests
        raise DescriptionError("the joints make a cycle", path=source)
    if BASE not in pose:
        raise DescriptionError(f"no link named {BASE!r}; the links are {', '.join(sorted(pose)[:8])}",
                               path=source, line=links[root].line, hint="REP 105 names the robot's frame base_link; the "
                                                 "check compares every pose in it")
    base_rot, base_pos, _ = pose[BASE]
    back = transpose(base_rot)
    out = {}
    for name, (rot, pos, where) in pose.items():
        rel = apply(back, (pos[0] - base_pos[0], pos[1] - base_pos[1], pos[2] - base_pos[2]))
        out[name] = Pose(name, rel, matmul(back, rot), where)
    return out


def read_urdf_text(text: str | bytes, source: str, *, kind: str = "urdf") -> Document:
    root = parse_xml(text, source)
    links, joints = urdf_tree(root, source)
    desc = Document(source, kind, frames_in_base(links, joints, source), joints)
    for node in root.iter():
        if node.tag in TEXT_TAGS:  # a Gazebo drive plugin's value
            desc.separations.append(Setting(node.tag, _number_text(node, source), Where(source, node.line)))
    return desc


def _number_text(node: Node, source: str) -> float:
    try:
        value = float(node.text.strip())
    except ValueError:
        value = math.nan
    if not math.isfinite(value):
        raise DescriptionError(f"<{node.tag}> {node.text.strip()[:40]!r} is not a number",
                               path=source, line=node.line)
    return value


# -- xacro -----------------------------------------------------------------------------------


def _read_file(path: str, limit: int = MAX_XML_BYTES) -> bytes:
    from p2cfg.params.io import read_bounded

    try:
        return read_bounded(path, limit=limit)
    except DescriptionError:
        raise
    except ParamFileError as exc:
        raise DescriptionError(exc.bare_message, path=path) from None


@contextlib.contextmanager
def _guarded_includes(xacro: Any) -> Iterator[None]:
    """While expanding, every file xacro includes is read and refused as a URDF would be."""
    original = xacro.parse

    def parse(inp: Any, filename: Any = None) -> Any:
        if inp is None and filename is not None:
            import os

            path = os.path.join(getattr(xacro, "root_dir", "") or "", str(filename))
            inp = _read_file(path).decode("utf-8", "replace")
            parse_xml(inp, path)
        return original(inp, filename)

    xacro.parse = parse
    try:
        yield
    finally:
        xacro.parse = original


def expand_xacro(path: str, args: dict[str, str] | None = None) -> str:
    """The URDF text a xacro file expands to (needs the ``xacro`` package), ``args`` its
    ``$(arg NAME)`` values.

    xacro evaluates ``${...}`` Python expressions, so a file can ask for any amount of memory
    or time (``${'a' * 10**10}``): it is expanded in a child process with at most
    :data:`XACRO_MEMORY` bytes and :data:`XACRO_SECONDS` seconds, and refused beyond them."""
    try:
        import xacro  # noqa: F401
    except ImportError:
        raise XacroMissing("xacro files are expanded with the 'xacro' package, which is not "
                           "installed", path=path,
                           hint="pip install 'p2cfg[ros]' (or xacro), or expand it yourself: "
                                "xacro FILE > robot.urdf, and check that") from None
    text = _read_file(path).decode("utf-8", "replace")
    parse_xml(text, path)
    return _expand_in_child(path, dict(args or {}))


#: the most memory (bytes) and CPU time (s) expanding one xacro file may take
XACRO_MEMORY = 1024 * 1024 * 1024
XACRO_SECONDS = 30


def _expand_in_child(path: str, args: dict[str, str]) -> str:
    import json
    import subprocess
    import sys

    def limits() -> None:  # pragma: no cover - runs in the child
        import resource

        resource.setrlimit(resource.RLIMIT_AS, (XACRO_MEMORY, XACRO_MEMORY))
        resource.setrlimit(resource.RLIMIT_CPU, (XACRO_SECONDS, XACRO_SECONDS + 1))

    code = "from p2cfg.ros.read import _xacro_child; _xacro_child()"
    refused = DescriptionError(f"xacro could not expand it within {XACRO_SECONDS} s and "
                               f"{XACRO_MEMORY // 2**20} MiB", path=path,
                               hint="a ${...} expression that never ends or builds a huge value")
    try:
        done = subprocess.run([sys.executable, "-c", code], input=json.dumps([path, args]),
                              capture_output=True, text=True, timeout=XACRO_SECONDS,
                              preexec_fn=limits if sys.platform != "win32" else None)
    except subprocess.TimeoutExpired:
        raise refused from None
    try:
        reply = json.loads(done.stdout)
    except ValueError:
        raise refused from None
    if "error" in reply:
        raise DescriptionError(**reply["error"])
    return str(reply["text"])


def _xacro_child() -> None:  # pragma: no cover - runs in the child process
    """Expand the xacro file named on stdin; print ``{"text": ...}`` or ``{"error": ...}``."""
    import json
    import sys

    path, args = json.loads(sys.stdin.read())
    try:
        reply: dict[str, Any] = {"text": _expand_here(path, args)}
    except DescriptionError as exc:
        reply = {"error": {"message": exc.bare_message, "path": exc.path, "line": exc.line,
                           "column": exc.column, "hint": exc.hint}}
    except MemoryError:
        reply = {}
    sys.stdout.write(json.dumps(reply))


def _expand_here(path: str, args: dict[str, str]) -> str:
    import xacro

    text = _read_file(path).decode("utf-8", "replace")
    try:
        with _guarded_includes(xacro):
            xacro.init_stacks(path)
            doc = xacro.parse(text)
            xacro.process_doc(doc, mappings=args)
            return str(doc.toxml())
    except (DescriptionError, MemoryError):
        raise
    except Exception as exc:  # xacro raises many kinds; each is a reason the file does not expand
        message = str(exc) or type(exc).__name__
        if _caused_by(exc, MemoryError):
            message = f"it needs more than {XACRO_MEMORY // 2**20} MiB: {message.strip()}"
        raise DescriptionError(f"xacro could not expand it: {message[:300]}", path=path,
                               hint=_xacro_hint(message)) from None


def _caused_by(exc: BaseException, kind: type[BaseException]) -> bool:
    seen: BaseException | None = exc
    for _ in range(20):
        if seen is None:
            return False
        if isinstance(seen, kind) or isinstance(getattr(seen, "exc", None), kind):
            return True
        seen = seen.__cause__ or seen.__context__
    return False


def _xacro_hint(message: str) -> str:
    if any(w in message for w in ("substitution args not supported", "ament_index", "rospkg", "$(find")):
        return ("$(find PKG) needs a ROS package index: run it where ROS is sourced, or expand "
                "it there (xacro FILE > robot.urdf) and check the URDF")
    if "Undefined substitution argument" in message:
        return "$(arg NAME) needs a value: give --xacro-arg NAME:=VALUE"
    return ""


def _source_lines(text: str, desc: Document) -> None:
    """Point each joint, frame and drive plugin value at the xacro line that names it (the
    expanded text's lines are not the file's); 0 (the file) when a macro builds the name."""
    import dataclasses

    lines = text.splitlines()

    def line_of(needle: str, attr: bool = True) -> int:
        return next((n for n, t in enumerate(lines, 1)
                     if needle in t and (not attr or "name=" in t)), 0)

    desc.joints = [dataclasses.replace(j, where=Where(desc.source, line_of(f'"{j.name}"')))
                   for j in desc.joints]
    joint_of = {j.child: j for j in desc.joints}
    for name, frame in list(desc.frames.items()):
        joint = joint_of.get(name)
        where = joint.where if joint else Where(desc.source, line_of(f'"{name}"'))
        desc.frames[name] = Pose(name, frame.xyz, frame.rot, where)
    desc.separations = [dataclasses.replace(v, where=Where(desc.source, line_of(f"<{v.key}", False)))
                        for v in desc.separations]


# -- YAML --------------------------------------------------------------------------------------

_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_PAIR = rf"\[\s*({_NUM})\s*,\s*({_NUM})\s*\]"
_FOOTPRINT = re.compile(rf"\A\s*\[\s*(?:{_PAIR}\s*(?:,\s*{_PAIR}\s*)*)?,?\s*\]\s*\Z")
YAML_KEYS = {"footprint": "footprints", "robot_radius": "radii", "wheel_separation": "separations"}


def footprint_points(value: Any) -> list[tuple[float, float]] | None:
    """The points of a footprint (a string ``"[[x, y], ...]"`` or a list of pairs); None if neither."""
    if isinstance(value, str):
        if not _FOOTPRINT.match(value):
            return None
        pairs = re.findall(_PAIR, value)
        return [(float(x), float(y)) for x, y in pairs]
    if isinstance(value, list):
        points = []
        for item in value:
            if (not isinstance(item, list) or len(item) != 2 or
                    not all(isinstance(v, (int, float)) and not isinstance(v, bool) and
                            math.isfinite(v) for v in item)):
                return None
            points.append((float(item[0]), float(item[1])))
        return points
    return None


def read_yaml_description(path: str) -> Document:
    from p2cfg.yamlio import load_yaml

    raw = _read_file(path, 4 * 1024 * 1024)
    if not raw.strip():
        raise DescriptionError("empty file: a Nav2 or ros2_control YAML mapping was expected "
                               "(footprint, robot_radius, wheel_separation)", path=path, line=1)
    doc = load_yaml(raw, path)
    if not isinstance(doc.data, dict):
        first = next((p for p in doc.problems if p.severity == "error"), None)
        raise DescriptionError(first.message if first else "not a YAML mapping", path=path,
                               line=first.line if first else None)
    desc = Document(path, "yaml")
    stack: list[tuple[tuple[Any, ...], Any]] = [((), doc.data)]
    while stack:
        at, data = stack.pop()
        items = data.items() if isinstance(data, dict) else ()
        for key, value in items:
            here = (*at, key)
            target = YAML_KEYS.get(key)
            if target is not None:
                where = Where(path, doc.position(here)[0])
                getattr(desc, target).append(Setting(".".join(map(str, here)), value, where))
            elif isinstance(value, dict):
                stack.append((here, value))
    for values in (desc.footprints, desc.radii, desc.separations):
        values.sort(key=lambda v: v.where.line)
    return desc


# -- any file ----------------------------------------------------------------------------------


def kind_of(path: str) -> str:
    """``urdf``, ``xacro`` or ``yaml``, by name (``.urdf``/``.xml``, ``.xacro``, ``.yaml``/``.yml``),
    else by content."""
    low = path.lower()
    if low.endswith(".xacro"):
        return "xacro"
    if low.endswith((".yaml", ".yml")):
        return "yaml"
    if low.endswith((".urdf", ".xml")):
        return "urdf"
    head = _read_file(path)[:4096].decode("utf-8", "replace")
    if "xmlns:xacro" in head:
        return "xacro"
    return "urdf" if head.lstrip().startswith("<") else "yaml"


def read_description(path: str, xacro_args: dict[str, str] | None = None) -> Document:
    """Read one description file (URDF, xacro or YAML, see :func:`kind_of`)."""
    kind = kind_of(path)
    if kind == "yaml":
        return read_yaml_description(path)
    if kind == "xacro":
        text = expand_xacro(path, xacro_args)
        desc = read_urdf_text(text, path, kind="xacro")
        _source_lines(_read_file(path).decode("utf-8", "replace"), desc)
        return desc
    raw = _read_file(path)
    if b"xmlns:xacro" in raw[:65536]:
        text = expand_xacro(path, xacro_args)
        desc = read_urdf_text(text, path, kind="xacro")
        _source_lines(raw.decode("utf-8", "replace"), desc)
        return desc
    return read_urdf_text(raw, path)
