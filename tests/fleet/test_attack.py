"""Hostile tester, round 2: fleet argument checks (attack #5) and one image for two robots
spelt three ways (attack #9), and the directory a symlinked fleet file's paths are relative to."""

from __future__ import annotations

import math
import os
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg import fleet
from p2cfg.cli import cli
from p2cfg.errors import SettingError

SIM = "sim://{model}?name={name}&pace=0"


def _fleet_file(tmp_path: Path, images: list[tuple[str, str, str]]) -> Path:
    lines = ["kind: fleet", "defaults: {simulator: true}", "robots:"]
    for name, model, image in images:
        lines += [f"  - name: {name}", f'    port: "{SIM.format(model=model, name=name)}"']
        if image:
            lines.append(f"    image: {image}")
    path = tmp_path / "fleet.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


# ---------------------------------------------------------------- attack #9


def _one_image_three_ways(tmp_path: Path) -> tuple[Path, Path, bytes]:
    (tmp_path / "images").mkdir()
    (tmp_path / "imgs").symlink_to("images")
    shared = tmp_path / "images" / "shared.flash.yaml"
    runner = CliRunner()
    got = runner.invoke(cli, ["--port", SIM.format(model="p3dx-sh", name="Rover"), "robot", "pull",
                              str(shared)])
    assert got.exit_code == 0, got.output
    path = _fleet_file(tmp_path, [("Rover", "p3dx-sh", "images/shared.flash.yaml"),
                                  ("Scout", "amigo-sh", "imgs/shared.flash.yaml"),
                                  ("Third", "amigo-sh", str(shared))])
    return path, shared, shared.read_bytes()


def test_attack_9_one_image_by_symlink_and_absolute_path_is_a_validate_error(tmp_path: Path) -> None:
    path, _shared, _ = _one_image_three_ways(tmp_path)
    got = CliRunner().invoke(cli, ["validate", str(path)])
    assert got.exit_code == 1, got.output
    assert "robots[1].image: the image" in got.output and "robots[2].image: the image" in got.output
    assert got.output.count("is one file with the image of the robot on line 4") == 2


def test_attack_9_fleet_pull_refuses_one_image_for_two_robots_and_writes_nothing(tmp_path: Path) -> None:
    path, shared, before = _one_image_three_ways(tmp_path)
    got = CliRunner().invoke(cli, ["fleet", "pull", str(path)])
    assert got.exit_code != 0, got.output
    assert "is one file with the image" in got.output
    assert shared.read_bytes() == before  # the p3dx-sh's image, not an amigo-sh's
    assert sorted(os.listdir(shared.parent)) == ["shared.flash.yaml"]


def test_attack_9_api_pull_of_a_built_fleet_refuses_before_any_write(tmp_path: Path) -> None:
    from p2cfg.fileio import WriteRefused

    path, shared, before = _one_image_three_ways(tmp_path)
    good = _fleet_file(tmp_path, [("Rover", "p3dx-sh", ""), ("Scout", "amigo-sh", "")])
    built = fleet.load_fleet(good)  # validates; then the images are made one file by hand
    robots = [r.__class__(**{**r.__dict__, "image": img})
              for r, img in zip(built.robots, (shared, tmp_path / "imgs" / "shared.flash.yaml"),
                                strict=True)]
    with pytest.raises(WriteRefused, match="are one file"):
        fleet.pull(fleet.Fleet(built.path, robots))
    assert shared.read_bytes() == before


def test_attack_9_symlinked_fleet_file_resolves_against_the_real_files_directory(tmp_path: Path) -> None:
    real = tmp_path / "lab" / "sub"
    real.mkdir(parents=True)
    (tmp_path / "lab" / "img").mkdir()
    runner = CliRunner()
    flash = real / "a.flash.yaml"
    assert runner.invoke(cli, ["--port", "sim://p3dx-sh?pace=0&name=Aflash", "robot", "pull", str(flash)]).exit_code == 0
    (real / "fleet.yaml").write_text(
        "kind: fleet\ndefaults: {simulator: true}\nrobots:\n  - name: Aflash\n"
        '    port: "sim://p3dx-sh?flash=a.flash.yaml&pace=0"\n    image: ../img/Aflash.flash.yaml\n')
    link = tmp_path / "link.yaml"
    link.symlink_to(real / "fleet.yaml")
    got = runner.invoke(cli, ["validate", str(link)])
    assert got.exit_code == 0, got.output
    got = runner.invoke(cli, ["fleet", "pull", str(link)])
    assert got.exit_code == 0, got.output
    assert (tmp_path / "lab" / "img" / "Aflash.flash.yaml").is_file()
    assert fleet.load_fleet(link).robots[0].image.resolve() == (tmp_path / "lab" / "img" / "Aflash.flash.yaml")


# ---------------------------------------------------------------- attack #5


@pytest.fixture
def two(tmp_path: Path) -> Path:
    return _fleet_file(tmp_path, [("Good", "p3dx-sh", ""), ("Other", "p3dx-sh", "")])


@pytest.mark.parametrize("kwargs", [{"dry_run": "no"}, {"dry_run": ""}, {"dry_run": None},
                                    {"force": "no"}, {"only": 5}, {"only": [b"Good"]}])
def test_attack_5_fleet_push_refuses_a_wrong_argument_before_any_io(two: Path, kwargs: dict) -> None:
    name = next(iter(kwargs))
    with pytest.raises(SettingError, match=name):
        fleet.push(two, **kwargs)
    assert not (two.parent / "images").exists()


def test_attack_5_fleet_push_only_takes_one_name_as_text(two: Path) -> None:
    with pytest.raises(SettingError, match=r"no robot named 'Bad' in"):
        fleet.push(two, only="Bad", dry_run=True)
    result = fleet.push(two, only="Good", dry_run=True)
    assert [r.robot.name for r in result.robots] == ["Good"]


def test_attack_5_fleet_pull_refuses_force_no(two: Path) -> None:
    with pytest.raises(SettingError, match="force must be True or False, not 'no'"):
        fleet.pull(two, force="no")
    assert not (two.parent / "images").exists()


@pytest.mark.parametrize("kwargs", [{"timeout": "5"}, {"timeout": math.nan}, {"timeout": 10**400},
                                    {"jobs": 0}, {"jobs": 2.0}, {"baud_rates": [9600.0]},
                                    {"baud_rates": "9600"}, {"progress": 1}])
def test_attack_5_fleet_settings_are_checked_when_made(kwargs: dict) -> None:
    with pytest.raises(SettingError, match=next(iter(kwargs))):
        fleet.Settings(**kwargs)


def test_attack_5_fleet_settings_argument_must_be_settings(two: Path) -> None:
    with pytest.raises(SettingError, match="settings must be a p2cfg.fleet.Settings"):
        fleet.status(two, {"timeout": 1})


# ---------------------------------------------------------------- attack #8


def test_attack_8_fleet_audit_of_a_broken_flash_image_says_it_is_not_a_fleet_file(tmp_path: Path) -> None:
    image = tmp_path / "x.flash.yaml"
    image.write_text("kind: flash-image\n")
    got = CliRunner().invoke(cli, ["fleet", "audit", str(image)])
    assert got.exit_code != 0
    assert f"{image}: not a fleet file (kind: flash-image); expected kind: fleet" in got.output
    assert "missing required key" not in got.output


def test_attack_8_a_blank_fleet_port_is_said_in_words_by_validate(tmp_path: Path) -> None:
    path = tmp_path / "fleet.yaml"
    path.write_text('kind: fleet\nrobots:\n  - name: A\n    port: "  "\n')
    got = CliRunner().invoke(cli, ["validate", str(path)])
    assert got.exit_code == 1, got.output
    assert f"{path}:4:11: robots[0].port: the port is blank: no port URL" in got.output
    assert "\\u" not in got.output and "^[" not in got.output


def test_attack_8_a_blank_fleet_port_is_that_robots_invalid_state_in_words(tmp_path: Path) -> None:
    path = tmp_path / "fleet.yaml"
    path.write_text('kind: fleet\nrobots:\n  - name: A\n    port: "  "\n')
    got = CliRunner().invoke(cli, ["fleet", "status", str(path)])
    assert got.exit_code == 1, got.output
    assert "A: invalid\n  the port is blank: no port URL\n" in got.output
