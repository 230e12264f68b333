"""SVG for :mod:`p2cfg.params.plot`: a pure renderer (geometry in, text out).

Drawing units are millimetres (``viewBox``), so a footprint drawn for a
``RobotWidth`` of 425 is a ``<rect>`` 425 wide.  Robot frame to drawing:
x (forward) is up, y (left) is left: ``X = -y``, ``Y = -x``.
"""

from __future__ import annotations

import math
import re
from collections.abc import Sequence

from p2cfg.params.geometry import BUMPER_ARC, Geometry, Infrared, Laser, Sonar, bumper_angles
from p2cfg.text import safe

#: the comment p2cfg writes first in ``<svg>``: the write guard knows its own drawing by it
#: under any name (p2cfg.kinds.svg), so a later run may replace it
MARK = "<!-- drawn by p2cfg params plot -->"

#: stroke colours of the first and the second robot (``--compare``)
COLOURS = ("#1f5fbf", "#d9480f")
WIDTH_PX = 720

_NOT_XML = re.compile("[\ud800-\udfff\ufffe\uffff]")


def esc(text: str) -> str:
    """Text (also from files: untrusted) safe inside an XML element or a quoted attribute."""
    text = _NOT_XML.sub("\ufffd", safe(text))
    return (text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
            .replace('"', "&quot;").replace("'", "&#39;"))


def _f(value: float) -> str:
    text = f"{value:.1f}"
    text = text[:-2] if text.endswith(".0") else text
    return "0" if text == "-0" else text


def _pt(x: float, y: float) -> tuple[float, float]:
    return -y, -x


def _xy(x: float, y: float) -> str:
    px, py = _pt(x, y)
    return f"{_f(px)},{_f(py)}"


def _polar(x: float, y: float, deg: float, r: float) -> tuple[float, float]:
    a = math.radians(deg)
    return x + r * math.cos(a), y + r * math.sin(a)


class _Scale:
    """Sizes that follow the robot's size, so a Seekur and an AmigoBot both read well."""

    def __init__(self, geos: Sequence[Geometry]) -> None:
        size = max(max(g.length, g.front + g.rear, g.width, 2 * g.radius, 1.0) for g in geos)
        self.size = size
        self.font = size / 32
        self.stroke = size / 300
        self.beam = size * 0.22
        self.fov = size * 0.4


# -- the things -------------------------------------------------------------------------


def el(tag: str, *children: str, **attrs: object) -> str:
    """One SVG element: ``class_`` is ``class``, ``stroke_width`` is ``stroke-width``; numbers are
    written short, strings escaped."""
    text = "".join(f' {k.rstrip("_").replace("_", "-")}="{_f(v) if isinstance(v, float) else esc(str(v))}"'
                   for k, v in attrs.items() if v is not None)
    return f"<{tag}{text}>{''.join(children)}</{tag}>" if children else f"<{tag}{text}/>"


def thing(cls: str, title: str, *children: str, **attrs: object) -> str:
    """A drawn thing: a group with its class, a ``<title>`` (shown on hover) and its shapes."""
    return el("g", el("title", esc(title)), *children, class_=cls, **attrs)


def _dashes(s: _Scale) -> str:
    return f"{_f(s.stroke * 6)},{_f(s.stroke * 4)}"


def _footprint(g: Geometry, colour: str, s: _Scale) -> str:
    title = (f"footprint: RobotWidth={_f(g.width)} RobotLength={_f(g.length)} (front {_f(g.front)}, "
             f"rear {_f(g.rear)}) RobotRadius={_f(g.radius)} mm")
    x0, y0 = _pt(g.front, g.width / 2)
    tip = (g.front, 0.0)
    arrow = f"{_xy(*tip)} {_xy(tip[0] - s.font, s.font * 0.6)} {_xy(tip[0] - s.font, -s.font * 0.6)}"
    return thing("footprint", title,
                 el("rect", x=x0, y=y0, width=g.width, height=g.front + g.rear, fill=colour,
                    fill_opacity="0.06", stroke=colour, stroke_width=s.stroke * 2),
                 el("circle", cx="0", cy="0", r=g.radius, fill="none", stroke=colour, stroke_width=s.stroke,
                    stroke_dasharray=_dashes(s)),
                 el("polygon", points=arrow, fill=colour),
                 el("circle", cx="0", cy="0", r=s.stroke * 3, fill=colour),
                 data_width=g.width, data_length=g.front + g.rear, data_radius=g.radius)


def _sonar(u: Sonar, colour: str, s: _Scale) -> str:
    px, py = _pt(u.x, u.y)
    ex, ey = _pt(*_polar(u.x, u.y, u.th, s.beam))
    lx, ly = _pt(*_polar(u.x, u.y, u.th, s.beam + s.font * 0.8))
    return thing("sonar", f"SonarUnit[{u.index}]: x={_f(u.x)} y={_f(u.y)} th={_f(u.th)} ({u.where})",
                 el("line", x1=px, y1=py, x2=ex, y2=ey, stroke=colour, stroke_width=s.stroke * 1.5),
                 el("circle", cx=px, cy=py, r=s.font * 0.35, fill=colour),
                 el("text", str(u.index), x=lx, y=ly, font_size=s.font * 0.8, text_anchor="middle",
                    dominant_baseline="middle", fill=colour),
                 data_index=u.index)


def _arc_path(x: float, y: float, start: float, end: float, r: float) -> str:
    span = end - start
    if span <= 0:
        span += 360.0
    if span >= 360.0:
        cx, cy = _pt(x, y)
        return (f"M{_f(cx - r)},{_f(cy)} a{_f(r)},{_f(r)} 0 1,0 {_f(2 * r)},0 "
                f"a{_f(r)},{_f(r)} 0 1,0 {_f(-2 * r)},0 Z")
    a, b = _polar(x, y, start, r), _polar(x, y, start + span, r)
    large = 1 if span > 180 else 0
    return f"M{_xy(x, y)} L{_xy(*a)} A{_f(r)},{_f(r)} 0 {large},0 {_xy(*b)} Z"


def _laser(laser: Laser, colour: str, s: _Scale) -> str:
    connect = "true" if laser.autoconnect else "false"
    title = (f"{laser.section}: LaserType={laser.laser_type or '(none)'} x={_f(laser.x)} y={_f(laser.y)} "
             f"th={_f(laser.th)} field of view {_f(laser.start)}..{_f(laser.end)} deg"
             f"{' (flipped)' if laser.flipped else ''}; LaserAutoConnect={connect} ({laser.where})")
    dash = None if laser.autoconnect else _dashes(s)
    half = laser.size / 2
    cx, cy = _pt(laser.x, laser.y)
    wedge = _arc_path(laser.x, laser.y, laser.th + laser.start, laser.th + laser.end, s.fov)
    return thing("laser", title,
                 el("path", d=wedge, fill=colour, fill_opacity="0.08", stroke=colour, stroke_width=s.stroke,
                    stroke_dasharray=dash),
                 el("rect", x=cx - half, y=cy - half, width=laser.size, height=laser.size,
                    transform=f"rotate({_f(-laser.th)} {_f(cx)} {_f(cy)})", fill=colour, fill_opacity="0.5",
                    stroke=colour, stroke_width=s.stroke, stroke_dasharray=dash),
                 data_section=laser.section, data_autoconnect=connect)


def _bumpers(g: Geometry, colour: str, s: _Scale) -> list[str]:
    out = []
    for which, count, offset in (("front", g.front_bumpers, 0.0), ("rear", g.rear_bumpers, 180.0)):
        step = BUMPER_ARC / count if count else 0.0
        for i, centre in enumerate(bumper_angles(count, rear=bool(offset))):
            a = _polar(0.0, 0.0, centre + step * 0.45, g.radius)
            b = _polar(0.0, 0.0, centre - step * 0.45, g.radius)
            title = (f"{which} bumper {i + 1} of {count} (Num{which.capitalize()}Bumpers={count}), "
                     f"at {_f(centre)} deg on RobotRadius {_f(g.radius)}")
            out.append(thing("bumper", title,
                             el("path", d=f"M{_xy(*a)} A{_f(g.radius)},{_f(g.radius)} 0 0,1 {_xy(*b)}",
                                fill="none", stroke=colour, stroke_width=s.stroke * 5, stroke_opacity="0.6"),
                             data_side=which, data_index=i))
    return out


def _ir(u: Infrared, colour: str, s: _Scale) -> str:
    px, py = _pt(u.x, u.y)
    d = s.font * 0.45
    title = (f"IRUnit[{u.index}]: x={_f(u.x)} y={_f(u.y)} irType={u.ir_type} "
             f"persistenceCycles={u.cycles} ({u.where})")
    diamond = f"{_f(px)},{_f(py - d)} {_f(px + d)},{_f(py)} {_f(px)},{_f(py + d)} {_f(px - d)},{_f(py)}"
    return thing("ir", title, el("polygon", points=diamond, fill="white", stroke=colour,
                                 stroke_width=s.stroke * 1.5), data_index=u.index)


def _robot(g: Geometry, letter: str, colour: str, s: _Scale) -> str:
    parts = [_footprint(g, colour, s)]
    parts += [_laser(laser, colour, s) for laser in g.lasers]
    parts += _bumpers(g, colour, s)
    parts += [_sonar(u, colour, s) for u in g.sonars]
    parts += [_ir(u, colour, s) for u in g.irs]
    return el("g", *parts, class_="robot", data_robot=letter)


# -- the page ---------------------------------------------------------------------------


def _bounds(geos: Sequence[Geometry], s: _Scale) -> tuple[float, float, float, float]:
    pts: list[tuple[float, float]] = []
    for g in geos:
        r = max(g.radius, 0.0)
        pts += [(g.front, g.width / 2), (-g.rear, -g.width / 2), (r, r), (-r, -r)]
        pts += [_polar(u.x, u.y, u.th, s.beam + s.font * 1.6) for u in g.sonars]
        pts += [(u.x, u.y) for u in g.sonars]
        pts += [(u.x, u.y) for u in g.irs]
        for laser in g.lasers:
            pts += [_polar(laser.x, laser.y, a, s.fov) for a in range(0, 360, 15)]
    xs = [_pt(x, y)[0] for x, y in pts]
    ys = [_pt(x, y)[1] for x, y in pts]
    return min(xs), min(ys), max(xs), max(ys)


def nice_length(span: float) -> float:
    """A round scale-bar length (1, 2 or 5 times a power of ten) near a quarter of ``span``."""
    target = max(span / 4, 1.0)
    power = 10 ** math.floor(math.log10(target))
    return max(m * power for m in (1, 2, 5) if m * power <= target)


def _scale_bar(x: float, y: float, s: _Scale, span: float) -> str:
    bar = nice_length(span)
    tick = s.font * 0.4
    return thing("scale", f"scale: {_f(bar)} mm",
                 el("path", d=f"M{_f(x)},{_f(y - tick)} v{_f(tick)} h{_f(bar)} v{_f(-tick)}", fill="none",
                    stroke="black", stroke_width=s.stroke * 1.5),
                 el("text", f"{_f(bar)} mm", x=x + bar + s.font * 0.5, y=y, font_size=s.font),
                 data_mm=bar)


def _label(g: Geometry) -> str:
    who = " ".join(part for part in (g.robot_class, g.subclass) if part) or "(no Class/Subclass)"
    return f"{who}: {', '.join(g.files)}"


def _title_line(text: str, x: float, y: float, font: float, room: float, colour: str) -> str:
    """A title line, its font made smaller when the text would not fit (about 0.6 em a character)."""
    size = min(font, room / max(len(text) * 0.6, 1.0))
    return el("text", esc(text), class_="title", x=x, y=y, font_size=size, fill=colour)


def render_svg(geos: Sequence[Geometry]) -> str:
    """One SVG document drawing one robot, or two overlaid (``--compare``) in two colours."""
    if not 1 <= len(geos) <= 2:
        raise ValueError("render_svg draws one or two robots")
    s = _Scale(geos)
    x0, y0, x1, y1 = _bounds(geos, s)
    pad = s.font * 1.5
    head = s.font * 1.6 * (len(geos) + 1)
    x0, x1 = x0 - pad, x1 + pad
    top, bottom = y0 - pad - head, y1 + pad + s.font * 2
    width, height = x1 - x0, bottom - top
    titles = [_label(g) for g in geos]
    lines = [_title_line(("AB"[n] + ": " if len(geos) > 1 else "") + t, x0 + pad,
                         top + s.font * 1.6 * (n + 1), s.font, width - 2 * pad, COLOURS[n])
             for n, t in enumerate(titles)]
    front = el("text", "front", x="0", y=y0 - pad / 2, font_size=s.font * 0.8, text_anchor="middle",
               fill="#555")
    body = "".join(_robot(g, "AB"[n], COLOURS[n], s) for n, g in enumerate(geos))
    return (
        '<?xml version="1.0" encoding="UTF-8"?>\n'
        f'<svg xmlns="http://www.w3.org/2000/svg" viewBox="{_f(x0)} {_f(top)} {_f(width)} {_f(height)}" '
        f'width="{WIDTH_PX}" height="{round(WIDTH_PX * height / width)}" '
        f'font-family="sans-serif">\n{MARK}\n<title>{esc(" vs ".join(titles))}</title>\n'
        f'<rect x="{_f(x0)}" y="{_f(top)}" width="{_f(width)}" height="{_f(height)}" fill="white"/>\n'
        + "\n".join(lines) + "\n" + front + "\n" + body + "\n"
        + _scale_bar(x0 + pad, bottom - s.font * 0.8, s, width) + "\n</svg>\n"
    )
