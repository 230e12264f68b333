"""Small tool fixes the doc examples found (issue 22, part 1)."""

from __future__ import annotations

from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

ROOT = Path(__file__).resolve().parents[2]
ROVER_P = ROOT / "tests" / "data" / "aria" / "lab" / "Rover.p"


def test_issue_22_aria_import_makes_the_to_directory(tmp_path: Path,
                                                    monkeypatch: pytest.MonkeyPatch) -> None:
    """README: ``aria import /usr/local/Aria/params --to my-params/`` into a directory not made yet
    (it used to fail once per file with "my-params: no such directory")."""
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(cli, ["aria", "import", str(ROVER_P), "--to", "my-params/"])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "my-params" / "Rover.yaml").is_file()


def test_issue_22_aria_export_makes_nested_to_directories(tmp_path: Path) -> None:
    result = CliRunner().invoke(cli, ["aria", "export", str(ROOT / "params" / "p3dx-sh.yaml"),
                                      "--to", str(tmp_path / "out" / "aria")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "out" / "aria" / "p3dx-sh.p").is_file()


def test_issue_22_a_to_path_that_is_a_file_is_refused(tmp_path: Path) -> None:
    (tmp_path / "out").write_text("x")
    result = CliRunner().invoke(cli, ["aria", "export", str(ROOT / "params" / "p3dx-sh.yaml"),
                                      "--to", str(tmp_path / "out")])
    assert result.exit_code == 1
    assert "not a directory" in result.output
    assert (tmp_path / "out").read_text() == "x"
