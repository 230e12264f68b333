"""ARIA .p import and export."""

from __future__ import annotations

from pathlib import Path

import pytest

from p2cfg.errors import ParamFileError
from p2cfg.params.aria import parse_double, parse_int, read_p, tokenize, write_p
from p2cfg.params.io import load_param_file
from p2cfg.params.model import dump_yaml, schema_errors
from tests.loadsafe import peak_bytes

REPO = Path(__file__).resolve().parents[2]


# -- the 48 shipped files ------------------------------------------------------------


def test_shipped_files_import_validate_and_export_byte_for_byte(shipped_p_files):
    for f in shipped_p_files:
        original = f.read_bytes()
        result = read_p(f)
        assert result.complete, f
        assert result.warnings == [], f
        assert result.data["kind"] == "robot-type"
        assert result.data["General settings"]["Subclass"] == f.stem
        assert schema_errors(result.data) == [], f
        assert write_p(result.data).encode("ascii") == original, f


def test_shipped_files_survive_the_yaml_form(shipped_p_files, tmp_path):
    for f in shipped_p_files:
        y = tmp_path / f"{f.stem}.yaml"
        y.write_text(dump_yaml(read_p(f).data), encoding="utf-8")
        again = write_p(load_param_file(y))
        assert again.encode("ascii") == f.read_bytes(), f


def test_committed_yaml_matches_the_shipped_files(shipped_p_files):
    for f in shipped_p_files:
        committed = (REPO / "params" / f"{f.stem}.yaml").read_text(encoding="utf-8")
        assert committed == dump_yaml(read_p(f).data), (
            f"params/{f.stem}.yaml is not what the reader makes of {f.name} today: if the "
            "reader changed on purpose and the new values were checked by hand against ARIA's "
            "file, run tools/import_aria_params.py; otherwise the reader has a bug: fix it"
        )


def test_export_split_line_by_line(shipped_p_files):
    f = next(p for p in shipped_p_files if p.name == "pioneer-lx-ld.p")
    ours = write_p(read_p(f).data).splitlines()
    theirs = f.read_text(encoding="ascii").splitlines()
    assert len(ours) == len(theirs)
    for i, (a, b) in enumerate(zip(ours, theirs, strict=False), 1):
        assert a == b, f"line {i}"


# -- the writer's layout ---------------------------------------------------------------


def _p3dx() -> dict:
    return load_param_file(REPO / "params" / "p3dx-sh.yaml")


def test_writer_layout_details():
    text = write_p(_p3dx())
    lines = text.split("\n")
    assert lines[:3] == ["ConfigVersion 2.0", ";SectionFlags for : ", "; Robot parameter file"]
    assert "RobotRadius 250.00000    ; radius in mm" in lines
    assert "CompassPort              ; serial port name, if CompassType is serialTCM" in lines
    assert "SonarDelay 2             ; range [0, 10], Sonar delay (in ms)." in lines
    assert "LaserZ 0                 ; minimum 0, Height (in mm) of the laser from the" in lines
    assert text.endswith("\n") and not text.endswith("\n\n")
    assert max(len(line) for line in lines) <= 80


def test_writer_formats_values_as_aria():
    data = _p3dx()
    data["General settings"]["RobotRadius"] = 1.234567
    data["Laser parameters"]["LaserTh"] = -180
    text = write_p(data)
    # ARIA's writer would round to 1.23457; p2cfg keeps every digit so that ARIA
    # loads the value of the YAML file (values with <= 5 decimals look as ARIA's)
    assert "RobotRadius 1.234567     ; radius in mm" in text
    assert "LaserTh -180.00000" in text


def test_writer_refuses_invalid_data():
    data = _p3dx()
    data["General settings"]["RobotRadius"] = "big"
    with pytest.raises(ParamFileError, match="RobotRadius"):
        write_p(data)
    data = _p3dx()
    data["General settings"]["Bogus"] = 1
    with pytest.raises(ParamFileError, match="Bogus"):
        write_p(data)


def test_writer_robot_name_writes_only_present_keys():
    text = write_p(
        {"kind": "robot-name", "name": "Rover", "General settings": {"RobotRadius": 260.0}}
    )
    assert text == (
        "ConfigVersion 2.0\n;SectionFlags for : \n; Robot parameter file\n\n"
        "Section General settings\n;SectionFlags for General settings: \n"
        "RobotRadius 260.00000    ; radius in mm\n"
    )
    assert read_p(text.encode(), path="Rover.p").data == {
        "kind": "robot-name",
        "name": "Rover",
        "General settings": {"RobotRadius": 260.0},
    }


def test_mtx_sonar_written_in_classic_form_when_board_is_zero():
    data = {
        "kind": "robot-name",
        "name": "x",
        "Sonar parameters": {
            "SonarUnit": [{"index": 0, "x": 1, "y": 2, "th": 3}],
        },
    }
    assert "SonarUnit 0 1 2 3\n" in write_p(data)


# -- reader: layouts and hand edits ----------------------------------------------------


def test_old_layout_with_lost_semicolons(aria_data):
    r = read_p(aria_data / "old-layout.p")
    assert r.lost_comment_lines == 3
    assert r.warnings == []
    assert r.data["General settings"]["RobotRadius"] == 260.0
    assert r.data["Sonar parameters"]["SonarUnit"] == [
        {"index": 0, "x": 69, "y": 136, "th": 90},
        {"index": 1, "x": 114, "y": 119, "th": 50},
    ]
    assert r.data["SonarBoard_1"] == {"SonarDelay": 2}
    assert r.data["kind"] == "robot-name"
    assert schema_errors(r.data) == []


def test_hand_edited_file(aria_data):
    r = read_p(aria_data / "hand-edited.p")
    gen = r.data["General settings"]
    assert gen == {
        "RobotRadius": 300.0,
        "RobotWidth": 410.0,
        "Holonomic": False,
        "MaxVelocity": 16,
        "SwitchToBaudRate": 9600,
    }
    laser = r.data["Laser parameters"]
    assert laser == {
        "LaserTh": -90.0,
        "LaserIgnore": "-76--72 72-76",
        "LaserType": "lms 2xx",
        "LaserPort": "",
    }
    sonar = r.data["Sonar parameters"]
    assert sonar["SonarNum"] == 4
    assert sonar["SonarUnit"][1] == {"index": 3, "x": 11, "y": 21, "th": 31}
    assert sonar["SonarUnit"][0]["useForAutonomousDriving"] is False
    assert r.keys_before_section == [1]
    text = "\n".join(r.warnings)
    for expected in (
        ":1: 'RobotRadius' is above the first Section line",
        ":6: RobotWidth repeated",
        ":9: 'LaserX' belongs to section 'Laser parameters'",
        ":10: unknown key 'RobotRaduis' in section 'General settings' (did you mean 'RobotRadius'?)",
        ":13: unknown section 'Laser 3 parameters'",
        ":21: LaserZ has no value",
        ":26: SonarUnit: 1 extra field(s)",
    ):
        assert expected in text
    assert schema_errors(r.data) == []


def test_mtx_sonar_sets_sonar_num():
    r = read_p(
        b"Section Sonar parameters\nSonarNum 1\nSonarUnit 2 1 1 1 1 3\n",
        path="x.p",
    )
    # in an override file the count depends on the units ARIA already knows, so
    # it is left to the merge (see test_lookup); the file's own SonarNum line stays,
    # as export writes it before the SonarUnit lines, where ARIA reads it the same way
    assert r.data["Sonar parameters"]["SonarNum"] == 1
    assert r.data["Sonar parameters"]["SonarUnit"][0]["useForAutonomousDriving"] is True
    assert "ARIA uses 3" in r.warnings[0]
    r = read_p(
        b"Section Sonar parameters\nSonarNum 1\nSonarUnit 2 1 1 1 1 3\n",
        path="x.p",
        kind="robot-type",
    )
    assert r.data["Sonar parameters"]["SonarNum"] == 3


@pytest.mark.parametrize(
    "name, line, message",
    [
        ("bad-value.p", 3, "'abc' is not a number (and 1 more problem)"),
        ("bad-sonar.p", 3, "SonarUnit needs 4 fields (number x y th) or 6 to 10 (MTX form), got 5"),
        ("out-of-range.p", 2, "SonarDelay 11 is out of ARIA's range [0, 10]; ARIA rejects it"),
    ],
)
def test_broken_files(aria_data, name, line, message):
    with pytest.raises(ParamFileError) as info:
        read_p(aria_data / name)
    assert info.value.line == line
    assert info.value.bare_message == message
    assert str(info.value) == f"{aria_data / name}:{line}: {message}"


@pytest.mark.parametrize(
    "content, line, fragment",
    [
        (b"Section General settings\nRobotRadius 2\x00\x01\x02\xff\xfe", 2, "not a text file"),
        (bytes(range(256)) * 40, 1, "not a text file"),
        (
            b"Section General settings\nClass Pio\xc3\xa9neer\n",
            2,
            "non-ASCII text outside a comment",
        ),
        (b"Section General settings\nClass \xff\n", 2, "non-ASCII text outside a comment"),
        (
            b"Section General settings\nRobotRadius " + b"1" * 10_000 + b"\n",
            2,
            "ARIA reads at most 9999",
        ),
        (b"Section IR parameters\nIRUnit 0 1 2\n", 2, "IRUnit needs exactly 5 integers"),
        (
            b"Section General settings\nMaxVelocity 99999999999\n",
            2,
            "does not fit in a 32-bit integer",
        ),
        (b"Section General settings\nHolonomic yes\n", 2, "is not a boolean"),
        (b"Section General settings\nClass " + b"x" * 1100 + b"\n", 2, "ARIA accepts at most 1022"),
    ],
    ids=[
        "nul",
        "all-bytes",
        "non-ascii-value",
        "not-utf8",
        "long-line",
        "ir-fields",
        "int32",
        "bool",
        "long-string",
    ],
)
def test_unreadable_content_is_a_clean_error(content, line, fragment):
    with pytest.raises(ParamFileError) as info:
        read_p(content, path="bad.p")
    assert info.value.line == line
    assert fragment in str(info.value)


def test_non_ascii_in_comments_is_fine():
    r = read_p("Section General settings\nRobotRadius 2 ; r\u00e9glage\n".encode(), path="c.p")
    assert r.data["General settings"] == {"RobotRadius": 2.0}


def test_huge_file_refused_quickly(tmp_path):
    big = tmp_path / "big.p"
    with open(big, "wb") as fh:
        fh.truncate(50 * 1024 * 1024)
    with peak_bytes() as peak, pytest.raises(ParamFileError, match="too large"):
        read_p(big)
    assert peak.bytes < 16 * 1024 * 1024  # refused from the first 4 MiB, not read whole (50 MiB)


def test_missing_file_and_directory(tmp_path):
    with pytest.raises(ParamFileError, match="no such file"):
        read_p(tmp_path / "nope.p")
    with pytest.raises(ParamFileError, match="not a regular file|directory"):
        read_p(tmp_path)


# -- value rules ------------------------------------------------------------------------


def test_int_rules():
    assert parse_int("0x10") == 16
    assert parse_int("010") == 10
    assert parse_int("+5") == 5
    assert parse_int("-2147483648") == -(2**31)
    for bad in ("1500.5", "5abc", "0x", "", "1_000", "2147483648"):
        with pytest.raises(ValueError):
            parse_int(bad)


def test_double_rules():
    assert parse_double("1e2") == 100.0
    assert parse_double(".5") == 0.5
    assert parse_double("250") == 250.0
    assert parse_double("-INF") == float("-inf")
    assert parse_double("0x1p4") == 16.0
    for bad in ("1_0", "abc", "1.2.3", ""):
        with pytest.raises(ValueError):
            parse_double(bad)


def test_tokenize():
    assert tokenize("  -90   90  ") == ["-90", "90"]
    assert tokenize("lms\\ 2xx a\tb") == ["lms 2xx", "a", "b"]
