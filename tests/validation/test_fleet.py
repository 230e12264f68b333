"""Across a fleet directory: FLASH images whose robot has no name file are flagged (a warning)."""

from __future__ import annotations

import shutil
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.resources import default_params_dir


def _pull(directory: Path, name: str) -> Path:
    image = directory / f"{name}.flash.yaml"
    result = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?name={name}&pace=0", "robot", "pull",
                                      str(image)])
    assert result.exit_code == 0, result.output
    return image


def test_image_without_name_file_is_a_warning(tmp_path: Path) -> None:
    shutil.copy(default_params_dir() / "p3dx-sh.yaml", tmp_path)
    image = _pull(tmp_path, "Rover")
    result = CliRunner().invoke(cli, ["validate", str(tmp_path)])
    assert result.exit_code == 0
    lines = result.output.splitlines()
    assert lines[0].startswith(f"{image}:") and ": warning: name: no name (override) file for robot 'Rover'" in lines[0]
    assert lines[-1] == "ok: 2 files valid (1 warning)"
    quiet = CliRunner().invoke(cli, ["validate", "--quiet", str(tmp_path)])
    assert quiet.exit_code == 0 and quiet.output == ""
    (tmp_path / "Rover.yaml").write_text("kind: robot-name\nname: Rover\n")
    again = CliRunner().invoke(cli, ["validate", str(tmp_path)])
    assert again.exit_code == 0 and again.output == "ok: 3 files valid\n"


def test_images_alone_are_not_flagged(tmp_path: Path) -> None:
    image = _pull(tmp_path, "Solo")
    result = CliRunner().invoke(cli, ["validate", str(image)])
    assert result.exit_code == 0 and result.output == "ok: 1 file valid\n"


def test_review_19_a_dated_backup_image_is_a_warning_and_a_rop_is_treated_the_same(tmp_path: Path) -> None:
    """Two images for one robot (a dated backup) warn, not fail; a .rop with that Name counts too."""
    image = _pull(tmp_path, "Twin")
    backup = tmp_path / "twin-2024.flash.yaml"
    shutil.copy(image, backup)
    rop = tmp_path / "twin.rop"
    convert = CliRunner().invoke(cli, ["robot", "convert", str(image), str(rop)])
    assert convert.exit_code == 0, convert.output
    result = CliRunner().invoke(cli, ["validate", str(tmp_path)])
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert sum("warning: name: another FLASH image for robot 'Twin'" in x for x in lines) == 1
    assert any(x.startswith(f"{rop}:3:6: warning: Name: another FLASH image for robot 'Twin'")
               for x in lines), lines
    assert lines[-1] == "ok: 3 files valid (3 warnings)"  # the third: the .rop is partial
