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
