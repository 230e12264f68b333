"""Hostile tester, round 2: connect()'s baud and timeout (attack #6)."""

from __future__ import annotations

import math

import pytest

import p2cfg
from p2cfg.errors import SettingError

URL = "sim://p3dx-sh?pace=0"


@pytest.mark.parametrize("baud", [9600.0, math.nan, "9600", [9600.0], b"x", {9600: 1}, True, 0])
def test_attack_6_connect_refuses_a_baud_that_is_not_integers(baud: object) -> None:
    with pytest.raises(SettingError, match="baud must be a positive integer"):
        p2cfg.connect(URL, baud=baud)


@pytest.mark.parametrize("timeout", [10**400, -(10**400)], ids=["1e400", "-1e400"])
def test_attack_6_connect_refuses_a_huge_timeout_as_a_setting_error(timeout: int) -> None:
    with pytest.raises(SettingError, match=r"timeout must be a number of seconds in 0.1..600"):
        p2cfg.connect(URL, timeout=timeout)


def test_attack_6_connect_still_takes_rates_as_int_list_or_generator() -> None:
    for baud in (9600, [9600, 38400], (r for r in [9600])):
        p2cfg.connect(URL, baud=baud).close()


@pytest.mark.parametrize("command", [["identify"], ["robot", "push"]])
def test_attack_8_help_lists_exit_2_that_a_bad_port_url_gives(command: list[str], tmp_path) -> None:
    from click.testing import CliRunner

    from p2cfg.cli import cli

    runner = CliRunner()
    image = str(tmp_path / "x.flash.yaml")
    assert runner.invoke(cli, ["--port", URL, "robot", "pull", image]).exit_code == 0
    args = ["--port", "ftp://x", *command] + ([image] if command[-1] == "push" else [])
    assert runner.invoke(cli, args).exit_code == 2
    helped = " ".join(runner.invoke(cli, [*command, "--help"]).output.split())
    assert "2 a port URL p2cfg cannot open as written" in helped


def test_attack_8_a_flash_only_field_has_one_reason_in_the_table_and_the_error(tmp_path) -> None:
    from click.testing import CliRunner

    from p2cfg.cli import cli

    image = tmp_path / "g.flash.yaml"
    runner = CliRunner()
    assert runner.invoke(cli, ["--port", URL, "robot", "pull", str(image)]).exit_code == 0
    text = image.read_text()
    assert "  GyroType: 0 " in text
    image.write_text(text.replace("  GyroType: 0 ", "  GyroType: 1 ", 1))
    got = runner.invoke(cli, ["--port", URL, "robot", "push", str(image)])
    assert got.exit_code == 1
    assert "not-settable (FLASH only: GYRO 58 does not set it)" in got.output
    assert "push incomplete: flash-only (no client command sets it; the vendor's cf tool does): GyroType" \
        in got.output
    assert "not used in a push" not in got.output
