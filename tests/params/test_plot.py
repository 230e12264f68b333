"""p2cfg params plot: the SVG drawing, --check hints, --compare, and writing the file."""

from __future__ import annotations

import json
import os
import stat
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from p2cfg.cli import cli
from p2cfg.params.plot import LASER_FOV, default_fov, plot
from p2cfg.params.plotsvg import nice_length
from p2cfg.yamlio import YamlDoc, read_yaml

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "params"
DATA = REPO / "tests" / "data" / "plot"
SVG = "{http://www.w3.org/2000/svg}"
TYPES = sorted(p.name for p in SHIPPED.glob("*.yaml"))

#: the README's picture and the command that makes it (run from the repository root)
DOCS_PICTURE = REPO / "docs" / "peoplebot-sh-lms1xx.svg"
DOCS_COMMAND = ["params", "plot", "params/peoplebot-sh-lms1xx.yaml", "--svg", "docs/peoplebot-sh-lms1xx.svg"]


def run(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def classed(root: ET.Element, name: str) -> list[ET.Element]:
    return [e for e in root.iter() if name in (e.get("class") or "").split()]


def title_of(element: ET.Element) -> str:
    found = element.find(f"{SVG}title")
    assert found is not None and found.text
    return found.text


def draw(*names: str, compare: tuple[str, ...] = ()) -> ET.Element:
    docs = [read_yaml(SHIPPED / n if (SHIPPED / n).exists() else DATA / n) for n in names]
    other = [read_yaml(SHIPPED / n) for n in compare]
    return ET.fromstring(plot(docs, other).svg.encode())


def test_all_types_are_counted():
    assert len(TYPES) == 48


@pytest.mark.parametrize("name", TYPES)
def test_every_shipped_type_plots(name):
    data = yaml.safe_load((SHIPPED / name).read_text())
    general = data["General settings"]
    root = draw(name)
    assert root.tag == f"{SVG}svg"
    units = data["Sonar parameters"].get("SonarUnit", [])
    sonars = classed(root, "sonar")
    assert len(sonars) == len(units)
    assert sorted(int(s.get("data-index")) for s in sonars) == sorted(u["index"] for u in units)
    (footprint,) = classed(root, "footprint")
    rect = footprint.find(f"{SVG}rect")
    assert rect is not None
    front = general["RobotLengthFront"] or general["RobotLength"] / 2
    rear = general["RobotLengthRear"] or general["RobotLength"] / 2
    assert float(rect.get("width")) == pytest.approx(general["RobotWidth"])
    assert float(rect.get("height")) == pytest.approx(front + rear)
    assert float(rect.get("y")) == pytest.approx(-front)  # the front is up
    assert len(classed(root, "ir")) == len(data["IR parameters"].get("IRUnit", []))
    bumpers = data["Accessories the robot has"]
    expected = (bumpers["NumFrontBumpers"] if bumpers["FrontBumpers"] else 0) + (
        bumpers["NumRearBumpers"] if bumpers["RearBumpers"] else 0)
    assert len(classed(root, "bumper")) == expected
    connected = [e for e in classed(root, "laser") if e.get("data-autoconnect") == "true"]
    if "-lms" in name:
        assert connected, "an -lms type has a connected laser"
    for element in classed(root, "sonar") + classed(root, "laser") + classed(root, "bumper"):
        assert title_of(element)


def test_sonar_drawn_where_the_file_says():
    root = draw("p3dx-sh.yaml")
    sonar = next(s for s in classed(root, "sonar") if s.get("data-index") == "0")
    assert title_of(sonar) == f"SonarUnit[0]: x=69 y=136 th=90 ({SHIPPED}/p3dx-sh.yaml:62)"
    line = sonar.find(f"{SVG}line")
    assert line is not None
    # robot frame -> drawing: X = -y, Y = -x; th=90 points left, so the beam goes to smaller X
    assert (float(line.get("x1")), float(line.get("y1"))) == (-136.0, -69.0)
    assert float(line.get("x2")) < -136.0 and float(line.get("y2")) == pytest.approx(-69.0)


def test_laser_field_of_view_and_title():
    root = draw("p3dx-sh-lms1xx.yaml")
    (laser,) = classed(root, "laser")
    assert "LaserType=lms1XX x=55 y=0 th=0 field of view -135..135 deg" in title_of(laser)
    assert default_fov("lms2xx", "100") == (-50.0, 50.0)
    assert default_fov("LMS5XX", "") == LASER_FOV["lms5xx"] == (-95.0, 95.0)


def test_layering_a_name_file_moves_what_it_sets():
    root = draw("good-type.yaml", "Rover.yaml")
    sonar = next(s for s in classed(root, "sonar") if s.get("data-index") == "1")
    assert title_of(sonar).startswith("SonarUnit[1]: x=100 y=-100 th=150 (")
    assert title_of(sonar).endswith("tests/data/plot/Rover.yaml:6)")


def test_compare_overlays_two_robots_in_two_colours():
    root = draw("p3dx-sh.yaml", compare=("p3at-sh.yaml",))
    robots = classed(root, "robot")
    assert [r.get("data-robot") for r in robots] == ["A", "B"]
    colours = {r.find(f"{SVG}g/{SVG}rect").get("stroke") for r in robots}  # type: ignore[union-attr]
    assert len(colours) == 2
    widths = [float(classed(r, "footprint")[0].get("data-width")) for r in robots]
    assert widths == [425.0, 505.0]
    assert len(classed(root, "sonar")) == 32


def test_hostile_strings_are_escaped(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text('kind: robot-type\nGeneral settings:\n  Class: "<script>&\\"\'</script>"\n'
                   '  Subclass: "x\\u0007y\\x1b[31m"\nLaser parameters:\n  LaserType: "<b>"\n'
                   "  LaserAutoConnect: true\n")
    svg = plot([read_yaml(bad)]).svg
    root = ET.fromstring(svg.encode())  # parses: everything is escaped
    assert "<script>" not in svg and "\x1b" not in svg and "\x07" not in svg
    assert "&lt;script&gt;&amp;&quot;&#39;&lt;/script&gt;" in svg
    assert title_of(classed(root, "laser")[0]).startswith("Laser parameters: LaserType=<b> ")


def test_values_that_are_not_numbers_are_noted_not_fatal(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("kind: robot-type\nGeneral settings:\n  RobotWidth: wide\n  RobotRadius: .inf\n"
                   "Sonar parameters:\n  SonarNum: 1\n  SonarUnit:\n    - {index: 0, x: a, \"y\": 0, th: 0}\n"
                   "Laser parameters:\n  LaserType: lms2xx\n  LaserStartDegrees: left\n")
    result = plot([read_yaml(bad)])
    assert result.notes == [
        f"{bad}:3: General settings.RobotWidth: 'wide' is not a number; drawn as 400",
        f"{bad}:4: General settings.RobotRadius: inf mm is not a finite number; drawn as 250",
        f"{bad}:8: Sonar parameters.SonarUnit[0]: not drawn: x/y/th must be finite numbers "
        "(x and y within 100000 mm)",
        f"{bad}:11: Laser parameters.LaserStartDegrees: 'left' is not a number of degrees; "
        "the driver's default is drawn",
    ]
    root = ET.fromstring(result.svg.encode())
    assert classed(root, "sonar") == []


_VALUES = st.one_of(st.integers(-10**12, 10**12), st.floats(allow_nan=True, allow_infinity=True),
                    st.text(max_size=12), st.booleans(), st.none())
_UNIT = st.fixed_dictionaries({"index": st.integers(-3, 40), "x": _VALUES, "y": _VALUES, "th": _VALUES})
_FILES = st.fixed_dictionaries({
    "kind": st.just("robot-type"),
    "General settings": st.dictionaries(
        st.sampled_from(["Class", "Subclass", "RobotWidth", "RobotLength", "RobotLengthFront",
                         "RobotLengthRear", "RobotRadius"]), _VALUES),
    "Sonar parameters": st.fixed_dictionaries({"SonarNum": _VALUES, "SonarUnit": st.lists(_UNIT, max_size=6)}),
    "Accessories the robot has": st.dictionaries(
        st.sampled_from(["FrontBumpers", "NumFrontBumpers", "RearBumpers", "NumRearBumpers"]), _VALUES),
    "Laser 2 parameters": st.dictionaries(
        st.sampled_from(["LaserAutoConnect", "LaserType", "LaserX", "LaserY", "LaserTh", "LaserFlipped",
                         "LaserStartDegrees", "LaserEndDegrees", "LaserDegreesChoice"]), _VALUES),
})


@settings(max_examples=150, deadline=None)
@given(_FILES)
def test_any_file_content_draws_and_checks_without_crashing(data):
    docs = [YamlDoc(source="<generated>", text="", data=data)]
    root = ET.fromstring(plot(docs).svg.encode())
    assert root.tag == f"{SVG}svg"
    assert all(isinstance(f.message, str) for f in plot(docs, with_checks=True).findings)
    box = [float(v) for v in root.get("viewBox", "").split()]
    assert len(box) == 4 and box[2] > 0 and box[3] > 0


def test_nice_scale_lengths():
    assert [nice_length(s) for s in (600, 1000, 2400, 5000, 3)] == [100, 200, 500, 1000, 1]


# -- --check ------------------------------------------------------------------------------


def test_check_reports_each_oddity_with_file_and_line(monkeypatch):
    monkeypatch.chdir(REPO)
    r = run("params", "plot", "--check", "tests/data/plot/odd-type.yaml")
    assert r.exit_code == 0
    f = "tests/data/plot/odd-type.yaml"
    assert r.stdout.splitlines() == [
        f"{f}:12: warning: SonarNum is 5 but there are 4 SonarUnit entries; no entry for 4 "
        "(ARIA puts those at 0,0 heading 0)",
        f"{f}:15: warning: SonarUnit[1] at x=150 y=-100 is inside the footprint and faces inward (th=90); "
        "check the sign of th, x or y",
        f"{f}:17: warning: SonarUnit[3] has the same position and heading as SonarUnit[2] (x=190 y=0 th=360)",
        f"{f}:21: warning: Laser parameters: the laser at x=400 y=0 is 200 mm outside the footprint, "
        "more than its own size (105 mm); check LaserX/LaserY and RobotLength/RobotWidth",
    ]


def test_check_clean_file_and_name_file_layered(monkeypatch):
    monkeypatch.chdir(REPO)
    r = run("params", "plot", "--check", "tests/data/plot/good-type.yaml")
    assert (r.exit_code, r.stdout) == (0, "no geometric oddities found\n")
    r = run("params", "plot", "--check", "tests/data/plot/good-type.yaml", "tests/data/plot/Rover.yaml")
    assert r.exit_code == 0
    assert r.stdout == ("tests/data/plot/Rover.yaml:6: warning: SonarUnit[1] at x=100 y=-100 is inside the "
                        "footprint and faces inward (th=150); check the sign of th, x or y\n")


def test_check_json_and_many_type_files(monkeypatch):
    monkeypatch.chdir(REPO)
    r = run("params", "plot", "--check", "-o", "json", "params/powerbot.yaml", "params/p3dx-sh.yaml",
            "tests/data/plot/good-type.yaml")
    assert r.exit_code == 0
    doc = json.loads(r.stdout)
    assert doc["ok"] is True and doc["svg"] is None and doc["written"] is None
    assert [rb["subclass"] for rb in doc["robots"]] == ["powerbot", "p3dx-sh", "good-type"]
    first = doc["warnings"][0]
    assert first == {"file": "params/powerbot.yaml", "line": 60, "code": "sonarunit-count",
                     "message": "SonarNum is 32 but there are 31 SonarUnit entries; no entry for 31 "
                                "(ARIA puts those at 0,0 heading 0)"}
    assert {w["file"] for w in doc["warnings"]} == {"params/powerbot.yaml"}


def test_check_shipped_types_only_flags_known_oddities():
    """The shipped files' only hints: PowerBot's placeholder sonars (0,0,-180) and its SonarNum."""
    codes = set()
    for name in TYPES:
        result = plot([read_yaml(SHIPPED / name)], with_checks=True)
        for finding in result.findings:
            codes.add(finding.code)
            assert name.startswith("powerbot"), str(finding)
    assert codes == {"sonar-duplicate", "sonarunit-count"}


# -- the command: output, writing, refusals -------------------------------------------------


def test_svg_to_stdout_and_json(monkeypatch):
    monkeypatch.chdir(REPO)
    r = run("params", "plot", "params/p3dx-sh.yaml")
    assert r.exit_code == 0 and r.stdout.startswith('<?xml version="1.0" encoding="UTF-8"?>\n<svg ')
    ET.fromstring(r.stdout.encode())
    r = run("params", "plot", "params/p3dx-sh.yaml", "-o", "json")
    doc = json.loads(r.stdout)
    assert doc["robots"][0]["sonars"] == 16 and doc["svg"].startswith("<?xml")


def test_writes_the_file_atomically(tmp_path):
    out = tmp_path / "robot.svg"
    out.write_text("<svg>\n<!-- drawn by p2cfg params plot -->old</svg>")  # p2cfg's drawing
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out))
    assert r.exit_code == 0 and r.stdout == ""
    assert out.read_text().startswith("<?xml") and os.listdir(tmp_path) == ["robot.svg"]


@pytest.mark.parametrize("name", ["robot.svg", "robot.png", "robot.drawing"])
def test_a_second_run_replaces_its_own_drawing_under_any_name(tmp_path, name):
    # --svg x.png ran once, then refused: p2cfg's own drawing was not recognised as its own
    out = tmp_path / name
    for _ in range(2):
        r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out))
        assert (r.exit_code, r.stdout) == (0, ""), r.stderr
        assert r.stderr.endswith(f"wrote {out}\n")
    r = run("params", "plot", str(SHIPPED / "p3at-sh.yaml"), "--svg", str(out))
    assert r.exit_code == 0 and "p3at-sh" in out.read_text() and os.listdir(tmp_path) == [name]


PNG = b"\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR"


FORGED = [  # another program's SVG with the mark text where p2cfg never writes it (attackpolish #1)
    b'<svg xmlns="http://www.w3.org/2000/svg" data-note="a><!-- drawn by p2cfg params plot -->">'
    b'<rect width="9"/></svg>',  # inside an attribute of <svg> (a '>' in a quoted value)
    b'<svg xmlns="http://www.w3.org/2000/svg"/>\n<!-- drawn by p2cfg params plot -->\n',  # after it
    b'<svg-notes><!-- drawn by p2cfg params plot --></svg-notes>',  # not even an SVG
]


@pytest.mark.parametrize("old", [PNG, b"<svg xmlns='http://www.w3.org/2000/svg'/>", *FORGED])
def test_another_program_s_file_under_another_name_is_kept(tmp_path, old):
    # a picture, or an SVG p2cfg did not draw (no mark), under a name that says no drawing
    out = tmp_path / "robot.png"
    out.write_bytes(old)
    for force in ([], ["--force"]):
        r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out), *force)
        assert r.exit_code == 2 and r.stderr.endswith(
            f"p2cfg: error: {out}: is a file p2cfg did not write; p2cfg never replaces it with an "
            "SVG drawing, not even with --force\n  hint: give another file name\n")
        assert out.read_bytes() == old


INKSCAPE = (b'<?xml version="1.0"?>\n<!-- Created with Inkscape -->\n<svg xmlns="http://www.w3.org/2000/svg">'
            b'<defs/>\n<!-- drawn by p2cfg params plot -->\n<path d="M0 0h9"/></svg>\n')


@pytest.mark.parametrize("old", [b"<svg xmlns='http://www.w3.org/2000/svg'><path d='M0 0h9'/></svg>",
                                 INKSCAPE, *FORGED[:2]])
def test_another_program_s_svg_under_an_svg_name_needs_force(tmp_path, old):
    # attackpolish #5: any SVG under *.svg was replaced without a word (a logo, a drawing
    # edited in Inkscape, which moves p2cfg's mark); as the ros kinds do for *.urdf, a file
    # without p2cfg's mark under its name is someone's own: only --force replaces it
    out = tmp_path / "robot.svg"
    out.write_bytes(old)
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out))
    assert r.exit_code == 2 and r.stderr.endswith(
        f"p2cfg: error: {out}: is a file p2cfg did not write, not an SVG drawing; not replacing "
        "it\n  hint: give another file name, or --force to replace it\n")
    assert out.read_bytes() == old
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out), "--force")
    assert r.exit_code == 0 and out.read_text().startswith("<?xml")


def test_another_program_s_file_under_an_svg_name_needs_force(tmp_path):
    out = tmp_path / "robot.svg"
    out.write_bytes(PNG)
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out))
    assert r.exit_code == 2 and r.stderr.endswith(
        f"p2cfg: error: {out}: is a file p2cfg did not write, not an SVG drawing; not replacing "
        "it\n  hint: give another file name, or --force to replace it\n")
    assert out.read_bytes() == PNG
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out), "--force")
    assert r.exit_code == 0 and out.read_text().startswith("<?xml")


def test_refuses_read_only_unless_forced(tmp_path):
    out = tmp_path / "robot.svg"
    out.write_text("keep me")
    out.chmod(0o444)
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out))
    assert r.exit_code == 2 and "is read-only: you may not write it" in r.stderr and "--force" in r.stderr
    assert out.read_text() == "keep me"
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(out), "--force")
    assert r.exit_code == 0 and out.read_text().startswith("<?xml")
    assert stat.S_IMODE(out.stat().st_mode) == 0o444


def test_refuses_a_fifo_and_fails_in_json(tmp_path):
    fifo = tmp_path / "pipe.svg"
    os.mkfifo(fifo)
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(fifo), "-o", "json")
    assert r.exit_code == 2
    doc = json.loads(r.stdout)
    assert doc["ok"] is False and "is a FIFO (named pipe), not a regular file" in doc["error"]["message"]
    assert doc["error"]["exit"] == 2
    assert stat.S_ISFIFO(fifo.stat().st_mode)


def test_refuses_a_symbolic_link(tmp_path):
    real = tmp_path / "real.svg"
    real.write_text("keep me")
    (tmp_path / "link.svg").symlink_to(real)
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--svg", str(tmp_path / "link.svg"))
    assert r.exit_code == 2 and "is a symbolic link" in r.stderr
    assert real.read_text() == "keep me"


def test_two_type_files_are_two_robots_not_one_drawing():
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), str(SHIPPED / "p3at-sh.yaml"))
    assert r.exit_code == 1
    assert ("FILE... describe 2 robots (each robot-type file starts one); a drawing shows one robot in "
            "each: a type file, then name files") in r.stderr
    assert "--compare" in r.stderr
    r = run("params", "plot", str(SHIPPED / "p3dx-sh.yaml"), "--check", "--compare", str(SHIPPED / "p3dx.yaml"),
            "--compare", str(SHIPPED / "p3at.yaml"))
    assert r.exit_code == 1 and "--compare FILE... describe 2 robots" in r.stderr


def test_unreadable_file_is_a_clear_error(tmp_path):
    r = run("params", "plot", str(tmp_path / "missing.yaml"))
    assert r.exit_code == 1 and "cannot read" in r.stderr and "Traceback" not in r.stderr


# -- the README's picture ---------------------------------------------------------------------


def test_docs_picture_is_current(monkeypatch, tmp_path):
    """docs/peoplebot-sh-lms1xx.svg is what the command the README shows makes today."""
    monkeypatch.chdir(REPO)
    assert "p2cfg " + " ".join(DOCS_COMMAND) in (REPO / "README.md").read_text()
    fresh = tmp_path / "fresh.svg"
    r = run(*DOCS_COMMAND[:-1], str(fresh))
    assert r.exit_code == 0
    assert DOCS_PICTURE.read_text() == fresh.read_text(), ("the README's picture is not what the command draws today: if the drawing changed "
        "on purpose and was looked at, regenerate it (p2cfg " + " ".join(DOCS_COMMAND) + "); "
        "otherwise the renderer has a bug: fix it")
