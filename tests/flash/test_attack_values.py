"""Attack 4 on the values and one-verdict work: a FLASH image and a `.rop` are judged the
same by ``validate`` and by every command that reads them."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from p2cfg.cli import cli

DATA = Path(__file__).resolve().parents[1] / "data" / "rop"


def run(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def image(tmp_path: Path, edit) -> Path:
    """The factory .rop converted to an image, then ``edit(data)`` applied."""
    rop = tmp_path / "f.rop"
    shutil.copy(DATA / "p3at-factory.rop", rop)
    out = tmp_path / "f.flash.yaml"
    assert run("robot", "convert", str(rop), str(out)).exit_code == 0
    data = yaml.safe_load(out.read_text())
    edit(data)
    out.write_text(yaml.safe_dump(data, sort_keys=False, allow_unicode=True))
    return out


# ---------------------------------------------------------------- attack #2: rop comments


@pytest.mark.parametrize("comment", ["X\x1b[31mY", "café", "A\u202eB", "nb\xa0sp"])
def test_attack_2_a_rop_comment_that_is_not_printable_ascii_fails_validate_and_convert(tmp_path, comment):
    path = image(tmp_path, lambda d: d.setdefault("rop", {}).setdefault("comments", {}).update(Name=comment))
    result = run("validate", str(path))
    assert result.exit_code == 1
    assert "rop.comments.Name:" in result.stdout and "a .rop comment is printable ASCII" in result.stdout
    out = tmp_path / "out.rop"
    assert run("robot", "convert", str(path), str(out)).exit_code == 2
    assert not out.exists()


def test_attack_2_a_comment_of_several_lines_and_tabs_still_validates(tmp_path):
    path = image(tmp_path, lambda d: d.setdefault("rop", {}).setdefault("comments", {}).update(
        Name="first line\tx\nsecond line"))
    assert run("validate", str(path)).exit_code == 0
    out = tmp_path / "out.rop"
    assert run("robot", "convert", str(path), str(out)).exit_code == 0
    assert run("validate", str(out)).exit_code == 0


# ---------------------------------------------------------------- attack #3: 164.0 is not an integer


def _set(section: str, key: str, value):
    return lambda d: d[section].__setitem__(key, value)


@pytest.mark.parametrize("section, key", [("flash", "TicksMM"), ("rop", "values")])
def test_attack_3_a_float_in_an_integer_field_fails_validate_as_it_fails_convert(tmp_path, section, key):
    def edit(d):
        if section == "flash":
            d["flash"]["TicksMM"] = float(d["flash"]["TicksMM"])
        else:
            d["rop"]["values"]["FreeSpace"] = 0.0

    path = image(tmp_path, edit)
    result = run("validate", str(path))
    assert result.exit_code == 1
    assert "is not an integer (a FLASH value is a whole number; write " in result.stdout
    out = tmp_path / "out.rop"
    converted = run("robot", "convert", str(path), str(out))
    assert converted.exit_code == 2 and not out.exists()
    assert "is not an integer" in converted.stderr


def test_attack_3_sim_flash_and_validate_agree_on_a_float(tmp_path):
    path = image(tmp_path, lambda d: d["flash"].__setitem__("TicksMM", 164.0))
    assert run("validate", str(path)).exit_code == 1
    sim = run("--port", f"sim://p3at-sh?flash={path}", "robot", "show")
    assert sim.exit_code != 0
    assert "164.0 is not an integer" in sim.output


# ---------------------------------------------------------------- attack #4: a key in another case


def _case_rop(tmp_path: Path) -> Path:
    path = tmp_path / "case.rop"
    path.write_text((DATA / "p3at-factory.rop").read_text().replace("\nTicks/mm ", "\nticks/MM ", 1))
    assert "\nticks/MM " in path.read_text()
    return path


def test_attack_4_a_key_in_another_case_is_accepted_everywhere_with_a_warning_in_validate(tmp_path):
    path = _case_rop(tmp_path)
    result = run("validate", str(path))
    assert result.exit_code == 0
    assert (f"{path}:5:1: warning: ticks/MM: spelled differently from the vendor's 'Ticks/mm': ArConfig "
            "matches keys without regard to case, so it reads the same; p2cfg params set on this key "
            "writes the vendor's spelling") in result.stdout
    out = tmp_path / "c.flash.yaml"
    converted = run("robot", "convert", str(path), str(out))
    assert converted.exit_code == 0, converted.output
    assert yaml.safe_load(out.read_text())["flash"]["TicksMM"] == 164
    named = run("name", "--image", str(path))
    assert named.exit_code == 0, named.output
    assert named.stdout.strip() == "Pioneer3AT"


def test_attack_4_params_set_writes_the_vendor_spelling_as_the_hint_says(tmp_path):
    path = _case_rop(tmp_path)
    assert run("params", "set", str(path), "Ticks/mm=165").exit_code == 0
    lines = path.read_text().splitlines()
    assert lines[4].startswith("Ticks/mm 165 ") and lines[4].index(";") == 25
    result = run("validate", str(path))
    assert result.exit_code == 0 and "warning" not in result.stdout
