"""Review e9d1daf: `.rop` values that cannot round-trip are refused where they enter, and
`.rop` reading problems are named by the file's own bytes, once per cause."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.flash.keys import rop_keys
from p2cfg.flash.rop import build, parse

DATA = Path(__file__).resolve().parents[1] / "data" / "rop"


def run(*args: str, port: str | None = None):
    argv = (["--port", port] if port else []) + ["--timeout", "5"] + list(args)
    return CliRunner().invoke(cli, argv, catch_exceptions=False)


def copy(tmp_path: Path, name: str = "p3at-factory.rop") -> Path:
    target = tmp_path / name
    shutil.copy(DATA / name, target)
    return target


# ---------------------------------------------------------------- #5: one rule for .rop strings

BAD_NAMES = ["A;B", "A  B", " AB", "AB "]


@pytest.mark.parametrize("name", BAD_NAMES)
def test_review_05_every_rop_string_key_refuses_what_would_not_read_back(name):
    for key, spec in rop_keys().items():
        if spec.kind == "string":
            assert spec.check(name) is not None, key
    with pytest.raises(Exception, match="not allowed"):
        build({"Name": name})


def test_review_05_a_good_name_reads_back_as_written():
    for name in ["A B", "Rover-2", "x" * 19, "a#b", "~!"]:
        assert parse(build({"Name": name})).values["Name"] == name


@pytest.mark.parametrize("name", ["A;B", "A  B", "A;"])  # KEY=VALUE: the value is stripped
def test_review_05_params_set_refuses_and_leaves_the_file(tmp_path, name):
    rop = copy(tmp_path)
    before = rop.read_bytes()
    result = run("params", "set", str(rop), f"Name={name}")
    assert result.exit_code != 0
    assert "without ';'" in result.stderr and "doubled spaces" in result.stderr
    assert rop.read_bytes() == before


def test_review_05_name_image_refuses_before_the_override_file_is_written(tmp_path):
    rop = copy(tmp_path)
    pdir = tmp_path / "np"
    pdir.mkdir()
    result = run("name", "A;B", "--image", str(rop), "--params-dir", str(pdir))
    assert result.exit_code != 0 and "without ';'" in result.stderr
    assert list(pdir.iterdir()) == []
    assert rop.read_bytes() == (DATA / "p3at-factory.rop").read_bytes()


def test_review_05_robot_pull_of_a_robot_named_with_a_semicolon_leaves_name_out(tmp_path):
    out = tmp_path / "x.rop"
    result = run("robot", "pull", str(out), port="sim://p3dx-sh?name=A%3BB")
    assert "Name: the robot reported Name 'A;B'" in result.stdout
    assert not any(line.startswith("Name") for line in out.read_text().splitlines())


def test_review_05_convert_refuses_an_image_name_the_rop_cannot_hold(tmp_path):
    image = tmp_path / "x.flash.yaml"
    assert run("robot", "pull", str(image), port="sim://p3dx-sh?name=A%3BB").exit_code == 0
    out = tmp_path / "y.rop"
    result = run("robot", "convert", str(image), str(out))
    said = " ".join((result.stdout + result.stderr).split())
    assert "'A;B' is not allowed: a .rop string holds printable ASCII only, without ';'" in said
    # refused, or the key left out with that reason: never written as something else
    assert not out.exists() or "Name" not in parse(out.read_text()).values


def test_review_05_a_doubled_space_in_a_file_is_an_error():
    text = (DATA / "p3at-factory.rop").read_text().replace(
        "Name Pioneer3AT          ;", "Name Pioneer  3AT       ;")
    rop = parse(text)
    assert [(p.line, p.code) for p in rop.errors] == [(3, "type")]
    assert "Name" not in rop.values


# ---------------------------------------------------------------- #22: sonar ping sequences


@pytest.mark.parametrize("value", ["99999999", "00000000", "123456789", "10", "9"])
def test_review_22_sonar_sequences_refuse_digits_that_mean_nothing(tmp_path, value):
    rop = copy(tmp_path)
    result = run("params", "set", str(rop), f"Sonar2={value}")
    assert result.exit_code != 0
    assert "a ping sequence is 0 (the array is off) or 1 to 8 disc numbers" in result.stderr


@pytest.mark.parametrize("value", ["0", "1", "12345678", "8642", "1111"])
def test_review_22_sonar_sequences_that_mean_something_are_kept(tmp_path, value):
    rop = copy(tmp_path)
    assert run("params", "set", str(rop), f"Sonar2={value}").exit_code == 0
    assert parse(rop.read_text()).values["Sonar2"] == value


def test_review_22_a_long_digit_string_is_not_called_not_a_digit_string():
    bad = rop_keys()["frontIRs"].check("1" * 200)
    assert bad is not None and "not a digit string" not in bad
    assert "1 to 16 digits" in bad and len(bad) < 200


# ---------------------------------------------------------------- #34: the file's bytes, named


def _with_name(tmp_path: Path, raw: bytes, prefix: bytes = b"") -> Path:
    text = (DATA / "p3at-factory.rop").read_bytes()
    path = tmp_path / "bad.rop"
    path.write_bytes(prefix + text.replace(b"Name Pioneer3AT ", b"Name " + raw))
    return path


def test_review_34_a_bom_is_named_and_type_is_not_missing(tmp_path):
    path = _with_name(tmp_path, b"Pioneer3AT ", prefix=b"\xef\xbb\xbf")
    result = run("validate", str(path))
    assert result.exit_code == 1
    assert result.stdout.splitlines()[0] == (
        f"{path}:1:1: a UTF-8 byte-order mark (bytes 0xEF 0xBB 0xBF, as Windows Notepad writes) "
        "starts the file: .rop files are printable ASCII")
    assert "missing" not in result.stdout and "U+00EF" not in result.stdout


@pytest.mark.parametrize(("raw", "words"), [
    (b"Pione\xc2\xa0r3AT", "non-ASCII bytes 0xC2 0xA0 (UTF-8 for U+00A0)"),
    (b"Pione\xe2\x80\xa8r3AT", "non-ASCII bytes 0xE2 0x80 0xA8 (UTF-8 for U+2028)"),
    (b"Pione\xe9r3AT ", "non-ASCII byte 0xE9 (not UTF-8)"),
])
def test_review_34_the_same_words_in_every_command_and_the_key_is_not_missing(tmp_path, raw, words):
    path = _with_name(tmp_path, raw)
    message = f"{words}: .rop files are printable ASCII"
    checked = run("validate", str(path))
    assert f"{path}:3:11: {message}" in checked.stdout.splitlines()
    assert "partial" not in checked.stdout and "U+DC" not in checked.stdout
    renamed = run("name", "New1", "--image", str(path), "--params-dir", str(tmp_path))
    assert renamed.exit_code != 0 and message in renamed.stderr and "U+DC" not in renamed.stderr


def test_review_34_fleet_pull_names_the_byte_as_validate_does(tmp_path):
    _with_name(tmp_path, b"Pione\xe9r3AT ")
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("kind: fleet\ndefaults: {simulator: true}\nrobots:\n  - name: Rover\n"
                     '    port: "sim://p3at-sh?name=Rover"\n    image: bad.rop\n')
    result = run("fleet", "pull", str(fleet))
    text = result.stdout + result.stderr
    assert "U+DC" not in text and "U+00E9" not in text
    assert "non-ASCII byte 0xE9 (not UTF-8): .rop files are printable ASCII" in text


# ---------------------------------------------------------------- #47: one warning per cause


def test_review_47_crlf_is_one_warning_for_the_file(tmp_path):
    path = tmp_path / "crlf.rop"
    path.write_bytes((DATA / "p3at-factory.rop").read_bytes().replace(b"\n", b"\r\n"))
    lines = (DATA / "p3at-factory.rop").read_text().count("\n")
    doc = json.loads(run("validate", "-o", "json", str(path)).stdout)
    crlf = [p for p in doc["problems"] if p["code"] == "crlf"] if "problems" in doc else [
        p for f in doc["files"] for p in f["problems"] if p["code"] == "crlf"]
    assert len(crlf) == 1
    assert crlf[0]["message"] == f"CR LF line ends ({lines} of {lines} lines); the vendor's files use LF"
    assert parse(path.read_bytes().decode()).values == parse((DATA / "p3at-factory.rop").read_text()).values


# ---------------------------------------------------------------- #37: patterns in words, one exit code


@pytest.mark.parametrize("name", ["c.flash.yaml", "c.rop"])
def test_review_37_pull_says_the_pattern_in_words_and_exits_1_for_both_formats(tmp_path, name):
    result = run("robot", "pull", str(tmp_path / name), port="sim://p3dx-sh?name=A%1bB")
    assert result.exit_code == 1
    assert "does not match" not in result.stderr and "(?!" not in result.stderr
    assert ("flash.Name: 'A\\x1bB' is not allowed here: the controller holds printable ASCII only"
            in result.stderr)


def test_review_37_every_pattern_in_the_schemas_has_words():
    from p2cfg.validation.messages import pattern_words

    schemas = Path(__file__).resolve().parents[2] / "schemas"
    missing = []

    def walk(node, where):
        if isinstance(node, dict):
            if isinstance(node.get("pattern"), str) and not pattern_words(node):
                missing.append(where)
            for k, v in node.items():
                walk(v, f"{where}/{k}")
        elif isinstance(node, list):
            for i, v in enumerate(node):
                walk(v, f"{where}/{i}")

    for path in sorted(schemas.glob("*.json")):
        walk(json.loads(path.read_text()), path.name)
    assert missing == []


# ---------------------------------------------------------------- #45: "(unset)"


def test_review_45_name_of_a_rop_without_name_says_unset(tmp_path):
    path = tmp_path / "non.rop"
    path.write_text("".join(line for line in (DATA / "p3at-factory.rop").read_text().splitlines(True)
                            if not line.startswith("Name ")))
    shown = run("name", "--image", str(path))
    assert shown.exit_code == 0 and shown.stdout == "" and "no Name (unset)" in shown.stderr
    (tmp_path / "np").mkdir()
    renamed = run("name", "New1", "--image", str(path), "--params-dir", str(tmp_path / "np"))
    assert renamed.exit_code == 0, renamed.stderr
    assert f"image {path}: Name (unset) -> 'New1'" in renamed.stdout.splitlines()
    assert "None" not in renamed.stdout


def test_review_45_calibration_writes_say_unset_for_a_key_the_file_lacked(tmp_path):
    from p2cfg.calibrate import write_image_values

    path = tmp_path / "nt.rop"
    path.write_text("".join(line for line in (DATA / "p3at-factory.rop").read_text().splitlines(True)
                            if not line.startswith("Ticks/mm ")))
    assert write_image_values(str(path), {"TicksMM": 124}) == [f"{path}: Ticks/mm (unset) -> 124"]
