"""p2cfg ros urdf: every shipped type gives URDF that urdfdom accepts and yourdfpy reads back
with the parameter files' poses; xacro expands to the same robot."""

from __future__ import annotations

import math
import subprocess
import sys
import sysconfig
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import Any

import pytest
import yaml

import p2cfg.ros
from p2cfg.ros.generate import urdf_text

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "params"
TYPES = sorted(p.name for p in SHIPPED.glob("*.yaml"))
TOL = 1e-6


def check_urdf_binary() -> Path:
    """urdfdom's check_urdf from the cmeel-urdfdom wheel (a test dependency)."""
    candidates = [Path(sys.executable).parent / "check_urdf",
                  Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix" / "bin" / "check_urdf"]
    for c in candidates:
        if c.is_file():
            return c
    pytest.skip("check_urdf not installed (pip install cmeel-urdfdom: the test extra has it)")


def rotation(roll: float, pitch: float, yaw: float) -> list[list[float]]:
    """URDF's rpy: R = Rz(yaw) Ry(pitch) Rx(roll), worked out by hand."""
    cr, sr, cp, sp, cy, sy = (math.cos(roll), math.sin(roll), math.cos(pitch), math.sin(pitch),
                              math.cos(yaw), math.sin(yaw))
    return [[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
            [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
            [-sp, cp * sr, cp * cr]]


def plain_yaml(path: Path) -> Any:
    """The file read with PyYAML's safe loader (libyaml's where PyYAML has it: the pure-Python
    one was a third of this file's time)."""
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    return yaml.load(path.read_text(encoding="utf-8"), Loader=loader)  # noqa: S506 (a safe loader)


def expected_from_file(path: Path) -> dict[str, tuple[tuple[float, ...], tuple[float, ...]]]:
    """Each sonar's and laser's pose read straight from the YAML (not through p2cfg):
    REP 103 from ARIA's mm/degrees; LaserFlipped is roll pi."""
    data = plain_yaml(path)
    out: dict[str, tuple[tuple[float, ...], tuple[float, ...]]] = {}
    for unit in (data.get("Sonar parameters") or {}).get("SonarUnit") or []:
        out[f"sonar_{unit['index']}"] = ((unit["x"] / 1000, unit["y"] / 1000),
                                         (0.0, 0.0, math.radians(unit["th"])))
    for section, body in data.items():
        if not (isinstance(body, dict) and section.startswith("Laser ") and section.endswith("parameters")):
            continue
        if not body.get("LaserType") and body.get("LaserAutoConnect") is not True:
            continue
        number = section.split()[1] if section != "Laser parameters" else "1"
        name = "laser" if number == "1" else f"laser_{number}"
        out[name] = ((body["LaserX"] / 1000, body["LaserY"] / 1000),
                     (math.pi if body.get("LaserFlipped") is True else 0.0, 0.0,
                      math.radians(float(body["LaserTh"]))))
    return out


def load(path: Path) -> Any:
    yourdfpy = pytest.importorskip("yourdfpy", reason="yourdfpy not installed (the test extra has it)")
    return yourdfpy.URDF.load(str(path), build_scene_graph=True, load_meshes=False,
                              build_collision_scene_graph=False, load_collision_meshes=False)


def pose_matches(robot: Any, frame: str, xy: tuple[float, ...], rpy: tuple[float, ...],
                 z: float | None = None) -> None:
    matrix = robot.get_transform(frame_to=frame, frame_from="base_link")
    assert abs(matrix[0][3] - xy[0]) < TOL and abs(matrix[1][3] - xy[1]) < TOL, frame
    if z is not None:
        assert abs(matrix[2][3] - z) < TOL, frame
    want = rotation(*rpy)
    for i in range(3):
        for j in range(3):
            assert abs(matrix[i][j] - want[i][j]) < TOL, (frame, i, j, matrix, want)


@pytest.mark.parametrize("name", TYPES)
def test_every_shipped_type_is_valid_urdf_with_the_files_poses(name: str, tmp_path: Path) -> None:
    path = SHIPPED / name
    out = tmp_path / "robot.urdf"
    result = p2cfg.ros.urdf(str(path), out=str(out))
    assert result.written == str(out)
    run = subprocess.run([str(check_urdf_binary()), str(out)], capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "Successfully Parsed XML" in run.stdout
    robot = load(out)
    expected = expected_from_file(path)
    frames = {f.name for f in result.description.frames}
    assert set(expected) <= frames and set(robot.link_map) == frames
    for frame, (xy, rpy) in expected.items():
        pose_matches(robot, frame, xy, rpy)
    # every frame of the description, z included, as the model says
    for f in result.description.frames:
        pose_matches(robot, f.name, f.xyz[:2], f.rpy, f.xyz[2])
    data = plain_yaml(path)
    diff = data["Conversion factors"]["DiffConvFactor"]
    half = 2 / diff / 2 / 1000
    pose_matches(robot, "left_wheel", (0.0, half), (0.0, 0.0, 0.0))
    pose_matches(robot, "right_wheel", (0.0, -half), (0.0, 0.0, 0.0))
    assert robot.joint_map["left_wheel_joint"].type == "continuous"


def write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "robot.urdf"
    p.write_text(text, encoding="utf-8")
    return p


def test_golden_p3dx_sh(tmp_path: Path) -> None:
    robot = load(write(tmp_path, p2cfg.ros.urdf("p3dx-sh").text))
    # SonarUnit 0: x 69, y 136, th 90; SonarUnit 12: x -255, y 27, th 170 (worked by hand)
    pose_matches(robot, "sonar_0", (0.069, 0.136), (0, 0, math.pi / 2), 0.2)
    pose_matches(robot, "sonar_12", (-0.255, 0.027), (0, 0, math.radians(170)), 0.2)
    # LaserX 21, LaserZ 0 -> the default 0.3 m; not flipped
    pose_matches(robot, "laser", (0.021, 0.0), (0, 0, 0), 0.3)
    # 2 / 0.0056 = 357.142857 mm between the wheels, radius 0.1 assumed
    pose_matches(robot, "left_wheel", (0.0, 0.17857142857142858), (0, 0, 0), 0.1)
    assert len([n for n in robot.link_map if n.startswith("sonar_")]) == 16


def test_golden_powerbot_sh_flipped_laser_is_roll_pi(tmp_path: Path) -> None:
    robot = load(write(tmp_path, p2cfg.ros.urdf("powerbot-sh", laser_z=0.4).text))
    matrix = robot.get_transform(frame_to="laser", frame_from="base_link")
    # roll pi: y and z turn over, x stays forward; yaw pi would turn x backwards
    diag = [round(matrix[i][i], 9) for i in range(3)]
    assert diag == [1.0, -1.0, -1.0]
    pose_matches(robot, "laser", (0.251, 0.0), (math.pi, 0, 0), 0.4)
    # SonarUnit 0: x 152, y 278, th 90; 7 + 5 bumper segments
    pose_matches(robot, "sonar_0", (0.152, 0.278), (0, 0, math.pi / 2))
    assert len([n for n in robot.link_map if "bumper" in n]) == 12
    # 2 / 0.00373 m apart
    pose_matches(robot, "right_wheel", (0.0, -1 / 0.00373 / 1000), (0, 0, 0))


def test_golden_two_lasers(tmp_path: Path) -> None:
    robot = load(write(tmp_path, p2cfg.ros.urdf(str(SHIPPED / "researchPB.yaml")).text))
    # Laser parameters: LaserX 37, flipped; Laser 2 parameters: LaserX 200, flipped
    pose_matches(robot, "laser", (0.037, 0.0), (math.pi, 0, 0), 0.3)
    pose_matches(robot, "laser_2", (0.2, 0.0), (math.pi, 0, 0), 0.3)


def strip(element: ET.Element) -> tuple[Any, ...]:
    """An element without comments or layout, for comparing documents."""
    attrib = {k: v for k, v in element.attrib.items() if not k.startswith("xmlns")}
    children = [strip(c) for c in element if isinstance(c.tag, str)]
    return (element.tag, sorted(attrib.items()), children)


@pytest.mark.parametrize("name", TYPES)
def test_xacro_expands_to_the_plain_urdf(name: str, tmp_path: Path) -> None:
    xacro = pytest.importorskip("xacro", reason="xacro not installed (pip install 'p2cfg[ros]')")
    desc = p2cfg.ros.describe_inputs(str(SHIPPED / name), sonar_z=0.21)
    source = tmp_path / "robot.urdf.xacro"
    source.write_text(urdf_text(desc, xacro=True), encoding="utf-8")
    expanded = xacro.process_file(str(source)).toxml()
    plain = ET.fromstring(urdf_text(desc).encode())
    assert strip(ET.fromstring(expanded.encode())) == strip(plain)


def test_xacro_has_a_property_per_file_value_with_its_line() -> None:
    text = p2cfg.ros.urdf("p3dx-sh", xacro=True).text
    root = ET.fromstring(text.encode())
    props = {e.get("name"): e.get("value") for e in root if e.tag == "{http://www.ros.org/wiki/xacro}property"}
    assert props["sonar_1_x"] == "0.114" and props["sonar_1_yaw"] == repr(math.radians(50))
    assert props["laser_x"] == "0.021" and props["wheel_separation"] == repr(2 / 0.0056 / 1000)
    assert props["sonar_z"] == "0.2"
    assert "<!-- sonar_1 x (SonarUnit 1) = 114 mm: " in text and "p3dx-sh.yaml:63 -->" in text
    assert "wheel separation = 357.143 mm: derived: 2/DiffConvFactor (" in text


def test_urdf_from_hostile_files_is_well_formed(tmp_path: Path) -> None:
    f = tmp_path / "t--x.yaml"
    f.write_text('kind: robot-type\nGeneral settings:\n  Subclass: "a<b>&\\"c--d"\n'
                 "Laser parameters:\n  LaserType: \"x-->y<z\\u0007\"\n  LaserPort: \"--> & <\"\n",
                 encoding="utf-8")
    text = p2cfg.ros.urdf(str(f)).text
    root = ET.fromstring(text.encode())
    assert root.get("name") == "a_b___c--d"
    out = write(tmp_path, text)
    run = subprocess.run([str(check_urdf_binary()), str(out)], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stdout + run.stderr
