"""Attacks on ``p2cfg ros check``: descriptions that gave a wrong verdict, or hung."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.ros import check
from p2cfg.ros.read import DescriptionError, read_description, rot_rpy, rpy_of, transpose

try:
    import xacro  # noqa: F401

    HAVE_XACRO = True
except ImportError:
    HAVE_XACRO = False

needs_xacro = pytest.mark.skipif(not HAVE_XACRO, reason="the xacro package is not installed")
REPO = Path(__file__).resolve().parents[2]
P3DX_LMS = str(REPO / "params" / "p3dx-sh-lms1xx.yaml")


def _mounted(tmp_path: Path, rpy: tuple[float, float, float]) -> str:
    """A laser on a tilted mount plate whose own joint undoes the tilt: the laser is level."""
    back = rpy_of(transpose(rot_rpy(*rpy)))
    path = tmp_path / "robot.urdf"
    path.write_text(
        '<robot name="r"><link name="base_link"/><link name="mount"/><link name="laser"/>\n'
        '<joint name="mount_joint" type="fixed"><parent link="base_link"/><child link="mount"/>\n'
        f'<origin xyz="0.055 0 0.2" rpy="{rpy[0]} {rpy[1]} {rpy[2]}"/></joint>\n'
        '<joint name="laser_joint" type="fixed"><parent link="mount"/><child link="laser"/>\n'
        f'<origin xyz="0 0 0" rpy="{back[0]!r} {back[1]!r} {back[2]!r}"/></joint></robot>\n')
    return str(path)


@pytest.mark.parametrize("rpy", [(-0.943, 0.672, -0.134), (0.443, -0.542, 0.891),
                                 (0.011, 0.178, -0.931)])
def test_attack_roscheck_01_tolerance_deg_0_agrees_with_an_exact_chain(
        tmp_path: Path, rpy: tuple[float, float, float]) -> None:
    # the chain's rotation is the identity up to 1e-16; acos of the trace made it 1.2e-6 deg
    result = check(_mounted(tmp_path, rpy), P3DX_LMS, tolerance_deg=0, tolerance_mm=0)
    assert [m.text for m in result.mismatches] == []


def _xacro(tmp_path: Path, expr: str) -> str:
    path = tmp_path / "robot.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">\n'
                    f'  <xacro:property name="n" value="${{{expr}}}"/>\n'
                    '  <link name="base_link"/><link name="x${n}"/>\n</robot>\n')
    return str(path)


@needs_xacro
def test_attack_roscheck_02_xacro_memory_bomb_is_refused_not_run(tmp_path: Path) -> None:
    # ${'a' * 10**10} asked the checker's own process for 10 GB: it now runs in a bounded child
    with pytest.raises(DescriptionError, match="xacro could not expand it: it needs more than "
                                               "1024 MiB") as info:
        check(_xacro(tmp_path, "'a' * (10**10)"), P3DX_LMS)
    assert info.value.exit_code == 2


@needs_xacro
def test_attack_roscheck_03_xacro_that_never_ends_is_stopped(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import p2cfg.ros.read as read

    monkeypatch.setattr(read, "XACRO_SECONDS", 2)
    runner = CliRunner()
    got = runner.invoke(cli, ["ros", "check", _xacro(tmp_path, "[i for i in range(10**13) if i == -1]"),
                              "--params", P3DX_LMS, "-o", "json"])
    assert got.exit_code == 2, got.output
    import json

    error = json.loads(got.stdout)["error"]
    assert error["message"].endswith("robot.urdf.xacro: xacro could not expand it within 2 s "
                                     "and 1024 MiB")


@needs_xacro
def test_attack_roscheck_04_xacro_errors_still_carry_file_and_hint(tmp_path: Path) -> None:
    path = tmp_path / "robot.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro">'
                    '<xacro:include filename="$(find p2os_urdf)/defs/wheel.xacro"/>'
                    '<link name="base_link"/></robot>')
    with pytest.raises(DescriptionError, match="xacro could not expand it") as info:
        read_description(str(path))
    assert info.value.path == str(path)
    assert "$(find PKG) needs a ROS package index" in info.value.hint


P3DX = str(REPO / "params" / "p3dx-sh.yaml")
#: p3dx-sh.yaml's rectangle: front 210, rear 301 mm, width 425 mm
RECT = [(0.21, 0.2125), (0.21, -0.2125), (-0.301, -0.2125), (-0.301, 0.2125)]


def _footprint(tmp_path: Path, points: list[tuple[float, float]]) -> str:
    path = tmp_path / "nav2.yaml"
    shown = ", ".join(f"[{x}, {y}]" for x, y in points)
    path.write_text(f'local_costmap:\n  local_costmap:\n    ros__parameters:\n'
                    f'      footprint: "[{shown}]"\n')
    return str(path)


def test_attack_roscheck_05_a_diamond_in_the_rectangles_box_is_a_mismatch(tmp_path: Path) -> None:
    # same front, rear, left and right extents as ARIA's rectangle, but every corner cut off
    diamond = [(0.21, 0.0), (0.0, 0.2125), (-0.301, 0.0), (0.0, -0.2125)]
    result = check(_footprint(tmp_path, diamond), P3DX)
    texts = [m.text for m in result.mismatches]
    assert len(texts) == 4, texts
    assert texts[0].startswith("local_costmap.local_costmap.ros__parameters.footprint leaves out "
                               "the corner 0.21, 0.2125 m (210, 212.5 mm), but ")
    assert texts[0].endswith("says it is inside the robot's rectangle: off by 149.4 mm "
                             "(tolerance 10 mm)")


def test_attack_roscheck_06_a_closed_or_clockwise_rectangle_agrees_without_a_note(
        tmp_path: Path) -> None:
    closed = [*reversed(RECT), RECT[-1]]  # clockwise, with the first point repeated at the end
    result = check(_footprint(tmp_path, closed), P3DX)
    assert result.ok, [m.text for m in result.mismatches]
    assert not [n for n in result.notes if "axis-aligned" in n]


def test_attack_roscheck_07_an_octagon_cutting_corners_within_tolerance_agrees(
        tmp_path: Path) -> None:
    d = 0.005  # 5 mm chamfers: each corner 3.5 mm outside the polygon
    octagon = [(0.21, 0.2125 - d), (0.21 - d, 0.2125), (-0.301 + d, 0.2125), (-0.301, 0.2125 - d),
               (-0.301, -0.2125 + d), (-0.301 + d, -0.2125), (0.21 - d, -0.2125), (0.21, -0.2125 + d)]
    result = check(_footprint(tmp_path, octagon), P3DX)
    assert result.ok, [m.text for m in result.mismatches]


def test_attack_roscheck_08_a_sonar_mirrored_left_right_says_whose_place_it_is(
        tmp_path: Path) -> None:
    # SonarUnit 0 is at (69, 136) th 90; this frame is at SonarUnit 7's (69, -136): only y is off
    path = tmp_path / "robot.urdf"
    path.write_text('<robot name="r"><link name="base_link"/><link name="sonar_0"/>\n'
                    '<joint name="sonar_0_joint" type="fixed"><parent link="base_link"/>'
                    '<child link="sonar_0"/><origin xyz="0.069 -0.136 0.2" rpy="0 0 1.5708"/>'
                    '</joint></robot>\n')
    texts = [m.text for m in check(str(path), P3DX).mismatches]
    assert len(texts) == 1, texts
    assert texts[0].startswith("sonar_0 y -0.136 m (-136 mm), but ")
    assert texts[0].endswith("off by 272 mm (tolerance 10 mm); hint: it is where SonarUnit 7 is "
                             "(69, -136 mm): frames swapped (left/right)?")


@pytest.mark.parametrize("option, value, message", [
    ("--wheel-separation", "nan", "wheel_separation (--wheel-separation) must be a finite number "
                                  "above 0, not nan"),
    ("--wheel-separation", "inf", "wheel_separation (--wheel-separation) must be a finite number "
                                  "above 0, not inf"),
    ("--tolerance-deg", "nan", "tolerance_deg (--tolerance-deg) must be a finite number at least "
                               "0, not nan"),
])
def test_attack_roscheck_09_nan_and_inf_options_are_usage_errors(
        tmp_path: Path, option: str, value: str, message: str) -> None:
    # --wheel-separation nan was taken, and made 'says nan m: off by nan mm', exit 1
    import json

    path = tmp_path / "robot.urdf"
    path.write_text('<robot name="r"><link name="base_link"/></robot>')
    got = CliRunner().invoke(cli, ["ros", "check", str(path), "--params", P3DX, option, value,
                                   "-o", "json"])
    assert got.exit_code == 2, got.output
    assert json.loads(got.stdout)["error"]["message"] == message


def test_attack_roscheck_10_an_empty_yaml_is_not_called_a_parameter_file(tmp_path: Path) -> None:
    # it said "expected a mapping with a 'kind' key", p2cfg's own parameter files' rule
    path = tmp_path / "nav2.yaml"
    path.write_text("\n\n")
    with pytest.raises(DescriptionError) as info:
        read_description(str(path))
    assert str(info.value) == (f"{path}:1: empty file: a Nav2 or ros2_control YAML mapping was "
                               "expected (footprint, robot_radius, wheel_separation)")
