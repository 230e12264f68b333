"""``p2cfg ros check``: hand-written descriptions against the parameter files.

Each mismatch kind of the spec (../shared/spec/ros-description.md, "Real mismatches
users hit") is written here by hand, as users write them, and found with its exact line
and exit code; agreeing hand-written descriptions exit 0.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.ros import check

try:
    import xacro  # noqa: F401

    HAVE_XACRO = True
except ImportError:
    HAVE_XACRO = False

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "params"
P3DX = str(SHIPPED / "p3dx-sh.yaml")
P3DX_LMS = str(SHIPPED / "p3dx-sh-lms1xx.yaml")
P3AT = str(SHIPPED / "p3at-sh.yaml")
PATROL = str(SHIPPED / "patrolbot-sh.yaml")

#: ARIA's P3-DX sonar ring (p3dx-sh.yaml's SonarUnit table): index -> x, y mm, th deg
P3DX_SONARS = [(69, 136, 90), (114, 119, 50), (148, 78, 30), (166, 27, 10), (166, -27, -10),
               (148, -78, -30), (114, -119, -50), (69, -136, -90), (-157, -136, -90),
               (-203, -119, -130), (-237, -78, -150), (-255, -27, -170), (-255, 27, 170),
               (-237, 78, 150), (-203, 119, 130), (-157, 136, 90)]


def fixed(name: str, xyz: str, rpy: str = "0 0 0", parent: str = "base_link",
          kind: str = "fixed") -> str:
    return (f'  <link name="{name}"/>\n'
            f'  <joint name="{name}_joint" type="{kind}">\n'
            f'    <parent link="{parent}"/><child link="{name}"/>\n'
            f'    <origin xyz="{xyz}" rpy="{rpy}"/>\n'
            "  </joint>\n")


def robot(tmp_path: Path, *parts: str, name: str = "robot.urdf") -> str:
    """A URDF as users write them: base_footprint under base_link's wheels' axle height."""
    text = ('<?xml version="1.0"?>\n<robot name="hand">\n  <link name="base_footprint"/>\n'
            + fixed("base_link", "0 0 0", parent="base_footprint") + "".join(parts) + "</robot>\n")
    path = tmp_path / name
    path.write_text(text)
    return str(path)


def wheels(half: float = 0.165, left: str = "left", right: str = "right") -> str:
    return (fixed(f"{left}_wheel", f"0 {half} 0.0975", kind="continuous")
            + fixed(f"{right}_wheel", f"0 {-half} 0.0975", kind="continuous"))


def sonars(table: list[tuple[int, int, int]]) -> str:
    return "".join(fixed(f"sonar_{i}", f"{x / 1000} {y / 1000} 0.2", f"0 0 {math.radians(th)}")
                   for i, (x, y, th) in enumerate(table))


def run(*args: str) -> tuple[int, list[str], str]:
    result = CliRunner().invoke(cli, ["ros", "check", *args])
    return result.exit_code, result.stdout.splitlines(), result.stderr


def line_of(path: str, text: str) -> int:
    return next(n for n, t in enumerate(Path(path).read_text().splitlines(), 1) if text in t)


# -- agreeing hand-written descriptions ----------------------------------------------------------


def test_hand_written_p3dx_lms1xx_agrees(tmp_path: Path) -> None:
    path = robot(tmp_path, wheels(), fixed("laser", "0.055 0 0.3"), sonars(P3DX_SONARS))
    code, out, err = run(path, "--params", P3DX_LMS, "--wheel-separation", "0.33")
    assert code == 0, out
    assert out == [f"ok: {path} agree with p3dx-sh-lms1xx within 10 mm and 2 deg (19 compared)"]
    assert "not compared: z (ARIA's files give no sonar height) of sonar_0 .. sonar_15 (16)" in err
    assert "not compared: z (ARIA's files give no LaserZ) of laser" in err
    assert "not compared: wheel radius: ARIA's files give none" in err


def test_flipped_laser_as_roll_pi_agrees_in_any_spelling(tmp_path: Path) -> None:
    # PatrolBot (spec case 2): LaserX 37, LaserFlipped true; z measured by hand (not compared)
    for rpy in ("3.14159265 0 0", "-3.14159265 0 0", "3.14159265 0 6.28318531"):
        path = robot(tmp_path, wheels(0.2), fixed("laser", "0.037 0 0.2", rpy),
                     fixed("laser_2", "0.2 0 0.4", "3.14159265 0 0"))
        result = check(path, PATROL, wheel_separation=0.4)
        assert result.ok, [str(m) for m in result.mismatches]
        assert "laser" in result.compared and "laser_2" in result.compared


def test_nav2_footprint_from_the_files_agrees(tmp_path: Path) -> None:
    path = tmp_path / "nav2.yaml"
    path.write_text("local_costmap:\n  local_costmap:\n    ros__parameters:\n"
                    "      footprint: '[[0.21, 0.2125], [0.21, -0.2125], [-0.301, -0.2125], [-0.301, 0.2125]]'\n"
                    "      robot_radius: 0.25\n")
    code, out, _ = run(str(path), "--params", P3DX)
    assert code == 0 and out[-1].startswith("ok: ")


# -- the mismatches users hit ------------------------------------------------------------------


def test_flipped_laser_turned_by_yaw_is_found_with_a_hint(tmp_path: Path) -> None:
    # "older notes claiming yaw = pi were wrong" (spec case 2), in a laser_frame (--frame)
    path = robot(tmp_path, wheels(0.2), fixed("laser_frame", "0.037 0 0.2", "0 0 3.14159265"),
                 fixed("laser_2", "0.2 0 0.4", "3.14159265 0 0"))
    code, out, _ = run(path, "--params", PATROL, "--frame", "laser=laser_frame",
                       "--wheel-separation", "0.4")
    assert code == 1
    assert out == [
        f"{path}:{line_of(path, 'laser_frame_joint')}: laser (laser_frame) rpy 0 0 3.142 rad "
        f"(0 0 180 deg), but {PATROL}:93 LaserTh and {PATROL}:96 LaserFlipped says 3.142 0 0 rad (180 0 0 deg): 180 deg apart "
        "(tolerance 2 deg); hint: LaserFlipped true (mounted upside down) is roll pi, not yaw "
        'pi: rpy="3.14159 0 0"',
        f"1 mismatch: {path} against patrolbot-sh"]


def test_upside_down_laser_that_is_not_flipped(tmp_path: Path) -> None:
    path = robot(tmp_path, fixed("laser", "0.055 0 0.3", "3.14159265 0 0"))
    result = check(path, P3DX_LMS)
    assert [m.code for m in result.mismatches] == ["laser-orientation"]
    assert result.mismatches[0].hint == "the frame is upside down (roll pi) but LaserFlipped is false"


def test_laser_90_degrees_off(tmp_path: Path) -> None:
    # rosaria issue 53: a scan drawn 90 degrees off
    path = robot(tmp_path, fixed("laser", "0.055 0 0.3", "0 0 1.5707963"))
    result = check(path, P3DX_LMS)
    assert [m.off for m in result.mismatches] == ["90 deg apart (tolerance 2 deg)"]
    assert not result.mismatches[0].hint


def test_laser_pose_off_by_50_mm(tmp_path: Path) -> None:
    path = robot(tmp_path, fixed("laser", "0.175 0.05 0.3"))
    code, out, _ = run(path, "--params", P3AT)
    line = line_of(path, "laser_joint")
    assert code == 1
    assert out == [
        f"{path}:{line}: laser x 0.175 m (175 mm), but {P3AT}:91 LaserX says 0.125 m (125 mm): "
        "off by 50 mm (tolerance 10 mm)",
        f"{path}:{line}: laser y 0.05 m (50 mm), but {P3AT}:92 LaserY says 0 m (0 mm): "
        "off by 50 mm (tolerance 10 mm)",
        f"1 mismatch: {path} against p3at-sh".replace("1 mismatch", "2 mismatches")]


def test_p3dx_lms1xx_laser_typed_at_x_0_14(tmp_path: Path) -> None:
    # spec case 3: LMS100 configured at x 0.14, z 0.3 by hand; ARIA says LaserX 55
    path = robot(tmp_path, fixed("laser", "0.14 0 0.3"))
    code, out, _ = run(path, "--params", P3DX_LMS)
    assert code == 1
    assert out[0] == (f"{path}:{line_of(path, 'laser_joint')}: laser x 0.14 m (140 mm), but "
                      f"{P3DX_LMS}:91 LaserX says 0.055 m (55 mm): off by 85 mm (tolerance 10 mm)")
    assert len(out) == 2


def test_p3at_laser_hard_coded_at_x_0(tmp_path: Path) -> None:
    # spec case 4: x 0, z 0.1397 where p3at-sh.yaml says LaserX 125
    path = robot(tmp_path, fixed("laser", "0 0 0.1397"))
    result = check(path, P3AT)
    assert [(m.what, m.off) for m in result.mismatches] == [
        ("laser x", "off by 125 mm (tolerance 10 mm)")]


def test_tolerance_options(tmp_path: Path) -> None:
    path = robot(tmp_path, fixed("laser", "0.14 0 0.3", "0 0 0.05"))
    assert run(path, "--params", P3DX_LMS, "--tolerance-mm", "90", "--tolerance-deg", "3")[0] == 0
    assert run(path, "--params", P3DX_LMS, "--tolerance-mm", "90", "--tolerance-deg", "2")[0] == 1


def test_sonar_frames_swapped_front_and_back(tmp_path: Path) -> None:
    # the vendor model's front_sonar sits at the back: here sonar_0 and sonar_15 change places
    table = list(P3DX_SONARS)
    table[0], table[15] = table[15], table[0]
    path = robot(tmp_path, sonars(table))
    code, out, _ = run(path, "--params", P3DX)
    assert code == 1
    hint0 = "hint: it is where SonarUnit 15 is (-157, 136 mm): frames swapped (front/back)?"
    hint15 = "hint: it is where SonarUnit 0 is (69, 136 mm): frames swapped (front/back)?"
    assert out == [
        f"{path}:{line_of(path, 'sonar_0_joint')}: sonar_0 x -0.157 m (-157 mm), but {P3DX}:62 "
        f"SonarUnit 0 x says 0.069 m (69 mm): off by 226 mm (tolerance 10 mm); {hint0}",
        f"{path}:{line_of(path, 'sonar_15_joint')}: sonar_15 x 0.069 m (69 mm), but {P3DX}:77 "
        f"SonarUnit 15 x says -0.157 m (-157 mm): off by 226 mm (tolerance 10 mm); {hint15}",
        f"2 mismatches: {path} against p3dx-sh"]


def test_sonar_heading_and_unknown_sonar(tmp_path: Path) -> None:
    table = list(P3DX_SONARS)
    table[3] = (166, 27, -10)
    path = robot(tmp_path, sonars(table), fixed("sonar_16", "0 0 0.2"))
    result = check(path, P3DX)
    assert [(m.code, m.frame) for m in result.mismatches] == [("sonar-orientation", "sonar_3"),
                                                             ("unknown-frame", "sonar_16")]
    assert str(result.mismatches[1]).endswith(f"sonar_16 at 0 0 0.2 m (0 0 200 mm), but {P3DX} "
                                              "says no SonarUnit 16")


def test_wheels_on_the_wrong_sides(tmp_path: Path) -> None:
    # the Pioneer LX xacro puts the right wheel at +y (ROS's left)
    path = robot(tmp_path, wheels(-0.165))
    code, out, _ = run(path, "--params", P3DX, "--wheel-separation", "0.33")
    assert code == 1
    assert out == [
        f"{path}:{line_of(path, 'left_wheel_joint')}: left wheel left_wheel at y -0.165 m "
        "(-165 mm), but REP 103 (x forward, y left) says left of the robot, y > 0; hint: the "
        "left and right wheels are swapped",
        f"{path}:{line_of(path, 'right_wheel_joint')}: right wheel right_wheel at y 0.165 m "
        "(165 mm), but REP 103 (x forward, y left) says right of the robot, y < 0; hint: ROS's "
        "left is +y: the wheels are on the wrong sides",
        f"2 mismatches: {path} against p3dx-sh"]


STRICT = ("; not a mismatch: 2/DiffConvFactor is a derivation, not a measurement (compare "
          "strictly with --wheel-separation M)")


def test_wheel_separation_against_the_derived_value_is_a_note(tmp_path: Path) -> None:
    # changed rule: a difference from the derived 2/DiffConvFactor was a mismatch (exit 1);
    # the spec says the derived value "is a derivation, not a measurement", so it is a note.
    # The vendor P3-DX: hubs at y = +/-0.15 and a drive plugin saying 0.158
    path = robot(tmp_path, wheels(0.15, "p3dx_left", "p3dx_right"),
                 "  <gazebo><plugin name='drive' filename='libdiffdrive.so'>\n"
                 "    <wheelSeparation>0.158</wheelSeparation>\n  </plugin></gazebo>\n")
    code, out, err = run(path, "--params", P3DX)
    # but the plugin contradicts the description's own hubs (the spec's known defect): that
    # is a mismatch whatever the reference (attackpolish #2: it exited 0)
    joints = f"{path}:{line_of(path, 'p3dx_left_wheel_joint')}"
    assert code == 1
    assert out == [f"{path}:{line_of(path, 'wheelSeparation')}: wheelSeparation 0.158 m (158 mm), "
                   f"but {joints} wheel separation (joints) says 0.3 m (300 mm): off by 142 mm "
                   "(tolerance 10 mm); hint: the description's own wheel separations disagree",
                   f"1 mismatch: {path} against p3dx-sh"]
    derived = f"wheel separation derived: 2/DiffConvFactor ({P3DX}:25)"
    assert (f"note: {path}:{line_of(path, 'p3dx_left_wheel_joint')}: wheel separation (joints) "
            f"0.3 m (300 mm), but {derived} says 0.3571 m (357.1 mm): off by 57.14 mm "
            f"(tolerance 10 mm){STRICT}\n") in err
    assert (f"note: {path}:{line_of(path, 'wheelSeparation')}: wheelSeparation 0.158 m (158 mm), "
            f"but {derived} says 0.3571 m (357.1 mm): off by 199.1 mm (tolerance 10 mm){STRICT}\n") in err
    assert "note: wheel separation 0.3571 m (357.1 mm) is derived (2/DiffConvFactor), not measured" in err


def test_a_real_p3dx_track_is_a_note_in_json_and_github(tmp_path: Path) -> None:
    # a realistic P3-DX URDF: hubs 0.33 m apart, ARIA's derived 357 mm
    path = robot(tmp_path, wheels(0.165, "p3dx_left", "p3dx_right"))
    note = (f"{path}:{line_of(path, 'p3dx_left_wheel_joint')}: wheel separation (joints) 0.33 m "
            f"(330 mm), but wheel separation derived: 2/DiffConvFactor ({P3DX}:25) says 0.3571 m "
            f"(357.1 mm): off by 27.14 mm (tolerance 10 mm){STRICT}")
    code, out, _ = run(path, "--params", P3DX, "-o", "json")
    doc = json.loads("\n".join(out))
    assert code == 0 and doc["ok"] is True and doc["mismatches"] == [] and "error" not in doc
    assert note in doc["notes"] and "wheel separation (joints)" in doc["compared"]
    code, out, _ = run(path, "--params", P3DX, "--format", "github")
    assert code == 0
    assert f"::notice title=ros check::{note}" in out
    assert out[-1] == f"ok: {path} agree with p3dx-sh within 10 mm and 2 deg (2 compared)"


def test_a_controller_that_contradicts_the_urdf_is_a_mismatch_in_json(tmp_path: Path) -> None:
    # attackpolish #2: each differed from the derived 357 mm, so both were notes: exit 0
    path = robot(tmp_path, wheels(0.165, "p3dx_left", "p3dx_right"))
    ctl = tmp_path / "ctl.yaml"
    ctl.write_text("diff_drive_controller:\n  ros__parameters:\n    wheel_separation: 0.4\n")
    code, out, err = run(path, str(ctl), "--params", P3DX, "-o", "json")
    doc = json.loads("\n".join(out))
    assert code == 1 and doc["ok"] is False and doc["error"]["code"] == "mismatch"
    assert [m["message"] for m in doc["mismatches"]] == [
        f"{ctl}:3: diff_drive_controller.ros__parameters.wheel_separation 0.4 m (400 mm), but "
        f"{path}:{line_of(path, 'p3dx_left_wheel_joint')} wheel separation (joints) says 0.33 m "
        "(330 mm): off by 70 mm (tolerance 10 mm); hint: the description's own wheel separations "
        "disagree"]
    assert len([n for n in doc["notes"] if n.endswith(STRICT)]) == 2
    # within the tolerance of each other: still notes only
    ctl.write_text("diff_drive_controller:\n  ros__parameters:\n    wheel_separation: 0.335\n")
    code, out, _ = run(path, str(ctl), "--params", P3DX)
    assert code == 0 and out[-1].startswith("ok: ")


def test_a_given_wheel_separation_is_still_a_mismatch(tmp_path: Path) -> None:
    path = robot(tmp_path, wheels(0.165))
    code, out, err = run(path, "--params", P3DX, "--wheel-separation", "0.357")
    assert code == 1
    assert out == [
        f"{path}:{line_of(path, 'left_wheel_joint')}: wheel separation (joints) 0.33 m (330 mm), "
        "but wheel separation (given: --wheel-separation 0.357) says 0.357 m (357 mm): off by "
        "27 mm (tolerance 10 mm)",
        f"1 mismatch: {path} against p3dx-sh"]
    assert "not a mismatch" not in err


NAV2 = "local_costmap:\n  local_costmap:\n    ros__parameters:\n      footprint: \"{fp}\"\n"


def test_p3dx_footprint_with_the_asymmetry_reversed(tmp_path: Path) -> None:
    # spec case 5: front 0.26, rear -0.2485, half width 0.165 where ARIA says 210, 301, 425
    path = tmp_path / "costmap.yaml"
    path.write_text(NAV2.format(fp="[[0.26, 0.165], [0.26, -0.165], [-0.2485, -0.165], [-0.2485, 0.165]]"))
    code, out, _ = run(str(path), "--params", P3DX)
    key = f"{path}:4: local_costmap.local_costmap.ros__parameters.footprint"
    hint = ("; hint: the asymmetry is reversed: the files make the robot reach further back "
            "(front 210 mm, rear 301 mm)")
    assert code == 1
    assert out == [
        f"{key} front 0.26 m (260 mm), but {P3DX}:10 RobotLengthFront says 0.21 m (210 mm): "
        f"off by 50 mm (tolerance 10 mm){hint}",
        f"{key} rear 0.2485 m (248.5 mm), but {P3DX}:11 RobotLengthRear says 0.301 m (301 mm): "
        f"off by 52.5 mm (tolerance 10 mm){hint}",
        f"{key} left 0.165 m (165 mm), but {P3DX}:8 RobotWidth/2 says 0.2125 m (212.5 mm): "
        "off by 47.5 mm (tolerance 10 mm)",
        f"{key} right 0.165 m (165 mm), but {P3DX}:8 RobotWidth/2 says 0.2125 m (212.5 mm): "
        "off by 47.5 mm (tolerance 10 mm)",
        f"4 mismatches: {path} against p3dx-sh"]


def test_footprint_and_radius_from_another_robot(tmp_path: Path) -> None:
    # the P3-AT's rectangle and radius (p3at-sh.yaml) in a P3-DX's costmap
    path = tmp_path / "costmap.yaml"
    path.write_text(NAV2.format(fp="[[0.313, 0.2525], [0.313, -0.2525], [-0.313, -0.2525], [-0.313, 0.2525]]")
                    + "      robot_radius: 0.5\n")
    result = check(str(path), P3DX)
    assert [(m.what.rsplit(".", 1)[1], m.off) for m in result.mismatches] == [
        ("footprint front", "off by 103 mm (tolerance 10 mm)"),
        ("footprint rear", "off by 12 mm (tolerance 10 mm)"),
        ("footprint left", "off by 40 mm (tolerance 10 mm)"),
        ("footprint right", "off by 40 mm (tolerance 10 mm)"),
        ("robot_radius", "off by 250 mm (tolerance 10 mm)")]
    note = next(n for n in result.notes if "is the rectangle of" in n)
    assert note.startswith(f"{path}:4: local_costmap.local_costmap.ros__parameters.footprint is the "
                           "rectangle of the shipped types p2at, ")
    assert "p3at-sh, " in note and "p3dx" not in note and note.endswith(": another robot's footprint?")
    assert str(result.mismatches[4]) == (
        f"{path}:5: local_costmap.local_costmap.ros__parameters.robot_radius 0.5 m (500 mm), "
        f"but {P3DX}:6 RobotRadius says 0.25 m (250 mm): off by 250 mm (tolerance 10 mm)")


# -- output forms --------------------------------------------------------------------------------


def test_json_is_one_document_also_on_mismatch(tmp_path: Path) -> None:
    path = robot(tmp_path, fixed("laser", "0.14 0 0.3"))
    code, out, _ = run(path, "--params", P3DX_LMS, "-o", "json")
    doc = json.loads("\n".join(out))
    assert code == 1 and doc["ok"] is False and doc["error"]["code"] == "mismatch"
    assert [(m["code"], m["line"], m["given"], m["given_value"], m["expected_value"], m["unit"])
            for m in doc["mismatches"]] == [
        ("laser-pose", line_of(path, "laser_joint"), "0.14 m (140 mm)", 0.14, 0.055, "m")]
    assert "z (ARIA's files give no LaserZ) of laser" in doc["not_compared"]


def test_json_usage_error_is_one_document(tmp_path: Path) -> None:
    path = robot(tmp_path)
    code, out, _ = run(path, "--params", P3DX, "--frame", "laser=nosuch", "-o", "json")
    doc = json.loads("\n".join(out))
    assert code == 2 and doc["ok"] is False and "no description has a frame 'nosuch'" in doc["error"]["message"]


def test_github_annotations_on_the_description_lines(tmp_path: Path) -> None:
    path = robot(tmp_path, fixed("laser", "0.14 0 0.3"))
    code, out, _ = run(path, "--format", "github", "--params", P3DX_LMS)
    assert code == 1
    assert out[0] == (f"::error file={path},line={line_of(path, 'laser_joint')},title=ros check::"
                      f"laser x 0.14 m (140 mm), but {P3DX_LMS}:91 LaserX says 0.055 m (55 mm)%3A "
                      "off by 85 mm (tolerance 10 mm)".replace("%3A", ":"))
    assert out[1] == f"1 mismatch: {path} against p3dx-sh-lms1xx"


def test_params_takes_several_files_and_a_subclass_name(tmp_path: Path) -> None:
    rover = tmp_path / "Rover.yaml"
    rover.write_text("kind: robot-name\nLaser parameters:\n  LaserX: 140\n")
    path = robot(tmp_path, fixed("laser", "0.14 0 0.3"))
    assert run(path, "--params", P3DX_LMS, str(rover))[0] == 0
    assert run(path, "--params", "p3dx-sh-lms1xx")[0] == 1


# -- usage errors (exit 2) -------------------------------------------------------------------------


@pytest.mark.parametrize("extra, message", [
    (["--frame", "laser"], "--frame 'laser': give ARIANAME=FRAME"),
    (["--frame", "camera=x"], "--frame 'camera=x': give ARIANAME=FRAME"),
    (["--frame", "laser_2=laser"], "--frame laser_2=laser: the parameter files have no laser_2"),
    (["--tolerance-mm", "-1"], "Invalid value for '--tolerance-mm'"),
])
def test_usage_errors(tmp_path: Path, extra: list[str], message: str) -> None:
    path = robot(tmp_path, fixed("laser", "0.055 0 0.3"))
    code, _, err = run(path, "--params", P3DX_LMS, *extra)
    assert code == 2 and message in err


def test_broken_and_hostile_descriptions_exit_2(tmp_path: Path) -> None:
    broken = tmp_path / "broken.urdf"
    broken.write_text('<robot name="r"><link name="base_link"/><joint name="j" type="fixed">'
                      '<parent link="base_link"/><child link="laser"/></joint></robot>')
    code, _, err = run(str(broken), "--params", P3DX)
    assert code == 2
    assert f"p2cfg: error: {broken}:1: joint 'j': its child link 'laser' does not exist" in err
    evil = tmp_path / "evil.urdf"
    evil.write_text('<!DOCTYPE r [<!ENTITY a "aaaa">]><robot name="&a;"/>')
    code, _, err = run(str(evil), "--params", P3DX)
    assert code == 2 and "a document type declaration (<!DOCTYPE ...>) is not accepted" in err
    assert "Traceback" not in err


def test_xacro_without_the_package_exits_2(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import sys

    monkeypatch.setitem(sys.modules, "xacro", None)
    path = tmp_path / "robot.urdf.xacro"
    path.write_text('<robot name="r" xmlns:xacro="http://www.ros.org/wiki/xacro"><link name="base_link"/></robot>')
    code, _, err = run(str(path), "--params", P3DX)
    assert code == 2 and "which is not installed" in err and "pip install 'p2cfg[ros]'" in err


def test_no_laser_frame_is_said_not_compared(tmp_path: Path) -> None:
    path = robot(tmp_path, fixed("base_laser", "0.055 0 0.3"))
    result = check(path, P3DX_LMS)
    assert result.ok
    assert f"{path}: no frame 'laser' for Laser parameters; give --frame laser=NAME (frames like it: base_laser)" \
        in result.not_compared


def test_the_api_function_is_not_shadowed_by_a_module(tmp_path: Path) -> None:
    import p2cfg.ros
    import p2cfg.ros.compare  # noqa: F401
    import p2cfg.ros.read  # noqa: F401

    path = robot(tmp_path, fixed("laser", "0.055 0 0.3"))
    result = p2cfg.ros.check([path], P3DX_LMS)
    assert result.ok and isinstance(result, p2cfg.ros.CheckResult)
    assert result.to_dict()["compared"][0] == "laser"


def test_a_laser_frame_where_the_files_have_none(tmp_path: Path) -> None:
    amigo = str(SHIPPED / "amigo.yaml")
    path = robot(tmp_path, fixed("laser", "0.1 0 0.3"))
    code, out, _ = run(path, "--params", amigo)
    assert code == 1
    assert out[0] == (f"{path}:{line_of(path, 'laser_joint')}: laser at 0.1 0 0.3 m (100 0 300 mm), "
                      f"but {amigo} says no laser there (no Laser parameters with a LaserType)")


def test_laser_height_is_measured_from_base_footprint(tmp_path: Path) -> None:
    # pioneer-lx.yaml gives LaserZ 190; here base_link sits 0.09 above base_footprint (the floor)
    lx = str(SHIPPED / "pioneer-lx.yaml")
    laser = _laser_x(lx)
    path = robot(tmp_path, fixed("laser", f"{laser} 0 0.1", "3.14159265 0 0"))
    text = Path(path).read_text().replace('name="base_link_joint" type="fixed">\n    <parent link="base_footprint"/><child link="base_link"/>\n    <origin xyz="0 0 0"',
                                          'name="base_link_joint" type="fixed">\n    <parent link="base_footprint"/><child link="base_link"/>\n    <origin xyz="0 0 0.09"')
    Path(path).write_text(text)
    result = check(path, lx)
    assert "laser" in result.compared and not [m for m in result.mismatches if m.frame == "laser"]
    Path(path).write_text(text.replace(f'xyz="{laser} 0 0.1"', f'xyz="{laser} 0 0.19"'))
    assert [(m.what, m.given) for m in check(path, lx).mismatches if m.frame == "laser"] == [
        ("laser z", "0.28 m (280 mm)")]


def _laser_x(params: str) -> float:
    from p2cfg.ros import describe_inputs

    frame = describe_inputs(params).frame("laser")
    assert frame is not None and frame.z.aria == 190
    return frame.x.si


XACRO = """<?xml version="1.0"?>
<robot name="patrolbot" xmlns:xacro="http://www.ros.org/wiki/xacro">
  <xacro:property name="laser_x" value="{x}"/>
  <xacro:macro name="wheel" params="side y">
    <link name="${{side}}_wheel"/>
    <joint name="${{side}}_wheel_joint" type="continuous">
      <parent link="base_link"/><child link="${{side}}_wheel"/>
      <origin xyz="0 ${{y}} 0.1"/>
    </joint>
  </xacro:macro>
  <link name="base_link"/>
  <xacro:wheel side="left" y="0.2"/>
  <xacro:wheel side="right" y="-0.2"/>
  <link name="laser"/>
  <joint name="laser_joint" type="fixed">
    <parent link="base_link"/><child link="laser"/>
    <origin xyz="${{laser_x}} 0 0.2" rpy="{rpy}"/>
  </joint>
</robot>
"""


@pytest.mark.skipif(not HAVE_XACRO, reason="the xacro package is not installed (pip install 'p2cfg[ros]')")
def test_hand_written_xacro(tmp_path: Path) -> None:
    path = tmp_path / "patrolbot.urdf.xacro"
    path.write_text(XACRO.format(x="0.037", rpy="${pi} 0 0"))
    code, out, _ = run(str(path), "--params", PATROL, "--wheel-separation", "0.4")
    assert code == 0 and out[-1].startswith("ok: ")
    path.write_text(XACRO.format(x="0.037", rpy="0 0 ${pi}"))
    code, out, _ = run(str(path), "--params", PATROL, "--wheel-separation", "0.4")
    assert code == 1 and out[0].startswith(f"{path}:15: laser rpy 0 0 3.142 rad (0 0 180 deg)")
    # a joint a macro names has no line of its own in the xacro file: the file is named
    path.write_text(XACRO.format(x="0.037", rpy="${pi} 0 0").replace('y="0.2"', 'y="-0.3"'))
    code, out, _ = run(str(path), "--params", PATROL, "--wheel-separation", "0.4")
    assert code == 1 and out[0].startswith(f"{path}: left wheel left_wheel at y -0.3 m")


def test_laser_1_is_not_an_aria_name(tmp_path: Path) -> None:
    # p2cfg names the first laser 'laser' and the second 'laser_2': laser_1 is the user's own
    path = robot(tmp_path, fixed("laser_1", "0.055 0 0.3"))
    result = check(path, P3DX_LMS)
    assert result.ok and any("frames like it: laser_1" in n for n in result.not_compared)
    assert run(path, "--params", P3DX_LMS, "--frame", "laser=laser_1")[0] == 0
    assert run(path, "--params", P3DX_LMS, "--frame", "laser_1=x")[0] == 2


def test_the_readme_listing_is_real_output(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    import shutil

    readme = (REPO / "README.md").read_text()
    command = "$ p2cfg ros check robot.urdf nav2_params.yaml"
    block = readme.split(command, 1)[1].split("```", 1)[0]
    first, *shown = block.splitlines()
    first, _, comment = first.partition("#")
    status = comment.strip().removeprefix("exit ")
    shown = [line for line in shown if line != "..."]
    for name in ("robot.urdf", "nav2_params.yaml"):
        shutil.copy(REPO / "tests" / "ros" / "data" / name, tmp_path / name)
    (tmp_path / "params").symlink_to(SHIPPED, target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(cli, ["ros", "check", "robot.urdf", "nav2_params.yaml", *first.split()])
    real = result.output.splitlines()
    assert str(result.exit_code) == status
    assert [line for line in real if line in shown] == shown  # every line shown, in order
    assert len(real) == len(shown) + 3  # the three footprint lines the listing leaves out


@pytest.mark.skipif(not HAVE_XACRO, reason="the xacro package is not installed (pip install 'p2cfg[ros]')")
def test_xacro_args(tmp_path: Path) -> None:
    path = tmp_path / "robot.xacro"
    path.write_text(XACRO.format(x="$(arg laser_x)", rpy="${pi} 0 0"))
    args = ["--params", PATROL, "--wheel-separation", "0.4"]
    code, _, err = run(str(path), *args)
    assert code == 2 and "hint: $(arg NAME) needs a value: give --xacro-arg NAME:=VALUE" in err
    assert run(str(path), *args, "--xacro-arg", "laser_x:=0.037")[0] == 0
    assert run(str(path), *args, "--xacro-arg", "laser_x:=0.137")[0] == 1
    code, _, err = run(str(path), *args, "--xacro-arg", "laser_x=0.037")
    assert code == 2 and "--xacro-arg 'laser_x=0.037': give NAME:=VALUE" in err


def test_a_wheel_named_neither_left_nor_right(tmp_path: Path) -> None:
    path = robot(tmp_path, fixed("wheel_a", "0 0.165 0.1", kind="continuous"))
    result = check(path, P3DX)
    assert result.ok and any("wheel wheel_a: its name says neither left nor right" in n
                             for n in result.not_compared)


@pytest.mark.parametrize("value", [".nan", "'0.3'", ".inf"])
def test_a_yaml_value_that_is_not_a_number_is_refused(tmp_path: Path, value: str) -> None:
    path = tmp_path / "ctl.yaml"
    path.write_text(f"diff_drive_controller:\n  ros__parameters:\n    wheel_separation: {value}\n")
    code, _, err = run(str(path), "--params", P3DX)
    assert code == 2 and "ctl.yaml:3: diff_drive_controller.ros__parameters.wheel_separation is not a number" in err
