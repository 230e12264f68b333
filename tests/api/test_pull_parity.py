"""``p2cfg robot pull`` and :meth:`p2cfg.Robot.pull` write their files with the same code."""

from __future__ import annotations

import re
from pathlib import Path

from click.testing import CliRunner

import p2cfg
from p2cfg.cli import cli

SIM = "sim://p3dx-sh?name=Rover&pace=0"
BASE = Path(__file__).resolve().parents[1] / "data" / "rop" / "p3at-factory.rop"


#: the base's robot (a base of another robot is refused, review #33), renamed Rover
SIM_BASE = "sim://p3at-sh?name=Rover&serial=3AT0412&pace=0"


def _cli_pull(*args: str, port: str = SIM) -> None:
    result = CliRunner().invoke(cli, ["--port", port, "--timeout", "3", "robot", "pull", *args],
                                catch_exceptions=False)
    assert result.exit_code == 0, result.output


def _undated(text: str) -> str:
    """The image without the two lines that name the caller and the moment."""
    text = re.sub(r"(?m)^(\s*date:).*$", r"\1 D", text)
    return re.sub(r"(?m)^(\s*tool:).*$", r"\1 T", text)


def test_cli_and_api_write_the_same_image(tmp_path: Path) -> None:
    _cli_pull(str(tmp_path / "cli.flash.yaml"))
    with p2cfg.connect(SIM) as robot:
        saved = robot.pull(tmp_path / "api.flash.yaml")
    cli_text = (tmp_path / "cli.flash.yaml").read_text()
    api_text = (tmp_path / "api.flash.yaml").read_text()
    assert "robot pull" in cli_text and "API pull" in api_text
    assert _undated(cli_text) == _undated(api_text)
    assert saved.fields == 67 and saved.ok


def test_cli_and_api_write_the_same_rop(tmp_path: Path) -> None:
    _cli_pull(str(tmp_path / "cli.rop"), "--base", str(BASE), port=SIM_BASE)
    with p2cfg.connect(SIM_BASE) as robot:
        saved = robot.pull(tmp_path / "api.rop", base=BASE)
    assert (tmp_path / "cli.rop").read_bytes() == (tmp_path / "api.rop").read_bytes()
    assert saved.fields == 109 and saved.absent == ()
