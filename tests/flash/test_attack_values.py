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


# ---------------------------------------------------------------- attack #6: CR-only line ends


@pytest.mark.parametrize("every", [True, False])
def test_attack_6_cr_only_line_ends_are_one_problem_named_so(tmp_path, every):
    text = (DATA / "p3at-factory.rop").read_text()
    lines = text.count("\n")
    text = text.replace("\n", "\r") if every else text.replace("\n", "\r", 1)
    path = tmp_path / "cr.rop"
    path.write_bytes(text.encode())
    result = run("validate", str(path))
    assert result.exit_code == 1
    column = text.index("\r") + 1
    assert result.stdout == (
        f"{path}:1:{column}: CR-only line ends (old Mac; {lines if every else 1} of {lines} lines): the "
        "vendor's files use LF (mac2unix or an editor converts the file)\n1 problem in 1 file (1 checked)\n")


# ---------------------------------------------------------------- attack #9: --base is a .rop


def test_attack_9_pull_base_that_is_no_rop_is_named_so(tmp_path):
    img = image(tmp_path, lambda d: None)
    out = tmp_path / "pulled.rop"
    result = run("--port", "sim://p3at-sh", "robot", "pull", str(out), "--base", str(img))
    assert result.exit_code == 2
    assert (f"--base must be a .rop file (the vendor tool's, whose keys CONFIG does not carry are kept); "
            f"'{img}' is not one") in result.stderr
    assert "unknown key" not in result.stderr
    assert not out.exists()


# ---------------------------------------------------------------- attack #10: a .rop's SubType


def test_attack_10_fleet_audit_reads_the_subclass_of_a_rop_image(tmp_path):
    shutil.copy(DATA / "p3at-factory.rop", tmp_path / "img.rop")
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("kind: fleet\nversion: 1\nrobots:\n  - name: Robo\n    port: \"sim://p3at-sh?name=Zed\"\n"
                     "    image: img.rop\n    simulator: true\n")
    result = run("fleet", "audit", str(fleet))
    assert "the robot on this port is 'Zed', not 'Robo'" in result.output
    assert "names no subclass" not in result.output
    assert "the parameter files were not checked" not in result.output


# ---------------------------------------------------------------- attack #11: a string as typed


@pytest.mark.parametrize("typed, message", [
    (" AB", "Name: ' AB' is not allowed: a .rop string holds printable ASCII only"),
    ("AB ", "Name: 'AB ' is not allowed: a .rop string holds printable ASCII only"),
    ("", "Name: empty: a .rop value needs at least one character; nothing written"),
])
def test_attack_11_params_set_takes_a_rop_string_as_typed(tmp_path, typed, message):
    path = tmp_path / "x.rop"
    shutil.copy(DATA / "p3at-factory.rop", path)
    before = path.read_bytes()
    result = run("params", "set", str(path), f"Name={typed}")
    assert result.exit_code == 1
    assert f"refused: {message}" in result.stderr
    assert path.read_bytes() == before


def test_attack_11_an_integer_may_still_have_spaces_around_it(tmp_path):
    path = tmp_path / "x.rop"
    shutil.copy(DATA / "p3at-factory.rop", path)
    assert run("params", "set", str(path), "Ticks/mm= 165", "Name=A B").exit_code == 0
    assert "\nTicks/mm 165 " in path.read_text() and "\nName A B " in path.read_text()
