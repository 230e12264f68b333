"""The YAML form: the shipped type files, the reader's limits, rendering."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from p2cfg.errors import ParamFileError
from p2cfg.params.io import atomic_write, load_param_file
from p2cfg.params.model import dump_yaml, load_catalog, merge, schema_errors, yaml_scalar
from tests.loadsafe import peak_bytes

REPO = Path(__file__).resolve().parents[2]
TYPE_FILES = sorted((REPO / "params").glob("*.yaml"))


def test_there_are_48_type_files():
    assert len(TYPE_FILES) == 48
    assert (REPO / "params" / "researchPB.yaml").is_file()


def test_type_files_validate_and_read_alike_in_yaml_1_1_and_1_2():
    for f in TYPE_FILES:
        data = load_param_file(f)
        assert data["kind"] == "robot-type"
        assert schema_errors(data) == [], f
        # the pure-Python loader types scalars the YAML 1.1 way
        assert yaml.load(f.read_text(), Loader=yaml.SafeLoader) == data, f
        assert f.read_text().startswith(
            f"# p2cfg robot parameters: {f.stem} ({data['General settings']['Class']})\nkind: robot-type\n"
        )


def test_catalog_from_schema():
    cat = load_catalog()
    assert len(cat.sections) == 29
    assert len(cat.all_keys()) == 296
    assert cat.key("general SETTINGS", "robotradius").aria_type == "DOUBLE"
    assert cat.key("Sonar parameters", "SonarUnit").fields[:4] == ("index", "x", "y", "th")


@pytest.mark.parametrize(
    "value, text",
    [
        ("Pioneer", "Pioneer"),
        ("", '""'),
        ("yes", '"yes"'),
        ("Off", '"Off"'),
        ("null", '"null"'),
        ("192.168.0.1", '"192.168.0.1"'),
        ("-76--72 72-76", '"-76--72 72-76"'),
        ("1.0", '"1.0"'),
        ("/dev/ttyUSB2", "/dev/ttyUSB2"),
        ("a: b", '"a: b"'),
        (250.0, "250.0"),
        (0.00001, "0.00001"),
        (float("inf"), ".inf"),
        (True, "true"),
        (-3, "-3"),
    ],
)
def test_scalars_read_back_the_same_in_both_yaml_versions(value, text):
    assert yaml_scalar(value) == text
    for loader in (yaml.SafeLoader, getattr(yaml, "CSafeLoader", yaml.SafeLoader)):
        assert yaml.load(f"k: {text}", Loader=loader) == {"k": value}


def test_name_file_round_trip(tmp_path):
    data = {
        "kind": "robot-name",
        "name": "Rover",
        "General settings": {"RobotRadius": 260.0},
        "Sonar parameters": {"SonarUnit": [{"index": 3, "x": 170, "y": 27, "th": 10}]},
    }
    text = dump_yaml(data)
    assert text == (
        "# p2cfg robot parameters: Rover (robot name)\n"
        "kind: robot-name\n"
        "name: Rover\n"
        "General settings:\n"
        "  RobotRadius: 260.0            # mm\n"
        "Sonar parameters:\n"
        "  SonarUnit:\n"
        '    - {index: 3, x: 170, "y": 27, th: 10}\n'
    )
    f = tmp_path / "Rover.yaml"
    f.write_text(text)
    assert load_param_file(f) == data
    assert schema_errors(data) == []


def test_merge_sonar_by_index():
    base = {
        "Sonar parameters": {
            "SonarUnit": [
                {
                    "index": 0,
                    "x": 1,
                    "y": 1,
                    "th": 1,
                    "mtxBoard": 1,
                    "mtxBoardUnitPosition": 1,
                    "mtxGain": 0,
                    "mtxDetectionThreshold": 1,
                    "mtxMaxRange": 1,
                    "useForAutonomousDriving": True,
                },
                {"index": 1, "x": 2, "y": 2, "th": 2},
            ]
        }
    }
    over = {
        "Sonar parameters": {
            "SonarUnit": [
                {"index": 0, "x": 9, "y": 9, "th": 9},
                {"index": 5, "x": 5, "y": 5, "th": 5},
            ]
        }
    }
    merged, notes = merge(base, over)
    units = merged["Sonar parameters"]["SonarUnit"]
    assert [u["index"] for u in units] == [0, 1, 5]
    assert units[0]["x"] == 9 and units[0]["mtxBoard"] == 1
    assert base["Sonar parameters"]["SonarUnit"][0]["x"] == 1  # base untouched
    assert notes == []


# -- hostile YAML ------------------------------------------------------------------------


@pytest.mark.parametrize(
    "text, message",
    [
        ("- a\n- b\n", "the document is a list, not a mapping of sections"),
        ("just a string\n", "a single value (str), not a mapping"),
        ("", "empty file"),
        ("a: [1, 2\n", "YAML syntax error"),
    ],
)
def test_refused_yaml(tmp_path, text, message):
    f = tmp_path / "x.yaml"
    f.write_text(text)
    with pytest.raises(ParamFileError, match="x.yaml") as info:
        load_param_file(f)
    assert message in str(info.value)


def test_yaml_error_has_line_and_column(tmp_path):
    f = tmp_path / "x.yaml"
    f.write_text("kind: robot-type\nGeneral settings:\n  Class: [\n")
    with pytest.raises(ParamFileError) as info:
        load_param_file(f)
    assert info.value.line is not None and info.value.line >= 3
    assert info.value.column is not None


def test_alias_bomb_refused_quickly(tmp_path):
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for i in range(1, 10):
        refs = ",".join([f"*a{i - 1}"] * 9)
        lines.append(f"a{i}: &a{i} [{refs}]")
    f = tmp_path / "bomb.yaml"
    f.write_text("\n".join(lines) + "\n")
    with peak_bytes() as peak, pytest.raises(ParamFileError, match="anchors and aliases"):
        load_param_file(f)
    assert peak.bytes < 16 * 1024 * 1024  # refused, not expanded (10**9 nodes)


def test_huge_yaml_refused_quickly(tmp_path):
    f = tmp_path / "big.yaml"
    with open(f, "wb") as fh:
        fh.truncate(50 * 1024 * 1024)
    with peak_bytes() as peak, pytest.raises(ParamFileError, match="too large"):
        load_param_file(f)
    assert peak.bytes < 16 * 1024 * 1024  # refused from the first 4 MiB, not read whole (50 MiB)


def test_binary_yaml_refused(tmp_path):
    f = tmp_path / "bin.yaml"
    f.write_bytes(b"kind: x\n\xff\xfe\x00garbage")
    with pytest.raises(ParamFileError, match="not UTF-8"):
        load_param_file(f)
    f.write_bytes(b"kind: x\nname: a\x00b\n")
    with pytest.raises(ParamFileError, match="NUL"):
        load_param_file(f)


def test_atomic_write_keeps_mode(tmp_path):
    f = tmp_path / "a.p"
    f.write_text("old")
    f.chmod(0o600)
    atomic_write(f, b"new")
    assert f.read_bytes() == b"new"
    assert f.stat().st_mode & 0o777 == 0o600
    assert [p.name for p in tmp_path.iterdir()] == ["a.p"]
