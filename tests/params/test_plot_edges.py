"""`params plot` at the edge of its rules: a size of exactly 0 is not a size (greater than
0, not "at least 0"), worked from the rule, not from the shipped files (none has a 0)."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli

REPO = Path(__file__).resolve().parents[2]
TYPE = str(REPO / "params" / "p3dx-sh.yaml")


def test_a_zero_width_is_not_drawn_and_says_greater_than_0(tmp_path: Path) -> None:
    zero = tmp_path / "zero.yaml"
    zero.write_text("kind: robot-name\nname: Zero\nGeneral settings:\n  RobotWidth: 0\n")
    drawn = CliRunner().invoke(cli, ["params", "plot", TYPE, str(zero)], catch_exceptions=False)
    assert drawn.exit_code == 0
    assert (f"note: {zero}:4: General settings.RobotWidth: 0 mm is not greater than 0; drawn as 425"
            in drawn.stderr.splitlines())
