"""Review e9d1daf: non-finite numbers are refused by the schemas; params plot, show and diff
read only what they can honestly use."""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

import p2cfg
from p2cfg.cli import cli
from p2cfg.errors import InvalidParams, ParamFileError

REPO = Path(__file__).resolve().parents[2]
TYPE = str(REPO / "params" / "p3dx-sh.yaml")
ROP = REPO / "tests" / "data" / "rop" / "p3at-factory.rop"


def run(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


NAN = "kind: robot-name\nname: Nan\nGeneral settings:\n  RobotRadius: .nan\n  RobotWidth: .inf\n"


# ---------------------------------------------------------------- #12: NaN and infinities


@pytest.mark.parametrize("value", [".nan", ".inf", "-.inf", "1.0e+999"])
def test_review_12_validate_refuses_non_finite_numbers(tmp_path, value):
    path = write(tmp_path, "n.yaml", f"kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: {value}\n")
    result = run("validate", path)
    assert result.exit_code == 1
    assert result.stdout.splitlines()[0] == (
        f"{path}:4:16: General settings.RobotRadius: {value} is not a finite number (NaN and "
        "infinities are refused), expected a number")


def test_review_12_every_number_field_of_a_type_file_refuses_nan(tmp_path):
    from p2cfg.params.model import load_schema
    from p2cfg.yamlio import read_yaml

    text = Path(TYPE).read_text()
    schema = load_schema("robot-type")
    doc = read_yaml(TYPE).data
    fields = [(sec, key) for sec, keys in doc.items() if isinstance(keys, dict)
              for key, value in keys.items() if isinstance(value, float)]
    assert len(fields) > 5
    from p2cfg.kinds import check_file

    for sec, key in fields:
        bad = tmp_path / "t.yaml"
        lines = text.splitlines(True)
        at = next(i for i, line in enumerate(lines) if line.startswith(f"  {key}: ")
                  and i > next(j for j, s in enumerate(lines) if s.startswith(f"{sec}:")))
        lines[at] = f"  {key}: .nan\n"
        bad.write_text("".join(lines))
        problems = check_file(str(bad)).problems
        assert [p.dotted for p in problems] == [f"{sec}.{key}"], (sec, key)
    assert schema["$defs"]  # the schema the fast path compiled is the one checked


def test_review_12_the_fast_path_refuses_non_finite_numbers():
    from p2cfg.validation import fast

    check = fast.compile_schema({"type": "number", "minimum": 0}, "urn:x", {})
    assert check(1.5) and check(10**400)
    assert not check(math.nan) and not check(math.inf) and not check(-math.inf)


def test_review_12_aria_export_refuses_and_load_params_does_not_return_nan(tmp_path):
    path = write(tmp_path, "nan.yaml", NAN)
    out = tmp_path / "exp"
    out.mkdir()
    result = run("aria", "export", path, "--to", str(out))
    assert result.exit_code != 0 and "not a finite number" in result.stderr
    assert list(out.iterdir()) == []
    with pytest.raises(InvalidParams, match="not a finite number"):
        p2cfg.load_params(TYPE, path)


def test_review_12_the_aria_writer_never_prints_nan():
    from p2cfg.params.aria import format_value
    from p2cfg.params.model import KeyInfo

    info = KeyInfo("General settings", "RobotRadius", "DOUBLE", "")
    for value in (math.nan, math.inf):
        with pytest.raises(ParamFileError, match="not a finite number"):
            format_value(info, value)


# ---------------------------------------------------------------- #13 / #15: plot --check


def test_review_13_check_reports_a_laser_100_m_away(tmp_path):
    far = write(tmp_path, "far.yaml", "kind: robot-name\nname: Far\nLaser parameters:\n  LaserX: 100001\n"
                                      "  LaserTh: .nan\n")
    result = run("params", "plot", "--check", TYPE, far)
    assert result.exit_code == 0
    assert result.stdout.splitlines() == [
        f"{far}:4: warning: Laser parameters.LaserX: 100001 mm is beyond 100000 mm (100 m), more "
        "than any robot measures; drawn as 21",  # the type file's value
        f"{far}:5: warning: Laser parameters.LaserTh: nan deg is not a finite number; drawn as 0",
    ]
    doc = json.loads(run("params", "plot", "--check", TYPE, far, "-o", "json").stdout)
    assert [w["code"] for w in doc["warnings"]] == ["bad-value", "bad-value"]


def test_review_15_negative_sizes_warn_and_draw_the_type_files_values(tmp_path):
    neg = write(tmp_path, "neg.yaml", "kind: robot-name\nname: Neg\nGeneral settings:\n  RobotRadius: -250\n"
                                      "  RobotWidth: -400\n  RobotLength: -10\n")
    drawn = run("params", "plot", TYPE, neg)
    assert drawn.exit_code == 0
    assert 'width="-' not in drawn.stdout and 'r="-' not in drawn.stdout
    assert "warning: the file does not validate" in drawn.stderr
    assert f"note: {neg}:5: General settings.RobotWidth: -400 mm is not greater than 0; drawn as 425" \
        in drawn.stderr.splitlines()
    checked = run("params", "plot", "--check", TYPE, neg)
    assert [line.split(":")[0] for line in checked.stdout.splitlines()] == [neg] * 3
    assert "p3dx-sh.yaml" not in checked.stdout


# ---------------------------------------------------------------- #14 / #30: only parameter files


@pytest.mark.parametrize(("name", "text", "what"), [
    ("img.flash.yaml", "kind: flash-image\nversion: 1\nflash: {}\n", "a flash-image file"),
    ("fleet.yaml", "kind: fleet\nrobots: []\n", "a fleet file"),
    ("plain.yaml", "General settings:\n  RobotRadius: 200\n", "a file without a kind: key"),
])
def test_review_14_plot_show_effective_and_load_params_refuse_other_kinds(tmp_path, name, text, what):
    path = write(tmp_path, name, text)
    message = f"{path}: is {what}, not a parameter file (kind robot-type or robot-name)"
    plotted = run("params", "plot", path)
    assert plotted.exit_code != 0 and plotted.stdout == "" and message in plotted.stderr
    checked = run("params", "plot", "--check", path)
    assert checked.exit_code != 0 and "no geometric oddities" not in checked.stdout
    shown = run("params", "show", "--effective", TYPE, path)
    assert shown.exit_code != 0 and message in shown.stderr
    with pytest.raises(ParamFileError, match="not a parameter file"):
        p2cfg.load_params(TYPE, path, check=False)


def test_review_30_plot_and_load_params_recognise_a_rop_file():
    plotted = run("params", "plot", str(ROP))
    assert plotted.exit_code != 0 and "YAML" not in plotted.stderr
    assert "is a .rop file (the vendor tool's FLASH parameters), not a parameter file" in plotted.stderr
    with pytest.raises(ParamFileError, match=r"is a \.rop file"):
        p2cfg.load_params(str(ROP))


# ---------------------------------------------------------------- #35: params diff


def test_review_35_diff_of_different_kinds_says_so(tmp_path):
    image = tmp_path / "f.flash.yaml"
    assert run("robot", "convert", str(ROP), str(image)).exit_code == 0
    result = run("params", "diff", str(ROP), str(image))
    assert (f"note: {ROP} is a .rop file and {image} a flash-image file: their keys differ, so keys "
            "show as removed or added; to compare the values, convert one first") in result.stderr
    same = run("params", "diff", str(ROP), str(ROP))
    assert same.stderr == "" and same.stdout == ""


def test_review_35_a_changed_but_invalid_name_is_shown_as_changed(tmp_path):
    other = tmp_path / "latin1.rop"
    other.write_bytes(ROP.read_bytes().replace(b"Name Pioneer3AT ", b"Name Pione\xe9r3AT "))
    shutil.copy(ROP, tmp_path / "a.rop")
    result = run("params", "diff", str(tmp_path / "a.rop"), str(other))
    assert result.stdout.splitlines() == ['~ Name: Pioneer3AT -> "Pione\\\\xe9r3AT"']
    assert "non-ASCII byte 0xE9" in result.stderr


def test_review_12_non_finite_numbers_are_refused_in_a_fleet_file_too(tmp_path):
    path = write(tmp_path, "fleet.yaml", "kind: fleet\ndefaults: {simulator: true, timeout: .inf}\nrobots:\n"
                                         "  - name: Rover\n    port: \"sim://p3dx-sh?name=Rover\"\n")
    result = run("validate", path)
    assert result.exit_code == 1
    assert (f"{path}:2:38: defaults.timeout: .inf is not a finite number (NaN and infinities are "
            "refused), expected a number") in result.stdout.splitlines()
