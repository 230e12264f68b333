"""`robot pull/convert/push/show` and `params show/diff` with .rop files, against the simulator."""

from __future__ import annotations

import json
import shutil

from .test_rop_cli import DATA, copy, run


def test_pull_without_a_base_writes_only_what_the_robot_reported(tmp_path):
    out = tmp_path / "rover.rop"
    result = run("robot", "pull", str(out), port="sim://p3at-sh?name=Rover&pace=0")
    assert result.exit_code == 0, result.output
    lines = result.output.splitlines()
    assert lines[0] == f"wrote {out}: 44 keys from Rover (Pioneer p3at-sh), serial SIM0001, firmware SIM-1.0"
    assert "  Ticks/mm          128          robot" in lines
    assert "missing (65 keys, not written; p2cfg never invents a value):" in lines
    assert lines[lines.index("missing (65 keys, not written; p2cfg never invents a value):") + 1].startswith(
        "  FreeSpace, BattConv, SoundTog, Sonar1")
    assert "TicksPer90Deg6: CONFIG does not carry it (give --base with a backup .rop)" in result.output
    assert "  gyroCW: the robot reported GyroCW 0: 0 is outside range [1, 2000]" in lines
    assert f"  or in batch mode:  ARCOScf -rp PORT -r {out} -b" in lines
    assert "This file has 44 of 109 keys." in result.output
    text = out.read_text()
    assert "FreeSpace" not in text and "Ticks/mm 128             ; range [0, 200]," in text
    assert run("validate", str(out)).exit_code == 0


def test_pull_with_a_base_keeps_the_other_keys_and_says_where_each_came_from(tmp_path):
    out = tmp_path / "rover.rop"
    base = DATA / "p3at-tuned.rop"
    # the base's robot (subclass, serial), renamed Rover: a base of another robot is refused (review #33)
    result = run("robot", "pull", str(out), "--base", str(base), "-o", "json",
                 port="sim://p3atiw-sh?name=Rover&serial=3AT0412&pace=0")
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["partial"] is False and data["keys"] == 109 and data["missing"] == {}
    assert data["sources"]["Ticks/mm"] == "robot" and data["sources"]["Sonar1"] == "base"
    assert data["values"]["Name"] == "Rover" and data["values"]["RotKp"] == 40
    lines = out.read_text().splitlines()
    base_lines = base.read_text().splitlines()
    assert len(lines) == len(base_lines)
    # keys CONFIG does not carry are the base's bytes
    assert [x for x in lines if x.startswith("Home1 ")] == [x for x in base_lines if x.startswith("Home1 ")]


def test_pull_refuses_an_existing_file_and_a_bad_base_before_connecting(tmp_path):
    out = tmp_path / "rover.rop"
    out.write_text("keep me\n")
    result = run("robot", "pull", str(out), port="sim://p3at-sh?pace=0")
    assert result.exit_code == 1 and "already exists" in result.output
    assert out.read_text() == "keep me\n"
    bad = tmp_path / "bad.rop"
    bad.write_text("Nope 1\n")
    result = run("robot", "pull", str(tmp_path / "new.rop"), "--base", str(bad), port="sim://p3at-sh?pace=0")
    assert result.exit_code == 2 and "unknown key" in result.output
    assert not (tmp_path / "new.rop").exists()
    usage = run("robot", "pull", str(tmp_path / "x.flash.yaml"), "--base", str(bad), port="sim://p3at-sh?pace=0")
    assert usage.exit_code == 2


def test_convert_both_ways_is_byte_identical(tmp_path):
    for name in ("p3at-factory.rop", "p3at-tuned.rop", "p3at-partial.rop"):
        image = tmp_path / (name + ".flash.yaml")
        back = tmp_path / ("back-" + name)
        first = run("robot", "convert", str(DATA / name), str(image))
        assert first.exit_code == 0, first.output
        assert run("validate", str(image)).exit_code == 0
        second = run("robot", "convert", str(image), str(back))
        assert second.exit_code == 0, second.output
        assert "ARCOScf -rp PORT" in second.output
        assert back.read_bytes() == (DATA / name).read_bytes()


def test_convert_refuses_an_unknown_direction_and_an_existing_target(tmp_path):
    target = copy(tmp_path)
    result = run("robot", "convert", str(DATA / "p3at-tuned.rop"), str(target))
    assert result.exit_code == 2 and "cannot tell a direction" in result.output
    image = tmp_path / "x.flash.yaml"
    image.write_text("")
    result = run("robot", "convert", str(DATA / "p3at-tuned.rop"), str(image))
    assert result.exit_code == 1 and "already exists" in result.output


def test_show_diff_lists_differences_and_flash_only_keys(tmp_path):
    rop = copy(tmp_path, "p3at-tuned.rop")
    result = run("robot", "show", "--diff", str(rop), port="sim://p3at-sh?name=Pioneer3AT&pace=0")
    assert result.exit_code == 0, result.output
    out = result.output
    assert "  RevCount                 16570        29500        ticks     push (REVCOUNT 88)" in out
    assert ("  SubType                  p3at-sh      p3atiw-sh              FLASH only: apply the file "
            "with the vendor tool") in out
    assert "FLASH only: apply the file with the vendor tool (63 keys without a client command): FreeSpace," in out
    assert "17 differences; 13 can be set as working values" in out


def test_push_of_a_rop_prints_the_vendor_step_on_a_real_port_only(tmp_path):
    rop = copy(tmp_path, "p3at-partial.rop")
    result = run("robot", "push", str(rop), "--force", port="sim://p3at-sh?pace=0")
    assert "RevCount                 16570 -> 29500         changed (REVCOUNT 88 29500)" in result.output
    assert "This is a simulator" in result.output
    assert "note: partial .rop: 96 of 109 keys missing" in result.output


def test_params_show_and_diff_of_rop_files():
    shown = run("params", "show", str(DATA / "p3at-partial.rop"))
    assert shown.exit_code == 0
    assert "Calibration\n  Ticks/mm          164        ticks/mm  Encoder ticks per millimetre of wheel travel." in shown.output
    diff = run("params", "diff", str(DATA / "p3at-factory.rop"), str(DATA / "p3at-tuned.rop"))
    assert diff.output.splitlines()[:2] == ["~ SubType: p3at-sh -> p3atiw-sh", "~ RevCount: 32550 -> 29500"]
    data = json.loads(run("params", "show", str(DATA / "p3at-partial.rop"), "-o", "json").output)
    assert data[0]["group"] == "Identity" and data[0]["keys"][0]["key"] == "Type"


def test_sim_flash_option_boots_from_a_rop(tmp_path):
    import subprocess
    import sys

    rop = copy(tmp_path, "p3at-tuned.rop")
    proc = subprocess.Popen([sys.executable, "-m", "p2cfg", "sim", "--listen", "127.0.0.1:0",
                             "--flash", str(rop)],  # the model: the file's SubType
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    try:
        assert proc.stdout is not None
        address = proc.stdout.readline().strip()
        result = run("name", port=f"socket://{address}")
        assert result.output == "Pioneer3AT\n"
    finally:
        proc.terminate()
        proc.wait(10)
        if proc.stdout is not None:
            proc.stdout.close()
    shutil.rmtree(tmp_path, ignore_errors=True)
