"""Every command judges a file the way validate does: duplicate list indexes, files reached
twice, and layering orders ARIA never uses."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.resources import default_params_dir

TYPE_FILE = default_params_dir() / "p3dx-sh.yaml"

DUP = """\
kind: robot-name
name: Dup
Sonar parameters:
  SonarUnit:
    - {index: 0, x: 1, "y": 2, th: 90}
    - {index: 3, x: 1, "y": 2, th: 90}
    - {index: 0, x: 5, "y": 2, th: 90}
IR parameters:
  IRUnit:
    - {index: 1, irType: 0, persistenceCycles: 2, x: 10, "y": 20}
    - {index: 1, irType: 0, persistenceCycles: 2, x: 30, "y": 40}
"""


def run(*args: str):
    return CliRunner().invoke(cli, list(args))


# -- duplicate indexes ---------------------------------------------------------------------


def test_duplicate_indexes_are_reported_by_validate(tmp_path: Path) -> None:
    f = tmp_path / "Dup.yaml"
    f.write_text(DUP)
    result = run("validate", str(f))
    assert result.exit_code == 1
    assert result.stdout == (
        f"{f}:7:15: Sonar parameters.SonarUnit[0].index: index 0 is given twice in SonarUnit "
        "(first at line 5); ARIA keeps one entry per index, the later overwriting the earlier: "
        "give each index once\n"
        f"{f}:11:15: IR parameters.IRUnit[1].index: index 1 is given twice in IRUnit (first at "
        "line 10); ARIA keeps one entry per index, the later overwriting the earlier: give each "
        "index once\n"
        "2 problems in 1 file (1 checked)\n")
    js = json.loads(run("validate", "-o", "json", str(f)).stdout)
    codes = [p["code"] for p in js["problems"]]
    assert codes == ["duplicate-index", "duplicate-index"]


def test_shipped_type_files_have_unique_indexes() -> None:
    result = run("validate", str(default_params_dir()))
    assert result.exit_code == 0, result.stdout


@pytest.mark.parametrize("schema", ["robot-type", "robot-name"])
def test_the_rule_is_in_the_schema(schema: str) -> None:
    from p2cfg.validation.schema import schema_for_kind

    s = schema_for_kind(schema)
    for path in [("Sonar parameters", "SonarUnit"), ("IR parameters", "IRUnit")]:
        assert s.subschema(path)["x-unique-by"] == "index"


def test_params_set_refuses_to_write_a_duplicate_index(tmp_path: Path) -> None:
    f = tmp_path / "p3dx-sh.yaml"
    shutil.copy(TYPE_FILE, f)
    before = f.read_bytes()
    result = run("params", "set", str(f), "SonarUnit[3].index=5")
    assert result.exit_code == 1
    assert result.stderr == (
        f"p2cfg: error: refused: {f} would not be valid; nothing written\n"
        "  67:15: Sonar parameters.SonarUnit[5].index: index 5 is given twice in SonarUnit (first "
        "at line 65); ARIA keeps one entry per index, the later overwriting the earlier: give each "
        "index once\n")
    assert f.read_bytes() == before


# -- a file reached twice --------------------------------------------------------------------


def test_a_file_reached_twice_is_checked_once(tmp_path: Path) -> None:
    d = tmp_path / "my"
    d.mkdir()
    (d / "Rover.yaml").write_text("kind: robot-name\nname: Rover\n")
    (tmp_path / "link.yaml").symlink_to(d / "Rover.yaml")
    for args in ([str(d), str(d / "Rover.yaml")], [str(d), str(d)],
                 [str(d / "Rover.yaml"), str(tmp_path / "link.yaml")],
                 [str(d / "Rover.yaml"), str(d / ".." / "my" / "Rover.yaml")]):
        result = run("validate", *args)
        assert (result.exit_code, result.stdout) == (0, "ok: 1 file valid\n"), args


def test_two_files_for_one_robot_are_still_an_error(tmp_path: Path) -> None:
    for sub in ("a", "b"):
        (tmp_path / sub).mkdir()
        (tmp_path / sub / "Rover.yaml").write_text("kind: robot-name\nname: Rover\n")
    result = run("validate", str(tmp_path / "a"), str(tmp_path / "b"))
    assert result.exit_code == 1 and "a second override file for robot 'Rover'" in result.stdout


# -- layering order ------------------------------------------------------------------------------


def test_show_effective_warns_about_orders_aria_never_uses(tmp_path: Path) -> None:
    name = tmp_path / "Rover.yaml"
    name.write_text("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 260\n")
    other = tmp_path / "Spare.yaml"
    other.write_text("kind: robot-name\nname: Spare\n")
    at = default_params_dir() / "p3at-sh.yaml"
    good = run("params", "show", "--effective", str(TYPE_FILE), str(name))
    assert good.exit_code == 0 and good.stderr == ""
    backwards = run("params", "show", "--effective", str(name), str(TYPE_FILE))
    assert backwards.exit_code == 0
    assert backwards.stderr == (
        f"warning: the name file {name} comes before the type file {TYPE_FILE}; ARIA applies the "
        "type file first and the name file on top: give the type file first\n")
    two_types = run("params", "show", "--effective", "-o", "json", str(TYPE_FILE), str(at))
    assert two_types.stderr == (
        f"warning: {at} is a second robot-type file (after {TYPE_FILE}); ARIA loads one type file "
        "per robot, so this mix is not what any robot gets\n")
    json.loads(two_types.stdout)  # still one JSON document
    two_names = run("params", "show", "--effective", str(TYPE_FILE), str(name), str(other))
    assert two_names.stderr == (
        f"warning: {other} is a second robot-name file (after {name}); ARIA loads one name file "
        "per robot\n")


def test_equal_entries_are_reported_once_as_a_repeated_index(tmp_path: Path) -> None:
    f = tmp_path / "Dup.yaml"
    f.write_text("kind: robot-name\nname: Dup\nSonar parameters:\n  SonarUnit:\n"
                 '    - {index: 0, x: 1, "y": 2, th: 90}\n    - {index: 0, x: 1, "y": 2, th: 90}\n')
    js = json.loads(run("validate", "-o", "json", str(f)).stdout)
    assert [(p["line"], p["code"]) for p in js["problems"]] == [(6, "duplicate-index")]
