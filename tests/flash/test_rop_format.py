"""The .rop reader and writer: grammar, line/col of every problem, byte-exact round trips."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from p2cfg.errors import ParamFileError, SettingError
from p2cfg.flash import _parse_text as parse_image_text
from p2cfg.flash import field_specs, image_from_data, image_problems, vendor_step
from p2cfg.flash.convert import image_text_from_rop, rop_from_config, rop_text_from_image
from p2cfg.flash.keys import lookup, rop_keys
from p2cfg.flash.rop import apply, build, parse, read_rop, read_valid, render, render_line

from .spec_table import rows

DATA = Path(__file__).resolve().parents[1] / "data" / "rop"
GOLDEN = ["p3at-factory.rop", "p3at-tuned.rop", "p3at-partial.rop"]


def golden(name: str) -> str:
    return (DATA / name).read_text(encoding="ascii")


# ---------------------------------------------------------------- the key table


def test_the_table_has_every_key_of_the_format_in_file_order():
    facts = json.loads((DATA / "spec-keys.json").read_text())
    assert [f["key"] for f in facts] == list(rop_keys())
    assert len(rop_keys()) == 109


def test_the_table_matches_our_copy_of_the_formats_facts():
    specs = field_specs()
    for f in json.loads((DATA / "spec-keys.json").read_text()):
        k = rop_keys()[f["key"]]
        assert ([k.minimum, k.maximum] if k.minimum is not None else None) == f["range"], k.key
        assert k.config == f["config"], k.key
        if f["command"] is not None and k.config is not None:
            assert specs[k.config].command == f["command"], k.key
        if k.config is not None:
            assert k.config in specs


def test_our_copy_of_the_facts_is_the_format_descriptions_table(shared_dir):
    text = (shared_dir / "spec" / "rop-format.md").read_text()
    assert rows(text) == json.loads((DATA / "spec-keys.json").read_text())


def test_bumpstall_flash_encoding_is_not_the_command_argument_order():
    spec = rop_keys()["BumpStall"]
    # FLASH: 0 both, 1 rear, 2 front, 3 disabled; BUMPSTALL #44: 0 none, 1 front, 2 rear, 3 both
    assert [spec.bumpstall_arg(v) for v in (0, 1, 2, 3)] == [3, 2, 1, 0]
    assert spec.command == 44 and spec.config is None and not spec.settable
    from p2cfg.commandtable import BY_NUMBER

    assert "0 none, 1 front, 2 rear, 3 both" in BY_NUMBER[44].meaning
    with pytest.raises(SettingError):
        spec.bumpstall_arg(4)


def test_keys_match_without_regard_to_case_and_config_names_are_aliases():
    assert lookup("TICKS/MM").key == lookup("TicksMM").key == "Ticks/mm"
    assert lookup("TransVelMax").key == "transVelMax"
    assert lookup("gyrocw").key == "gyroCW"
    assert lookup("RotAccel").key == "RotAcc" and lookup("SerialNumber").key == "SerNum"
    with pytest.raises(SettingError, match="did you mean RevCount"):
        lookup("RevCont")
    folded = [k.lower() for k in rop_keys()]
    assert len(folded) == len(set(folded))


# ---------------------------------------------------------------- round trips


@pytest.mark.parametrize("name", GOLDEN)
def test_golden_files_parse_without_errors_and_render_byte_identical(name):
    text = golden(name)
    rop = parse(text, name)
    assert rop.errors == []
    assert render(rop.entries) == text


@pytest.mark.parametrize("name", GOLDEN)
def test_rop_to_image_and_back_is_byte_identical(name):
    rop = read_rop(DATA / name)
    image_text = image_text_from_rop(rop)
    data = parse_image_text(image_text)
    assert image_problems(data) == []
    assert rop_text_from_image(image_from_data(data)) == golden(name)


def test_the_factory_file_has_the_documented_values_and_layout():
    text = golden("p3at-factory.rop")
    rop = parse(text)
    v = rop.values
    assert (v["Ticks/mm"], v["RevCount"], v["DriftFactor"], v["HasGyro"]) == (164, 32550, 30, 2)
    assert (v["gyroCW"], v["GyroCCW"], v["SipCycle"], v["WatchDog"]) == (940, 950, 100, 2000)
    assert (v["Sonar1"], v["transVelMax"], v["RotVelMax"]) == ("12345678", 750, 100)
    assert not rop.partial and text.isascii() and "\r" not in text and text.endswith("\n")
    assert "Ticks/mm 164             ; range [0, 200],  Ticks/mm (max 200)\n" in text
    assert ("HostBaud 0               ; range [0, 4],  HostBaud (0=9.6K, 1=19.2K, 2=38.4K\n"
            "                         ; 3=57.6K 4=115K)\n") in text
    for line in text.splitlines():
        head = line.split(";")[0]
        assert line.index(";") == 25 or (len(head) >= 26 and head.endswith(" ")), line


def test_the_tuned_file_differs_where_the_lab_tuned():
    a, b = parse(golden("p3at-factory.rop")).values, parse(golden("p3at-tuned.rop")).values
    changed = {k for k in a if a[k] != b[k]}
    assert changed == {"SubType", "RevCount", "DriftFactor", "RotVelMax", "transVelMax",
                       "RotKp", "RotKv", "RotKi", "TransKp", "TransKv", "TransKi"}


def test_render_line_pads_to_column_26_or_one_space():
    assert render_line("RevCount", "5", ["x"]) == "RevCount 5               ; x\n"
    assert render_line("TicksPer90Deg1", "1234567890", ["x"]) == "TicksPer90Deg1 1234567890 ; x\n"
    assert render_line("Name", "a", ["one", "two"]) == "Name a                   ; one\n" + " " * 25 + "; two\n"
    assert render_line("Name", "a") == "Name a\n"


@settings(max_examples=60, deadline=None)
@given(st.data())
def test_any_valid_values_render_and_parse_back(data):
    values = {}
    for key, spec in rop_keys().items():
        if not data.draw(st.booleans()):
            continue
        if spec.kind == "integer":
            values[key] = data.draw(st.integers(spec.minimum, spec.maximum))
        else:  # any text the key's own pattern allows (the one rule for .rop strings)
            limit = spec.max_length or 64
            values[key] = data.draw(st.from_regex(spec.pattern or "", fullmatch=True)
                                    .filter(lambda s, n=limit: len(s) <= n))
    if not values:
        return
    text = build(values)
    rop = parse(text)
    assert rop.errors == [] and rop.values == {k: values[k] for k in rop_keys() if k in values}
    assert render(rop.entries) == text


# ---------------------------------------------------------------- grammar problems


def problems(text: str) -> list[tuple[int, int, str, str, str]]:
    return [(p.line, p.column, p.dotted, p.code, p.severity) for p in parse(text).problems
            if p.code != "partial"]


def test_each_grammar_rule_is_reported_at_its_line_and_column():
    text = ("Type Pioneer             ; robot type\n"
            "ticks/mm 300             ; range [0, 200],  x\n"     # out of range (any case)
            "Foo 1                    ; unknown\n"
            "                         ; its continuation is not another error\n"
            "RevCount abc             ; range [0, 65535],  x\n"   # not an integer
            "TYPE Other               ; duplicate\n"
            "Section Pioneer\n"
            "  ; broken\n"
            "Name \xe9t\xe9\n"
            "SipCycle                 ; no value\n"
            "TicksMM 5\n"
            "Sonar1 12a               ; bad digits\n")
    assert problems(text) == [
        (2, 1, "ticks/mm", "key-spelling", "warning"),  # accepted, as ArConfig does (attack #4)
        (2, 10, "ticks/mm", "range", "error"),
        (3, 1, "Foo", "unknown-key", "error"),
        (5, 10, "RevCount", "type", "error"),
        (6, 1, "TYPE", "duplicate-key", "error"),
        (7, 1, "Section", "not-rop", "error"),
        (8, 3, "Section", "continuation", "error"),
        (9, 6, "", "not-ascii", "error"),
        (10, 10, "SipCycle", "no-value", "error"),
        (11, 1, "TicksMM", "unknown-key", "error"),
        (12, 8, "Sonar1", "type", "error"),
    ]
    msgs = {p.code: p.message for p in parse(text).problems}
    assert msgs["range"] == "300 is outside range [0, 200]"
    assert msgs["duplicate-key"] == "duplicate key (first on line 1)"
    assert "'Ticks/mm'" in [p.message for p in parse(text).problems if p.line == 11][0]


def test_a_broken_continuation_line_says_where_the_semicolon_should_be():
    text = "HostBaud 0               ; range [0, 4],  HostBaud\n" + " " * 20 + "; rest\n"
    (p,) = [p for p in parse(text).problems if p.code == "continuation"]
    assert (p.line, p.column, p.dotted) == (2, 21, "HostBaud")
    assert "column 26" in p.message
    assert problems("; alone\nName a\n") == [(1, 1, "", "comment-line", "warning")]
    assert [q.code for q in parse("   ; first\n").problems][:1] == ["continuation"]


def test_layout_line_ends_and_missing_keys_are_warnings():
    text = "RevCount 5    ; range [0, 65535],  x\r\nName a                   ; n\n\nDriftFactor 1"
    got = problems(text)
    assert got == [(1, 15, "RevCount", "layout", "warning"), (1, 37, "", "crlf", "warning"),
                   (3, 1, "", "empty-line", "warning"), (4, 14, "", "no-newline", "warning")]
    (partial,) = [p for p in parse(text).problems if p.code == "partial"]
    assert partial.severity == "warning" and "106 of 109 keys missing" in partial.message
    assert "not documented" in partial.message


def test_a_comment_range_that_disagrees_with_the_table_is_a_warning():
    (p,) = problems("RevCount 5               ; range [0, 100],  x\n")
    assert p == (1, 10, "RevCount", "comment-range", "warning")


def test_an_empty_file_is_an_error():
    assert [p.code for p in parse("").problems] == ["empty"]


# ---------------------------------------------------------------- editing


@pytest.mark.parametrize(("key", "value", "line"), [
    ("RevCount", 29500, "RevCount 29500           ; range [0, 65535],  Encoder ticks per 180 degree turn"),
    ("DriftFactor", -120, "DriftFactor -120         ; range [-32768, 32767],  Left wheel drift, 1/8192 steps"),
    ("Name", "Scout 2", "Name Scout 2             ; Robot name (max 19 chars)"),
    ("TicksMM", 150, "Ticks/mm 150             ; range [0, 200],  Ticks/mm (max 200)"),
    ("hostbaud", 4, "HostBaud 4               ; range [0, 4],  HostBaud (0=9.6K, 1=19.2K, 2=38.4K"),
    ("frontIRs", "1234567812345678", "frontIRs 1234567812345678 ; Front IRs at bumper positions"),
    ("Name", "A-very-long-name-19", "Name A-very-long-name-19 ; Robot name (max 19 chars)"),
])
def test_an_edit_changes_only_that_values_bytes_and_keeps_the_column(key, value, line):
    text = golden("p3at-factory.rop")
    new = apply(parse(text), {key: value})
    old_lines, new_lines = text.split("\n"), new.split("\n")
    changed = [i for i, (a, b) in enumerate(zip(old_lines, new_lines, strict=True)) if a != b]
    assert len(changed) == 1 and new_lines[changed[0]] == line
    assert parse(new).errors == []


def test_an_edit_of_a_missing_key_inserts_it_in_file_order():
    text = golden("p3at-partial.rop")
    new = apply(parse(text), {"SipCycle": 50, "SerNum": "X1"})
    keys = [e.key for e in parse(new).entries]
    assert keys == [k for k in rop_keys() if k in keys]
    assert "SipCycle 50              ; range [1, 1000],  SIP cycle, ms\n" in new


def test_an_invalid_edit_raises_and_a_file_with_errors_is_not_edited():
    rop = parse(golden("p3at-factory.rop"))
    with pytest.raises(SettingError, match=r"outside range \[0, 200\]"):
        apply(rop, {"Ticks/mm": 201})
    with pytest.raises(SettingError, match="not a .rop key"):
        apply(rop, {"Nope": 1})
    with pytest.raises(ParamFileError, match="cannot edit"):
        apply(parse("Foo 1\n"), {"Name": "x"})


def test_read_valid_raises_with_the_position_of_the_first_error(tmp_path):
    path = tmp_path / "bad.rop"
    path.write_text("Name ok\nRevCount -1\n")
    with pytest.raises(ParamFileError) as err:
        read_valid(path)
    assert (err.value.line, err.value.column) == (2, 10)


# ---------------------------------------------------------------- from CONFIG values


def config_values() -> dict:
    from p2cfg.sim.models import flash_defaults, model_spec

    values = flash_defaults(model_spec("p3at-sh"))
    values.update(TicksMM=164, GyroCW=940, GyroCCW=950)
    return values


def test_a_pull_without_a_base_writes_only_what_the_robot_reported():
    pull = rop_from_config(config_values())
    rop = parse(pull.text)
    assert rop.errors == [] and set(pull.sources.values()) == {"robot"}
    assert rop.values["Ticks/mm"] == 164 and rop.values["Name"] == "p2cfg-sim"
    assert "FreeSpace" not in rop.values and "CONFIG does not carry it" in pull.missing["FreeSpace"]
    assert set(pull.missing) | set(pull.sources) == set(rop_keys())
    assert all(rop_keys()[k].config is not None for k in pull.sources)


def test_a_pull_with_a_base_keeps_the_other_keys_from_it():
    base = parse(golden("p3at-tuned.rop"))
    pull = rop_from_config(config_values(), base=base)
    rop = parse(pull.text)
    assert not pull.missing and rop.errors == []
    assert pull.sources["FreeSpace"] == "base" and pull.sources["Ticks/mm"] == "robot"
    assert rop.values["Sonar1"] == "12345678" and rop.values["RevCount"] == 16570
    # the base's comments and spelling are kept
    assert "Name p2cfg-sim           ; Robot name (max 19 chars)\n" in pull.text


def test_a_reported_value_outside_the_rop_range_is_left_out_and_said_why():
    values = config_values()
    values["SipCycle"] = 0
    pull = rop_from_config(values)
    assert "SipCycle" not in parse(pull.text).values
    assert pull.missing["SipCycle"] == "the robot reported SipCycle 0: 0 is outside range [1, 1000]"


# ---------------------------------------------------------------- the vendor step


def test_the_vendor_step_names_the_documented_commands_and_the_port():
    text = vendor_step("rover.rop", port="/dev/ttyUSB0")
    assert text.splitlines()[:3] == [
        "Vendor step (p2cfg never writes FLASH): apply rover.rop with ARCOScf:",
        "  ARCOScf -rp /dev/ttyUSB0    then, in its menu:  r rover.rop  and  save",
        "  or in batch mode:  ARCOScf -rp /dev/ttyUSB0 -r rover.rop -b",
    ]
    assert "p2cfg --port /dev/ttyUSB0 robot show --diff rover.rop" in text
    assert "partial" not in text


def test_the_vendor_step_for_a_network_port_and_a_partial_file():
    text = vendor_step("x.rop", port="socket://127.0.0.1:8101", have=13)
    assert "ARCOScf -rp PORT -r x.rop -b" in text and "(PORT: the robot's serial port" in text
    assert "This file has 13 of 109 keys." in text and "not documented" in text


@settings(max_examples=150, deadline=None)
@given(st.text(alphabet=st.characters(max_codepoint=300), max_size=400))
def test_any_text_parses_to_problems_never_an_exception(text):
    rop = parse(text, "fuzz.rop")
    for p in rop.problems:
        assert p.line >= 1 and p.column >= 1 and p.message
    if not rop.errors:
        assert parse(render(rop.entries)).values == rop.values


def test_a_fifo_or_directory_is_refused_without_blocking(tmp_path):
    import os

    fifo = tmp_path / "pipe.rop"
    os.mkfifo(fifo)
    with pytest.raises(ParamFileError, match="not a regular file"):
        read_rop(fifo)
    with pytest.raises(ParamFileError, match="not a regular file"):
        read_rop(tmp_path)
