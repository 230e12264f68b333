"""Editing: in-place splices, round trips, insertion, refusal, and the params CLI."""

from __future__ import annotations

import json
import os
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg import addressing, editing, reading, yamlio
from p2cfg.cli import cli
from p2cfg.errors import SettingError
from p2cfg.kinds import check as runner

ROOT = Path(__file__).resolve().parents[2]
FIXTURE = ROOT / "tests" / "validation" / "cases" / "valid" / "fixture-type.yaml"
PARAMS = sorted((ROOT / "params").glob("*.yaml")) or [FIXTURE]

HAND = """\
# Rover's own settings -- hand written
kind: robot-name
name: Rover

General settings:
  RobotRadius:   260.0      # mm, measured 2024-05-01
  # a comment inside a section
  RobotWidth: 410.0
Laser parameters:
  LaserPort: '/dev/ttyUSB1'   # single quotes kept
  LaserX: 20
Sonar parameters:
  SonarUnit:
    - {index: 3, x: 170, 'y': 27, th: 10}   # bumped
"""


def invoke(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def changed_lines(a: str, b: str) -> list[tuple[str, str]]:
    la, lb = a.splitlines(keepends=True), b.splitlines(keepends=True)
    assert len(la) == len(lb)
    return [(x, y) for x, y in zip(la, lb, strict=False) if x != y]


def test_validation_and_editing_use_the_same_reader():
    assert editing.read_yaml is yamlio.read_yaml
    assert reading.read_yaml is yamlio.read_yaml
    assert runner.read_yaml is yamlio.read_yaml
    assert editing.load_yaml is yamlio.load_yaml


@pytest.mark.parametrize("src", PARAMS, ids=lambda p: p.name)
def test_round_trip_every_params_file(tmp_path, src):
    f = tmp_path / src.name
    shutil.copyfile(src, f)
    original = f.read_bytes()
    doc = yamlio.read_yaml(f)
    picks = [("General settings", "RobotRadius"), ("GPS parameters", "GPSPort"),
             ("General settings", "Holonomic"), ("Laser parameters", "LaserPort"),
             ("General settings", "SwitchToBaudRate")]
    new_values = {float: "123.5", bool: None, int: "19200", str: "COM9"}
    for section, key in picks:
        node = doc.node((section, key))
        old_value = doc.data[section][key]
        new = new_values[type(old_value)] if not isinstance(old_value, bool) else str(not old_value).lower()
        addr = f"{section}.{key}"
        r1 = editing.set_values(f, [f"{addr}={new}"])
        assert len(changed_lines(original.decode(), r1.new_text)) == 1
        editing.set_values(f, [f"{addr}={node.value}"])
        assert f.read_bytes() == original, addr
    sonar = doc.data.get("Sonar parameters", {}).get("SonarUnit")
    if sonar:
        idx = sonar[0]["index"]
        editing.set_values(f, [f"SonarUnit[{idx}].x=999"])
        editing.set_values(f, [f"SonarUnit[{idx}].x={sonar[0]['x']}"])
        assert f.read_bytes() == original


def test_hand_formatted_file_changes_only_the_edited_line(tmp_path):
    f = tmp_path / "Rover.yaml"
    f.write_text(HAND)
    editing.set_values(f, ["robotradius=270"])
    assert changed_lines(HAND, f.read_text()) == [
        ("  RobotRadius:   260.0      # mm, measured 2024-05-01\n",
         "  RobotRadius:   270.0      # mm, measured 2024-05-01\n")]
    f.write_text(HAND)
    editing.set_values(f, ["LaserPort=/dev/ttyS0", "SonarUnit[3].th=-10"])
    assert changed_lines(HAND, f.read_text()) == [
        ("  LaserPort: '/dev/ttyUSB1'   # single quotes kept\n", "  LaserPort: '/dev/ttyS0'   # single quotes kept\n"),
        ("    - {index: 3, x: 170, 'y': 27, th: 10}   # bumped\n", "    - {index: 3, x: 170, 'y': 27, th: -10}   # bumped\n"),
    ]


def test_insert_keys_and_sections_in_aria_order(tmp_path):
    f = tmp_path / "Rover.yaml"
    f.write_text(HAND)
    editing.set_values(f, ["RobotLength=520", "GPSPort=017", "Video 1 parameters.VideoType=v4l"])
    text = f.read_text()
    assert "  RobotWidth: 410.0\n  RobotLength: 520.0\nGPS parameters:\n" in text  # ARIA's order
    assert 'GPS parameters:\n  GPSPort: "017"\n' in text
    assert text.endswith("Video 1 parameters:\n  VideoType: v4l\n")
    assert yamlio.read_yaml(f).ok
    assert runner.check_file(str(f)).problems == []


def test_create_name_file(tmp_path):
    f = tmp_path / "Scout.yaml"
    result = invoke("params", "set", str(f), "RobotRadius=199")
    assert result.exit_code == 0, result.output
    assert f.read_text() == ("# p2cfg robot parameters: Scout (robot name)\nkind: robot-name\nname: Scout\n"
                             "General settings:\n  RobotRadius: 199.0\n")


@pytest.mark.parametrize("assignment,message", [
    ("RobotRadius=-5", "refused: {f} would not be valid; nothing written\n"
                       "  6:18: General settings.RobotRadius: -5.0 must be greater than 0 (mm)"),
    ("RobotRadius=big", "General settings.RobotRadius: 'big' is not a number"),
    ("Holonomic=yes", "General settings.Holonomic: 'yes' is ambiguous; write true/false, a plain number, or quote it"),
    ("LaserY=5", "'LaserY' is in 2 sections; say which: Laser parameters.LaserY, Laser 2 parameters.LaserY"),
    ("RobtRadius=5", "unknown key 'RobtRadius'; did you mean RobotRadius?"),
    ("SonarUnit[9].x=1", "Sonar parameters.SonarUnit has no entry with index 9 (indexes: 3)"),
    ("RobotRadius", "'RobotRadius': write KEY=VALUE (e.g. RobotRadius=260)"),
])
def test_refused_edits_leave_the_file_untouched(tmp_path, assignment, message):
    f = tmp_path / "Rover.yaml"
    f.write_text(HAND)
    before = os.stat(f)
    result = CliRunner().invoke(cli, ["params", "set", str(f), assignment])
    assert result.exit_code == (1 if "=" in assignment else 2)  # no =VALUE: a usage error
    assert result.output.splitlines()[: message.count("\n") + 1] == \
        f"p2cfg: error: {message.format(f=f)}".splitlines()
    assert f.read_text() == HAND
    assert os.stat(f).st_mtime_ns == before.st_mtime_ns
    assert [p.name for p in tmp_path.iterdir()] == ["Rover.yaml"]


def test_dry_run_prints_the_diff(tmp_path):
    f = tmp_path / "Rover.yaml"
    f.write_text(HAND)
    result = invoke("params", "set", "--dry-run", str(f), "RobotWidth=420")
    assert result.exit_code == 0
    assert result.output == (
        f"--- a/{f}\n+++ b/{f}\n@@ -5,7 +5,7 @@\n General settings:\n"
        "   RobotRadius:   260.0      # mm, measured 2024-05-01\n   # a comment inside a section\n"
        "-  RobotWidth: 410.0\n+  RobotWidth: 420.0\n Laser parameters:\n"
        "   LaserPort: '/dev/ttyUSB1'   # single quotes kept\n   LaserX: 20\n")
    assert f.read_text() == HAND


def test_get_show_diff_cli(tmp_path):
    f = tmp_path / "Rover.yaml"
    f.write_text(HAND)
    assert invoke("params", "get", str(f), "robotradius").output == "260.0\n"
    assert invoke("params", "get", str(f), "RobotRadius", "SonarUnit[3].y").output == (
        "General settings.RobotRadius: 260.0\nSonar parameters.SonarUnit[3].y: 27\n")
    out = invoke("params", "get", "-o", "json", str(f), "LaserPort", "name")
    assert json.loads(out.output) == {"Laser parameters.LaserPort": "/dev/ttyUSB1", "name": "Rover"}
    g = tmp_path / "Other.yaml"
    g.write_text(HAND.replace("RobotWidth: 410.0", "RobotWidth: 400.0").replace("  LaserX: 20\n", "")
                 .replace("th: 10}", "th: 12}") + "GPS parameters:\n  GPSBaud: 4800\n")
    result = invoke("params", "diff", str(f), str(g))
    assert result.output == (
        "~ General settings.RobotWidth: 410.0 -> 400.0\n- Laser parameters.LaserX: 20\n"
        "~ Sonar parameters.SonarUnit[3].th: 10 -> 12\n+ GPS parameters.GPSBaud: 4800\n")
    assert result.exit_code == 0
    assert CliRunner().invoke(cli, ["params", "diff", "--exit-code", str(f), str(g)]).exit_code == 1
    assert json.loads(invoke("params", "diff", "-o", "json", str(f), str(f)).output) == []
    shown = invoke("params", "show", str(f)).output
    assert shown.startswith("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 260.0\n")
    assert '    - {index: 3, x: 170, "y": 27, th: 10}\n' in shown


def test_show_effective_merges_by_section_key_and_index(tmp_path):
    f = tmp_path / "Rover.yaml"
    f.write_text(HAND)
    out = invoke("params", "show", "-o", "json", "--effective", str(FIXTURE), str(f))
    assert out.exit_code == 0
    data = json.loads(out.output)
    assert data["General settings"]["RobotRadius"] == 260.0
    assert data["General settings"]["RobotLength"] == 500.0
    units = {u["index"]: u for u in data["Sonar parameters"]["SonarUnit"]}
    assert units[3]["x"] == 170 and units[0]["x"] == 69


def test_resolve_errors():
    doc = yamlio.load_yaml(HAND)
    with pytest.raises(SettingError, match="unknown section 'General setings'; did you mean General settings"):
        addressing.resolve(doc.data, None, "General setings.RobotRadius")
    assert addressing.resolve(doc.data, None, "general SETTINGS.robotwidth") == ("General settings", "RobotWidth")
