"""Hostile tester, round 2: ``p2cfg sim --count N --name NAME`` names that the controller's
19 characters would cut into one name (attack #4)."""

from __future__ import annotations

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.cli.sim import _make_robots


@pytest.mark.parametrize(("count", "name", "most"), [(3, "ABCDEFGHIJKLMNOPQRS", 17),
                                                     (12, "ABCDEFGHIJKLMNOPQ", 16)])
def test_attack_4_count_with_a_name_too_long_for_its_suffix_is_a_usage_error(count: int, name: str,
                                                                             most: int) -> None:
    got = CliRunner().invoke(cli, ["sim", "--listen", "127.0.0.1:0", "--count", str(count), "--name", name])
    assert got.exit_code == 2, got.output
    assert f"Invalid value for --name: with --count {count} the robots are named {name}-1 ... " \
           f"{name}-{count}, but a robot name has at most 19 characters: give a name of at most " \
           f"{most}" in got.output


def _robots(count: int, name: str, notes: list[str]) -> list[str]:
    robots = _make_robots("p3dx-sh", count, name=name, flash=None, faults=[], seed=0, trace=None,
                          keep_working=False, physics=None, truth=None, log=notes.append)
    return [r.working["Name"] for r in robots]


def test_attack_4_the_longest_name_that_fits_gives_distinct_robots() -> None:
    notes: list[str] = []
    assert _robots(12, "ABCDEFGHIJKLMNOP", notes) == [f"ABCDEFGHIJKLMNOP-{i}" for i in range(1, 13)]
    assert notes == []


def test_attack_4_one_robots_long_name_is_cut_and_said() -> None:
    notes: list[str] = []
    assert _robots(1, "ABCDEFGHIJKLMNOPQRSTUV", notes) == ["ABCDEFGHIJKLMNOPQRS"]
    assert notes == ["the name 'ABCDEFGHIJKLMNOPQRSTUV' is 22 characters; the controller holds 19: "
                     "the robot is named 'ABCDEFGHIJKLMNOPQRS'"]


def test_attack_8_an_amigo_sh_image_not_a_amigo_sh_image(tmp_path) -> None:
    image = tmp_path / "am.flash.yaml"
    runner = CliRunner()
    assert runner.invoke(cli, ["--port", "sim://amigo-sh?pace=0", "robot", "pull", str(image)]).exit_code == 0
    got = runner.invoke(cli, ["sim", "--model", "p3dx-sh", "--flash", str(image)])
    assert got.exit_code == 2, got.output
    assert f"{image} is an amigo-sh image (its SubType), but the model asked for is p3dx-sh" in got.output
