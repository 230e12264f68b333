"""Editing edge cases: line endings, BOM, flow and empty sections, comments, messages, diff."""

from __future__ import annotations

import json
import os
import stat

import pytest
from click.testing import CliRunner

from p2cfg import editing, yamlio
from p2cfg.cli import cli
from p2cfg.errors import SettingError
from p2cfg.kinds import check as runner

HEAD = "kind: robot-name\nname: Rover\n"
HAND = HEAD + """\
General settings:
  RobotRadius: 260.0   # mm
  RobotWidth: 410.0
Laser parameters:
  LaserX: 20
Sonar parameters:
  SonarUnit:
    - {index: 3, x: 170, 'y': 27, th: 10}
"""


def invoke(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def write(tmp_path, text: str | bytes, name: str = "Rover.yaml"):
    f = tmp_path / name
    f.write_bytes(text.encode() if isinstance(text, str) else text)
    return f


@pytest.mark.parametrize("assignment,added", [
    ("RobotLength=520", "  RobotLength: 520.0"),          # a key in a section
    ("SonarNum=1", "  SonarNum: 1"),                      # a key in the last section
    ("GPSPort=COM3", "GPS parameters:\n  GPSPort: COM3"),  # a new section
])
@pytest.mark.parametrize("eol", ["\r\n", "\r"])
def test_inserted_lines_use_the_files_line_breaks(tmp_path, assignment, added, eol):
    f = write(tmp_path, HAND.replace("\n", eol))
    editing.set_values(f, [assignment])
    raw = f.read_bytes().decode()
    assert added.replace("\n", eol) + eol in raw
    others = {"\r\n": ["\n", "\r"], "\r": ["\n"]}[eol]
    assert all(other not in raw.replace(eol, "") for other in others), repr(raw)
    assert runner.check_file(str(f)).problems == []


def test_crlf_one_value_edit_is_one_line(tmp_path):
    f = write(tmp_path, HAND.replace("\n", "\r\n"))
    editing.set_values(f, ["RobotRadius=270"])
    assert f.read_bytes() == HAND.replace("260.0", "270.0").replace("\n", "\r\n").encode()


def test_byte_order_mark_is_kept(tmp_path):
    f = write(tmp_path, b"\xef\xbb\xbf" + HAND.encode())
    editing.set_values(f, ["RobotRadius=270"])
    assert f.read_bytes() == b"\xef\xbb\xbf" + HAND.replace("260.0", "270.0").encode()
    editing.set_values(f, ["GPSPort=COM3"])
    assert f.read_bytes().startswith(b"\xef\xbb\xbf" + HEAD.encode())
    assert yamlio.read_yaml(f).bom


def test_no_trailing_newline(tmp_path):
    f = write(tmp_path, HAND.rstrip("\n"))
    editing.set_values(f, ["SonarUnit[3].x=5"])
    assert f.read_text() == HAND.rstrip("\n").replace("x: 170", "x: 5")
    editing.set_values(f, ["SonarNum=1", "Video 1 parameters.VideoType=v4l"])
    text = f.read_text()
    assert "  SonarNum: 1\n  SonarUnit:\n" in text and text.endswith("\nVideo 1 parameters:\n  VideoType: v4l\n")
    assert runner.check_file(str(f)).problems == []


def test_insert_into_a_flow_style_section(tmp_path):
    f = write(tmp_path, HEAD + "General settings: {RobotRadius: 260.0, RobotWidth: 410.0}  # flow\n")
    editing.set_values(f, ["RobotLength=520", "RobotDiagonal=120"])
    assert f.read_text() == HEAD + (
        "General settings: {RobotRadius: 260.0, RobotDiagonal: 120.0, RobotWidth: 410.0, RobotLength: 520.0}"
        "  # flow\n")
    f = write(tmp_path, HEAD + "General settings: {RobotRadius: 260.0, RobotLength: 520.0}\n")
    editing.set_values(f, ["RobotWidth=410"])  # ARIA's order: before RobotLength
    assert f.read_text() == HEAD + "General settings: {RobotRadius: 260.0, RobotWidth: 410.0, RobotLength: 520.0}\n"
    assert runner.check_file(str(f)).problems == []


@pytest.mark.parametrize("empty", ["", " ~", " null", " ~  # later"])
def test_insert_into_an_empty_or_null_section(tmp_path, empty):
    f = write(tmp_path, HEAD + f"Laser parameters:{empty}\nGPS parameters:\n  GPSPort: COM1\n")
    editing.set_values(f, ["Laser parameters.LaserX=20"])
    comment = "  # later" if "#" in empty else ""
    assert f.read_text() == HEAD + f"Laser parameters:{comment}\n  LaserX: 20\nGPS parameters:\n  GPSPort: COM1\n"


def test_inserted_key_does_not_separate_a_key_from_its_comment(tmp_path):
    f = write(tmp_path, HEAD + "General settings:\n  RobotRadius: 1.0\n  # measured with calipers\n"
                              "  RobotWidth: 3.0\n")
    editing.set_values(f, ["RobotDiagonal=3"])
    assert f.read_text() == HEAD + ("General settings:\n  RobotRadius: 1.0\n  RobotDiagonal: 3.0\n"
                                    "  # measured with calipers\n  RobotWidth: 3.0\n")


def test_refusal_names_list_entries_by_their_index(tmp_path):
    f = write(tmp_path, HAND)
    with pytest.raises(SettingError) as err:
        editing.set_values(f, ["SonarUnit[3].x=1.5"])
    assert "Sonar parameters.SonarUnit[3].x: 1.5 is a number, expected an integer" in str(err.value)
    assert f.read_text() == HAND


def test_a_number_typed_with_an_exponent_is_written_without_one(tmp_path):
    f = write(tmp_path, HAND)
    editing.set_values(f, ["RobotRadius=1.0e+3"])
    assert "  RobotRadius: 1000.0   # mm\n" in f.read_text()


@pytest.mark.parametrize("value,written", [
    ("yes", '"yes"'), ("017", '"017"'), ("on", '"on"'), ("1.0", '"1.0"'), ("COM3", "COM3"), ("", '""'),
])
def test_strings_that_need_quotes_are_quoted(tmp_path, value, written):
    f = write(tmp_path, HEAD + "Laser parameters:\n  LaserPort: COM1   # port\n")
    editing.set_values(f, [f"LaserPort={value}"])
    assert f.read_text() == HEAD + f"Laser parameters:\n  LaserPort: {written}   # port\n"
    assert yamlio.read_yaml(f).data["Laser parameters"]["LaserPort"] == value


def test_quoting_style_is_kept(tmp_path):
    f = write(tmp_path, HEAD + "Laser parameters:\n  LaserPort: 'COM1'\nGPS parameters:\n  GPSPort: \"COM2\"\n")
    editing.set_values(f, ["LaserPort=it's", "GPSPort=/dev/ttyS1"])
    assert f.read_text() == HEAD + "Laser parameters:\n  LaserPort: 'it''s'\nGPS parameters:\n  GPSPort: \"/dev/ttyS1\"\n"


def test_mode_is_kept(tmp_path):
    f = write(tmp_path, HAND)
    os.chmod(f, 0o640)
    editing.set_values(f, ["RobotRadius=270"])
    assert stat.S_IMODE(os.stat(f).st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["Rover.yaml"]


def test_created_name_file_validates(tmp_path):
    f = tmp_path / "017.yaml"
    result = invoke("params", "set", str(f), "RobotRadius=199", "SonarUnit[3].x=1")
    assert result.exit_code == 1  # no SonarUnit list in a new file: nothing written
    assert not f.exists()
    assert invoke("params", "set", str(f), "RobotRadius=199").exit_code == 0
    assert f.read_text() == ('# p2cfg robot parameters: 017 (robot name)\nkind: robot-name\nname: "017"\n'
                             "General settings:\n  RobotRadius: 199.0\n")
    res = runner.check_file(str(f))
    assert res.problems == [] and res.kind == "robot-name" and res.robot_name == "017"


def test_diff_nan_equals_nan_and_json_is_json(tmp_path):
    a = write(tmp_path, HEAD + "General settings:\n  RobotRadius: .nan\n  RobotWidth: .inf\n", "a.yaml")
    b = write(tmp_path, HEAD + "General settings:\n  RobotRadius: .nan\n  RobotWidth: 5.0\n", "b.yaml")
    diff = invoke("params", "diff", str(a), str(b))
    assert diff.stdout == "~ General settings.RobotWidth: .inf -> 5.0\n"
    assert "the file does not validate" in diff.stderr  # as validate judges it (attack #5)
    assert CliRunner().invoke(cli, ["params", "diff", "--exit-code", str(a), str(a)]).exit_code == 0
    out = invoke("params", "diff", "-o", "json", str(a), str(b)).stdout
    assert json.loads(out, parse_constant=lambda c: pytest.fail(f"not JSON: {c}")) == [
        {"op": "changed", "key": "General settings.RobotWidth", "a": ".inf", "b": 5.0}]
    out = invoke("params", "get", "-o", "json", str(a), "RobotRadius").stdout
    assert json.loads(out, parse_constant=lambda c: pytest.fail(f"not JSON: {c}")) == {
        "General settings.RobotRadius": ".nan"}
