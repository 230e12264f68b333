"""Review e9d1daf: a write keeps what the old file held; p2cfg reads every image it writes."""

from __future__ import annotations

import json

from .test_rop_cli import DATA, copy, run

P3AT = "sim://p3at-sh?name=Rover&pace=0"
#: the robots the test .rop files were written for (same subclass and serial: a base of
#: another robot is refused by the write guard)
TUNED_ROBOT = "sim://p3atiw-sh?name=Rover&serial=3AT0412&pace=0"
FACTORY_ROBOT = "sim://p3at-sh?name=Rover&serial=3AT0412&pace=0"


def test_review_16_pull_with_a_base_says_which_robot_values_could_not_be_written(tmp_path):
    """The robot's GyroCW 0 cannot go in a .rop: the base's 940 is kept, and the report says so."""
    out = tmp_path / "pb.rop"
    base = DATA / "p3at-tuned.rop"
    result = run("robot", "pull", str(out), "--base", str(base), port=TUNED_ROBOT)
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert "  gyroCW            940          base: the robot's value cannot be written" in lines
    why = "  gyroCW: the robot reported GyroCW 0: 0 is outside range [1, 2000]; the file keeps 940"
    assert why in lines, result.output
    assert any(x.startswith("not the robot's values (2 keys") for x in lines)
    doc = json.loads(run("robot", "pull", str(tmp_path / "j.rop"), "--base", str(base), "-o", "json",
                         port=TUNED_ROBOT).output)
    assert set(doc["not_written"]) == {"gyroCW", "GyroCCW"}
    assert doc["not_written"]["gyroCW"].startswith("the robot reported GyroCW 0: 0 is outside range")
    import p2cfg

    with p2cfg.connect(TUNED_ROBOT) as robot:  # the API says it too
        saved = robot.pull(tmp_path / "api.rop", base=base)
    assert saved.not_written == doc["not_written"]


def test_review_03_pull_with_a_crlf_base_keeps_its_line_ends(tmp_path):
    """A CRLF base gives a CRLF file, and every key line the robot does not set keeps its bytes."""
    base = tmp_path / "crlf.rop"
    base.write_bytes((DATA / "p3at-factory.rop").read_bytes().replace(b"\n", b"\r\n"))
    out = tmp_path / "out.rop"
    result = run("robot", "pull", str(out), "--base", str(base), port=FACTORY_ROBOT)
    assert result.exit_code == 0, result.output
    raw = out.read_bytes()
    assert raw.count(b"\r\n") == raw.count(b"\n") == base.read_bytes().count(b"\n")
    assert b"\r\nHome1 " in raw and b"Name Rover " in raw


def test_review_17_convert_an_image_with_gyrocw_0_leaves_the_key_out_with_a_reason(tmp_path):
    image = tmp_path / "fresh.flash.yaml"
    assert run("robot", "pull", str(image), port="sim://p3dx-sh?pace=0").exit_code == 0
    out = tmp_path / "fresh.rop"
    result = run("robot", "convert", str(image), str(out))
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == f"wrote {out} (44 keys from {image})"
    assert "left out (2 keys, not written; p2cfg never invents a value):" in lines
    assert "  gyroCW: the image has GyroCW 0: 0 is outside range [1, 2000]" in lines
    assert "gyroCW" not in out.read_text()
    assert run("validate", str(out)).exit_code == 0
    doc = json.loads(run("robot", "convert", str(image), str(tmp_path / "j.rop"), "-o", "json").output)
    assert doc["keys"] == 44 and doc["left_out"]["GyroCCW"].startswith("the image has GyroCCW 0")


def test_review_18_the_simulator_boots_from_an_image_made_by_convert(tmp_path):
    image = tmp_path / "f.flash.yaml"
    factory = copy(tmp_path)
    assert run("robot", "convert", str(factory), str(image)).exit_code == 0
    assert "rop:" in image.read_text()
    result = run("robot", "show", "-o", "json", port=f"sim://p3at-sh?flash={image}&pace=0")
    assert result.exit_code == 0, result.output
    shown = json.loads(result.output)
    assert shown["config"]["Name"] == "Pioneer3AT" and shown["config"]["GyroCW"] == 940
    bad = tmp_path / "bad.flash.yaml"
    bad.write_text("kind: flash-image\nflash: {}\nrop: 3\n")
    refused = run("identify", port=f"sim://p3at-sh?flash={bad}&pace=0")
    assert refused.exit_code == 2 and "'rop' must be a mapping" in refused.output


def test_review_03_a_key_inserted_into_a_crlf_rop_gets_its_line_end():
    from p2cfg.flash.rop import apply, parse

    text = (DATA / "p3at-partial.rop").read_text().replace("\n", "\r\n")
    rop = parse(text, "partial.rop")
    missing = rop.missing[0]
    new = apply(rop, {missing: parse((DATA / "p3at-factory.rop").read_text()).values[missing]})
    assert new.count("\n") == new.count("\r\n") == text.count("\n") + 1
    assert parse(new).entry(missing) is not None


def test_review_04_a_rop_value_the_robot_now_gives_is_replaced_the_others_kept():
    from p2cfg.flash import Image
    from p2cfg.flash.merge import image_onto

    old = Image({"Name": "Rover"}, rop={"values": {"gyroCW": 1500, "Sonar1": "1234"},
                                        "comments": {"Name": "ours"}}, comment="lab notes")
    text, notes = image_onto(Image({"Name": "Rover", "GyroCW": 900}), old, "kind: flash-image\n")
    assert "    Sonar1: \"1234\"" in text and "gyroCW" not in text and 'comment: "lab notes"' in text
    assert notes == ["kept from the image there: its rop: section (1 .rop values CONFIG does not "
                     "carry, 1 comments)", "rop: gyroCW replaced by the robot's values",
                     "kept from the image there: its comment"]
