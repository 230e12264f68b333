"""Attacks on ``p2cfg ros urdf`` / ``ros nav2`` by a hostile ROS user (each a problem found and fixed)."""

from __future__ import annotations

import json
import os
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from p2cfg.cli import cli

REPO = Path(__file__).resolve().parents[2]
P3DX = (REPO / "params" / "p3dx-sh.yaml").read_text(encoding="utf-8")


def run(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def variant(tmp_path: Path, old: str, new: str, name: str = "robot.yaml") -> Path:
    assert old in P3DX
    path = tmp_path / name
    path.write_text(P3DX.replace(old, new, 1), encoding="utf-8")
    return path


# -- 01: text from the files or their names makes ill-formed XML / undecodable YAML ------------


def test_attack_ros_01_non_xml_characters_in_subclass(tmp_path: Path) -> None:
    path = variant(tmp_path, "Subclass: p3dx-sh", 'Subclass: "p3dx\\uFFFE\\u202e\\x00x"')
    r = run("ros", "urdf", str(path), "--xacro")
    assert r.exit_code == 0
    root = ET.fromstring(r.stdout.encode("utf-8"))  # well-formed
    assert "\ufffe" not in r.stdout and "\u202e" not in r.stdout and "\x00" not in r.stdout
    assert root.get("name") == "p3dx___x"


@pytest.mark.skipif(os.name == "nt", reason="POSIX file names are bytes")
def test_attack_ros_01_undecodable_file_name(tmp_path: Path) -> None:
    name = os.fsdecode(b"rob\xffot.yaml")
    try:
        path = variant(tmp_path, "LaserX: 21", "LaserX: 21", name)
    except (OSError, UnicodeError):
        pytest.skip("this file system takes no file name that is not UTF-8")
    out, nav = tmp_path / "r.urdf", tmp_path / "fp.yaml"
    assert run("ros", "urdf", str(path), "--out", str(out)).exit_code == 0
    assert run("ros", "nav2", str(path), "--out", str(nav)).exit_code == 0
    ET.fromstring(out.read_bytes())  # valid UTF-8, well-formed
    assert yaml.safe_load(nav.read_bytes().decode("utf-8"))["local_costmap"]
    assert "rob\\xffot.yaml" in nav.read_text(encoding="utf-8")


# -- 02: a value the description cannot use is drawn as p2cfg's stand-in, cited to the file ---


@pytest.mark.parametrize(("old", "new", "line", "what"), [
    ("LaserFlipped: false", "LaserFlipped: yes", 96, "Laser parameters.LaserFlipped"),
    ("LaserFlipped: false", 'LaserFlipped: "true"', 96, "Laser parameters.LaserFlipped"),
    ("RobotRadius: 250.0", "RobotRadius: .nan", 6, "General settings.RobotRadius"),
    ("RobotWidth: 425.0", "RobotWidth: 1e30", 8, "General settings.RobotWidth"),
    ("LaserX: 21", "LaserX: true", 91, "Laser parameters.LaserX"),
    ("{index: 1, x: 114,", "{index: 1, x: .inf,", 63, "Sonar parameters.SonarUnit[1]"),
    ("DiffConvFactor: 0.0056", "DiffConvFactor: 0.0000001", 25, "Conversion factors.DiffConvFactor"),
])
def test_attack_ros_02_unusable_value_refused(tmp_path: Path, old: str, new: str, line: int,
                                              what: str) -> None:
    path = variant(tmp_path, old, new)
    for cmd in ("urdf", "nav2"):
        r = run("ros", cmd, str(path), "--out", str(tmp_path / f"x.{cmd}.yaml" if cmd == "nav2"
                                                      else tmp_path / "x.urdf"))
        assert r.exit_code == 1, r.stderr
        assert f"robot.yaml:{line}: {what}" in r.stderr
        assert "Traceback" not in r.stderr
    assert not (tmp_path / "x.urdf").exists() and not (tmp_path / "x.nav2.yaml").exists()
    r = run("ros", "urdf", str(path), "-o", "json")
    doc = json.loads(r.stdout)
    assert r.exit_code == 1 and doc["ok"] is False and doc["error"]["exit"] == 1


# -- 03: heights below the floor ------------------------------------------------------------


@pytest.mark.parametrize("args", [["--sonar-z", "-1"], ["--laser-z", "-0.5"]])
def test_attack_ros_03_negative_height_is_usage(args: list[str]) -> None:
    r = run("ros", "urdf", "p3dx-sh", *args)
    assert r.exit_code == 2 and r.stdout == ""
    assert f"p2cfg: error: {args[0]} {float(args[1])!r} is not a height" in r.stderr


# -- 04: inputs that are not one robot: a name file alone, two type files ----------------------


def test_attack_ros_04_name_file_alone_refused(tmp_path: Path) -> None:
    name = tmp_path / "Rover.yaml"
    name.write_text("kind: robot-name\nLaser parameters:\n  LaserX: 55\n", encoding="utf-8")
    r = run("ros", "urdf", str(name))
    assert r.exit_code == 2 and r.stdout == ""
    assert "is a robot-name file" in r.stderr and "type file" in r.stderr


def test_attack_ros_04_two_type_files_refused() -> None:
    r = run("ros", "nav2", str(REPO / "params" / "p3dx-sh.yaml"), str(REPO / "params" / "powerbot-sh.yaml"))
    assert r.exit_code == 2 and r.stdout == ""
    assert "powerbot-sh.yaml: is a second robot-type file" in r.stderr


# -- 05: sections ARIA does not read became laser frames; a repeated index cited the wrong line --


def test_attack_ros_05_only_aria_laser_sections(tmp_path: Path) -> None:
    extra = "".join(f"{sec}:\n  LaserType: urg2.0\n  LaserX: 99\n"
                    for sec in ("Laser 1 parameters", "Laser 0 parameters", "Laser 02 parameters"))
    path = tmp_path / "robot.yaml"
    path.write_text(P3DX + extra, encoding="utf-8")
    r = run("ros", "urdf", str(path), "-o", "json")
    assert r.exit_code == 0
    frames = {f["name"]: f for f in json.loads(r.stdout)["description"]["frames"] if f["kind"] == "laser"}
    assert list(frames) == ["laser"]  # "Laser parameters" only: laser_2 has no LaserType
    assert frames["laser"]["xyz"][0] == pytest.approx(0.021)


def test_attack_ros_05_repeated_index_cites_the_entry_used(tmp_path: Path) -> None:
    path = variant(tmp_path, '{index: 1, x: 114, "y": 119, th: 50}', '{index: 0, x: 114, "y": 119, th: 50}')
    r = run("ros", "urdf", str(path), "-o", "json")
    sonar = next(f for f in json.loads(r.stdout)["description"]["frames"] if f["name"] == "sonar_0")
    assert sonar["xyz"][:2] == pytest.approx([0.114, 0.119])
    assert sonar["values"]["x"]["line"] == 63  # the entry whose numbers are used, not line 62


# -- 06: an option no frame uses was silently ignored -----------------------------------------


def test_attack_ros_06_unused_option_is_a_note() -> None:
    r = run("ros", "urdf", "pioneer-lx", "--laser-z", "0.5")  # both lasers give LaserZ
    assert r.exit_code == 0
    assert ("note: --laser-z 0.5 is not used: every laser's LaserZ is given in the files"
            in r.stderr.splitlines())
    r = run("ros", "urdf", "seekur", "--sonar-z", "0.3")  # no SonarUnit
    assert "note: --sonar-z 0.3 is not used: the files give no SonarUnit" in r.stderr.splitlines()
    r = run("ros", "urdf", "p3dx-sh", "--sonar-z", "0.3", "--laser-z", "0.4")
    assert "not used" not in r.stderr


# -- 07: xacro: two values under one property name -------------------------------------------


def test_attack_ros_07_xacro_property_names_do_not_clash(tmp_path: Path) -> None:
    xacro = pytest.importorskip("xacro")
    text = P3DX.replace("LaserZ: 0  ", "LaserZ: 250", 1).replace(
        'Laser 2 parameters:\n  LaserAutoConnect: false', 'Laser 2 parameters:\n  LaserAutoConnect: true', 1)
    path = tmp_path / "robot.yaml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "robot.urdf.xacro"
    assert run("ros", "urdf", str(path), "--xacro", "--out", str(out)).exit_code == 0
    doc = xacro.process_file(str(out))
    origins = {j.getElementsByTagName("child")[0].getAttribute("link"):
               j.getElementsByTagName("origin")[0].getAttribute("xyz")
               for j in doc.getElementsByTagName("joint")}
    assert origins["laser"] == "0.021 0.0 0.25"  # LaserZ 250
    assert origins["laser_2"] == "0.0 0.0 0.3"  # LaserZ 0: --laser-z's default, not laser's 0.25
    assert '<xacro:property name="laser_z_assumed" value="0.3" />' in out.read_text(encoding="utf-8")


def test_attack_ros_04_second_name_file_is_a_note(tmp_path: Path) -> None:
    names = []
    for stem in ("Rover", "Lab"):
        names.append(tmp_path / f"{stem}.yaml")
        names[-1].write_text("kind: robot-name\nLaser parameters:\n  LaserX: 55\n", encoding="utf-8")
    r = run("ros", "nav2", "p3dx-sh", *map(str, names))
    assert r.exit_code == 0
    assert any(line.startswith("note: ") and "Lab.yaml is a second robot-name file" in line
               for line in r.stderr.splitlines())
