"""Attack 4 on the values and one-verdict work: params commands on values that cannot be
used, and the same verdict as ``validate`` everywhere."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

REPO = Path(__file__).resolve().parents[2]


def run(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def write(tmp_path: Path, name: str, text: str) -> str:
    path = tmp_path / name
    path.write_text(text)
    return str(path)


INVALID = "the file does not validate; run p2cfg validate for the full report"
RECORDS = "kind: robot-name\nname: Q\nSonar parameters:\n  SonarUnit:\n    - {index: 0, x: 1, \"y\": 2, th: 3}\n"


# ---------------------------------------------------------------- attack #1: no traceback


@pytest.mark.parametrize("section, key, value", [
    ("General settings", "RobotWidth", "[1, 2]"),
    ("General settings", "RobotWidth", "{a: 1}"),
    ("Sonar parameters", "SonarUnit", "5"),
    ("Sonar parameters", "SonarUnit", "{a: 1}"),
    ("Sonar parameters", "SonarUnit", "[1, 2]"),
])
def test_attack_1_plot_and_effective_show_draw_a_wrong_shape_without_a_traceback(tmp_path, section, key, value):
    path = write(tmp_path, "p.yaml", f"kind: robot-name\nname: P\n{section}:\n  {key}: {value}\n")
    other = write(tmp_path, "q.yaml", RECORDS)
    plot = run("params", "plot", "--check", path)
    assert plot.exit_code == 0, plot.output
    assert INVALID in plot.stderr
    for files in ((path, other), (other, path)):
        show = run("params", "show", "--effective", *files)
        assert show.exit_code == 0, show.output


def test_attack_1_a_list_that_is_not_records_replaces_instead_of_vanishing(tmp_path):
    from p2cfg.params.model import merge

    merged, _ = merge({"General settings": {"RobotWidth": 400}}, {"General settings": {"RobotWidth": [1, 2]}})
    assert merged["General settings"]["RobotWidth"] == [1, 2]
    merged, _ = merge({"Sonar parameters": {"SonarUnit": 5}},
                      {"Sonar parameters": {"SonarUnit": [{"index": 0, "x": 1, "y": 2, "th": 3}]}})
    assert merged["Sonar parameters"]["SonarUnit"] == [{"index": 0, "x": 1, "y": 2, "th": 3}]


# ---------------------------------------------------------------- attack #5: get/show/diff validate


NAN = "kind: robot-name\nname: Nan\nGeneral settings:\n  RobotRadius: .nan\n"
NAN_WARNING = "General settings.RobotRadius: .nan is not a finite number (NaN and infinities are refused)"


@pytest.mark.parametrize("args", [("get", "{f}", "RobotRadius"), ("get", "{f}", "RobotRadius", "-o", "json"),
                                  ("show", "{f}"), ("show", "--effective", "{f}"), ("diff", "{f}", "{f}")])
def test_attack_5_get_show_and_diff_warn_about_a_file_validate_refuses(tmp_path, args):
    path = write(tmp_path, "nan.yaml", NAN)
    result = run("params", *[a.format(f=path) for a in args])
    assert result.exit_code == 0, result.output
    assert f"warning: {path}:4:16: {NAN_WARNING}" in result.stderr
    assert INVALID in result.stderr
    assert run("validate", path).exit_code == 1


def test_attack_5_a_fleet_file_is_judged_with_its_kind_checks_as_validate_does(tmp_path):
    path = write(tmp_path, "fleet.yaml", "kind: fleet\nversion: 1\nrobots:\n"
                 "  - {name: A, port: \"sim://p3dx-sh\"}\n  - {name: A, port: \"sim://p3at-sh\"}\n")
    assert run("validate", path).exit_code == 1
    for args in (("show", path), ("diff", path, path)):
        result = run("params", *args)
        assert "a second robot with the name 'A'" in result.stderr, args
        assert INVALID in result.stderr


# ---------------------------------------------------------------- attack #7: aria import of nan


@pytest.mark.parametrize("value", ["nan", "inf", "-inf"])
def test_attack_7_aria_import_refuses_a_non_finite_number_and_writes_nothing(tmp_path, value):
    src = write(tmp_path, "Rov.p", f"Section General settings\nRobotRadius {value}\n")
    out = tmp_path / "out"
    result = run("aria", "import", src, "--to", str(out))
    assert result.exit_code == 1
    assert (f"General settings/RobotRadius: {float(value)!r} is not a finite number (NaN and infinities "
            "are refused); nothing imported") in result.stderr
    assert not (out / "Rov.yaml").exists()


def test_attack_7_a_finite_number_still_imports(tmp_path):
    src = write(tmp_path, "Rov.p", "Section General settings\nRobotRadius 250\n")
    out = tmp_path / "out"
    assert run("aria", "import", src, "--to", str(out)).exit_code == 0
    assert "RobotRadius: 250" in (out / "Rov.yaml").read_text()


# ---------------------------------------------------------------- attack #8: a hint that works


def test_attack_8_plotting_a_rop_names_commands_that_take_it(tmp_path):
    rop = tmp_path / "my rover.rop"
    rop.write_text((REPO / "tests" / "data" / "rop" / "p3at-factory.rop").read_text())
    result = run("params", "plot", str(rop))
    assert result.exit_code == 1
    assert (f"hint: p2cfg params show '{rop}' shows it; p2cfg robot show --diff '{rop}' compares it "
            "with a robot") in result.stderr
    assert run("params", "show", str(rop)).exit_code == 0
    assert run("--port", "sim://p3at-sh", "robot", "show", "--diff", str(rop)).exit_code == 0


# ---------------------------------------------------------------- attack #12: sizes have a maximum


@pytest.mark.parametrize("key", ["RobotRadius", "RobotWidth", "RobotLength", "RobotDiagonal",
                                 "RobotLengthFront", "RobotLengthRear"])
def test_attack_12_a_robot_size_beyond_100_m_fails_validate(tmp_path, key):
    path = write(tmp_path, "big.yaml", f"kind: robot-name\nname: Rov\nGeneral settings:\n  {key}: 1.0e+300\n")
    result = run("validate", path)
    assert result.exit_code == 1
    assert f"General settings.{key}: 1.0e+300 is greater than the maximum 100000 (mm)" in result.stdout
    ok = write(tmp_path, "ok.yaml", f"kind: robot-name\nname: Rov\nGeneral settings:\n  {key}: 100000\n")
    assert run("validate", ok).exit_code == 0


def test_attack_12_params_set_refuses_a_huge_size_instead_of_writing_1e23(tmp_path):
    path = write(tmp_path, "Rov.yaml", "kind: robot-name\nname: Rov\nGeneral settings:\n  RobotRadius: 250\n")
    before = Path(path).read_text()
    result = run("params", "set", path, "RobotRadius=99999999999999999999999")
    assert result.exit_code == 1
    assert "is greater than the maximum 100000 (mm)" in result.stderr
    assert Path(path).read_text() == before
