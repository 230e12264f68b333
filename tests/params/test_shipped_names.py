"""Read-only params commands take a shipped robot type by its subclass name (issue 22): a user
of the wheel has no params/ directory to name."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.resources import default_params_dir, shipped_type_file

SHIPPED = default_params_dir() / "p3dx-sh.yaml"


def run(*args: str, cwd: Path) -> object:
    with pytest.MonkeyPatch.context() as mp:
        mp.chdir(cwd)
        return CliRunner().invoke(cli, list(args))


def test_get_takes_a_subclass_name_in_any_case_and_says_which_file(tmp_path: Path) -> None:
    result = run("params", "get", "P3DX-SH", "RobotRadius", cwd=tmp_path)
    assert result.exit_code == 0, result.output
    assert result.stdout == "250.0\n"
    assert result.stderr == f"P3DX-SH: the shipped robot-type file {SHIPPED}\n"


def test_show_diff_and_plot_take_it_too(tmp_path: Path) -> None:
    shown = run("params", "show", "p3dx-sh", "-o", "json", cwd=tmp_path)
    assert shown.exit_code == 0 and json.loads(shown.stdout)["kind"] == "robot-type"
    diff = run("params", "diff", "p3dx-sh", "p3at-sh", cwd=tmp_path)
    assert "~ General settings.Subclass: p3dx-sh -> p3at-sh" in diff.stdout
    plot = run("params", "plot", "p3dx-sh", cwd=tmp_path)
    assert plot.exit_code == 0 and "<svg xmlns" in plot.stdout


def test_a_file_of_that_name_here_wins(tmp_path: Path) -> None:
    (tmp_path / "p3dx-sh").write_text("kind: robot-name\nname: Mine\nGeneral settings:\n"
                                      "  RobotRadius: 300\n")
    result = run("params", "get", "p3dx-sh", "RobotRadius", cwd=tmp_path)
    assert (result.exit_code, result.stdout, result.stderr) == (0, "300\n", "")


def test_set_never_edits_the_shipped_file_nor_creates_one_of_that_name(tmp_path: Path) -> None:
    before = SHIPPED.read_bytes()
    result = run("params", "set", "p3dx-sh", "RobotRadius=1", cwd=tmp_path)
    assert result.exit_code == 2
    assert "'p3dx-sh' names a shipped robot type, whose file p2cfg reads but never edits" in result.stderr
    assert SHIPPED.read_bytes() == before and list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", ["p3dx-sh.yaml", "params/p3dx-sh", "./p3dx-sh", "nosuch", "", " p3dx-sh"])
def test_only_a_bare_known_subclass_name_is_taken(name: str) -> None:
    assert shipped_type_file(name) is None


def test_set_makes_the_directory_of_a_new_name_file_and_says_so(tmp_path: Path) -> None:
    """issue 22: `params set my-robots/Rover.yaml ...` worked with --dry-run and failed
    without, in a clone without my-robots/."""
    dry = run("params", "set", "my-robots/Rover.yaml", "RobotRadius=260", "--dry-run", cwd=tmp_path)
    assert dry.exit_code == 0 and "my-robots/Rover.yaml: would create directory my-robots" in dry.stderr
    assert not (tmp_path / "my-robots").exists()
    refused = run("params", "set", "my-robots/Rover.yaml", "Nosuch=1", cwd=tmp_path)
    assert refused.exit_code == 1 and not (tmp_path / "my-robots").exists()  # nothing made
    done = run("params", "set", "my-robots/Rover.yaml", "RobotRadius=260", cwd=tmp_path)
    assert done.exit_code == 0, done.output
    assert done.stderr.splitlines()[0] == "my-robots/Rover.yaml: created directory my-robots"
    assert "RobotRadius: 260.0" in (tmp_path / "my-robots" / "Rover.yaml").read_text()
