"""p2cfg.ros.frames: the expected description of a robot (golden values worked by hand)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from p2cfg.errors import ArgumentError
from p2cfg.ros import describe, describe_inputs
from p2cfg.yamlio import read_yaml

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "params"
TOL = 1e-9


def close(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    return all(abs(x - y) < TOL for x, y in zip(a, b, strict=True))


def test_p3dx_sh_golden() -> None:
    d = describe_inputs(str(SHIPPED / "p3dx-sh.yaml"))
    # SonarUnit 1: x 114, y 119, th 50 (line 63); z the default sonar height
    s1 = d.frame("sonar_1")
    assert s1 is not None and s1.parent == "base_link" and s1.index == 1
    assert close(s1.xyz, (0.114, 0.119, 0.2)) and close(s1.rpy, (0, 0, 50 * math.pi / 180))
    assert s1.x.aria == 114 and s1.x.unit == "mm" and s1.yaw.aria == 50 and s1.yaw.unit == "deg"
    assert s1.x.source.endswith("p3dx-sh.yaml:63") and s1.z.source == "assumed: default 0.2 m (--sonar-z)"
    # SonarUnit 12 (rear, line 74): x -255, y 27, th 170
    s12 = d.frame("sonar_12")
    assert s12 is not None and close(s12.xyz, (-0.255, 0.027, 0.2))
    assert close(s12.rpy, (0, 0, 170 * math.pi / 180))
    # laser: LaserX 21 (line 91), LaserZ 0: assumed 0.3
    laser = d.frame("laser")
    assert laser is not None and laser.kind == "laser" and laser.roll.si == 0
    assert close(laser.xyz, (0.021, 0.0, 0.3)) and laser.x.source.endswith("p3dx-sh.yaml:91")
    assert laser.z.how == "assumed" and laser.z.si == 0.3
    # wheels: 2 / 0.0056 = 357.142857 mm, derived
    assert d.wheel_separation.how == "derived" and d.wheel_separation.source.startswith("derived: 2/DiffConvFactor")
    assert d.wheel_separation.source.endswith("p3dx-sh.yaml:25)")
    assert abs(d.wheel_separation.si - 0.357142857142857) < 1e-12
    left, right = d.frame("left_wheel"), d.frame("right_wheel")
    assert left and right and close(left.xyz, (0, 0.357142857142857 / 2, 0.1))
    assert close(right.xyz, (0, -0.357142857142857 / 2, 0.1))
    # the rectangle: front 210, rear 301, width 425 (spec case 5)
    assert close(tuple(c for p in d.footprint for c in p),
                 (0.21, 0.2125, 0.21, -0.2125, -0.301, -0.2125, -0.301, 0.2125))
    assert d.front.source.endswith("p3dx-sh.yaml:10") and d.rear.source.endswith("p3dx-sh.yaml:11")
    assert d.robot_radius.si == 0.25 and d.name == "p3dx-sh"
    assert [a.option for a in d.assumed] == ["--wheel-radius", "--sonar-z", "--laser-z"]
    assert [f.name for f in d.frames][:4] == ["base_link", "base_footprint", "left_wheel", "right_wheel"]


def test_powerbot_sh_flipped_laser_is_roll_pi_and_bumpers() -> None:
    d = describe_inputs("powerbot-sh")
    laser = d.frame("laser")
    assert laser is not None
    # LaserX 251, LaserFlipped true: roll pi, yaw 0 (never yaw pi)
    assert close(laser.xyz, (0.251, 0.0, 0.3)) and close(laser.rpy, (math.pi, 0.0, 0.0))
    assert laser.roll.source.startswith("derived: LaserFlipped true: roll pi")
    assert "lms2xx" in laser.comment and "COM2" in laser.comment
    # 2 / 0.00373 = 536.19 mm
    assert abs(d.wheel_separation.aria - 2 / 0.00373) < 1e-9  # type: ignore[operator]
    # 7 front bumper segments of 135/7 deg on RobotRadius: the middle one straight ahead
    front = d.of_kind("bumper")
    assert [f.name for f in front][:7] == [f"front_bumper_{i}" for i in range(1, 8)]
    mid = d.frame("front_bumper_4")
    assert mid is not None and close(mid.xyz[:2], (d.robot_radius.si, 0.0)) and abs(mid.yaw.si) < TOL
    first = d.frame("front_bumper_1")
    a = math.radians(135 / 2 - 135 / 14)
    assert first is not None and close(first.xyz[:2], (0.55 * math.cos(a), 0.55 * math.sin(a)))
    assert d.frame("rear_bumper_3") is not None


def test_two_lasers_named_by_section() -> None:
    d = describe_inputs(str(SHIPPED / "researchPB.yaml"))
    lasers = d.of_kind("laser")
    assert [f.name for f in lasers] == ["laser", "laser_2"]
    assert close(lasers[0].xyz[:2], (0.037, 0.0)) and close(lasers[1].xyz[:2], (0.2, 0.0))
    assert lasers[1].roll.si == math.pi and lasers[1].index == 2


def test_options_are_given_not_assumed(tmp_path: Path) -> None:
    d = describe_inputs("p3dx-sh", sonar_z=0.25, laser_z=0.35, wheel_radius=0.0975,
                        wheel_separation=0.33)
    assert d.assumed == []
    assert d.frame("sonar_0").z.source == "given: --sonar-z 0.25"  # type: ignore[union-attr]
    assert d.frame("left_wheel").xyz == (0.0, 0.165, 0.0975)  # type: ignore[union-attr]


def test_laser_z_from_file_wins_and_name_file_layers(tmp_path: Path) -> None:
    name = tmp_path / "Rover.yaml"
    name.write_text("kind: robot-name\nLaser parameters:\n  LaserX: 55\n  LaserZ: 310\n", encoding="utf-8")
    d = describe_inputs(["p3dx-sh", str(name)], laser_z=0.5)
    laser = d.frame("laser")
    assert laser is not None and close(laser.xyz, (0.055, 0.0, 0.31))
    assert laser.x.source == f"{name}:3" and laser.z.source == f"{name}:4"


def test_names_checked() -> None:
    docs = [read_yaml(SHIPPED / "p3dx-sh.yaml")]
    with pytest.raises(ArgumentError):
        describe(docs, name="bad name<>")
    assert describe(docs, name="my_robot").name == "my_robot"


def test_hostile_subclass_is_cleaned(tmp_path: Path) -> None:
    f = tmp_path / "t.yaml"
    f.write_text('kind: robot-type\nGeneral settings:\n  Subclass: "a<b>&\\"c d"\n', encoding="utf-8")
    d = describe_inputs(str(f))
    assert d.name == "a_b___c_d" and any("no URDF name" in n for n in d.notes)


def test_an_index_given_twice_is_one_frame(tmp_path: Path) -> None:
    f = tmp_path / "t.yaml"
    f.write_text("kind: robot-type\nSonar parameters:\n  SonarNum: 2\n  SonarUnit:\n"
                 "    - {index: 0, x: 10, \"y\": 0, th: 0}\n    - {index: 0, x: 20, \"y\": 0, th: 0}\n",
                 encoding="utf-8")
    d = describe_inputs(str(f))
    sonars = d.of_kind("sonar")
    assert [s.name for s in sonars] == ["sonar_0"] and sonars[0].x.aria == 20
    # and the URDF has one link of that name
    from p2cfg.ros.generate import urdf_text

    assert urdf_text(d).count('<link name="sonar_0" />') == 1
