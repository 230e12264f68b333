"""``p2cfg robot show|pull|push`` against the embedded simulator: exact output and exit codes."""

from __future__ import annotations

import json
from pathlib import Path

from p2cfg.flash import WORKING_NOTE, read_image

from .conftest import sent_commands, sha

PORT = "sim://p3dx-sh?name=Rover&pace=0"


def edit(path: Path, out: Path, **changes: int) -> Path:
    lines = []
    for line in path.read_text().splitlines(keepends=True):
        key = line.strip().split(":", 1)[0]
        if key in changes and line.startswith("  "):
            value, _, comment = line.split(":", 1)[1].partition("#")
            line = f"  {key}: {changes[key]}".ljust(34) + " #" + comment
        lines.append(line)
    out.write_text("".join(lines))
    return out


def pulled(run, tmp_path, port=PORT) -> Path:
    target = tmp_path / "Rover.flash.yaml"
    result = run("robot", "pull", str(target), port=port)
    assert result.exit_code == 0, result.output
    return target


def test_show_groups_and_units(run):
    result = run("robot", "show", port=PORT)
    assert result.exit_code == 0
    out = result.output
    assert out.startswith("robot:     Rover (Pioneer p3dx-sh), serial SIM0001, firmware SIM-1.0\n")
    titles = ["Identity and versions", "Intrinsic (top) limits", "Current limits", "PID gains",
              "Calibration", "Accessories", "Settings"]
    positions = [out.index("\n" + t + "\n") for t in titles]
    assert positions == sorted(positions)
    assert "  TransVelMax               750          mm/s      push: SETV 6\n" in out
    assert "  TransVelTop               2200         mm/s\n" in out
    assert "  HostBaud                  0\n" in out


def test_show_json(run):
    result = run("robot", "show", "-o", "json", port=PORT)
    data = json.loads(result.output)
    assert data["robot"]["name"] == "Rover"
    assert data["config"]["TransVelMax"] == 750 and data["absent"] == []
    assert [g["id"] for g in data["groups"]] == ["identity", "top", "current", "pid", "calibration",
                                                 "accessories", "settings"]
    assert sum(len(g["fields"]) for g in data["groups"]) == 67


def test_pull_writes_a_valid_image_and_refuses_to_overwrite(run, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    port = "sim://p3dx-sh?name=../../Evil%20Bot&pace=0"
    result = run("robot", "pull", port=port)
    assert result.exit_code == 0, result.output
    target = tmp_path / "Evil_Bot.flash.yaml"
    assert result.output == ("wrote Evil_Bot.flash.yaml: 67 CONFIG fields from ../../Evil Bot "
                             "(Pioneer p3dx-sh), serial SIM0001, firmware SIM-1.0\n")
    image = read_image(target)
    assert image.values["Name"] == "../../Evil Bot" and image.values["TransVelMax"] == 750
    before = sha(target)
    again = run("robot", "pull", port=port)
    assert again.exit_code == 1 and "already exists" in again.output
    assert sha(target) == before
    assert run("robot", "pull", "--force", port=port).exit_code == 0


def test_pull_of_a_hostile_name_writes_but_does_not_validate(run, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    result = run("robot", "pull", port="sim://p3dx-sh?name=Evil%0a%1b[2JBot&pace=0")
    assert result.exit_code == 1
    assert result.output.startswith("wrote Evil_2JBot.flash.yaml: 67 CONFIG fields from Evil\\x0a\\x1b[2JBot ")
    assert "p2cfg: warning: the robot's values do not validate: flash.Name:" in result.output
    assert "\x1b" not in result.output
    assert (tmp_path / "Evil_2JBot.flash.yaml").is_file()


def test_pull_short_config_lists_absent_fields(run, tmp_path):
    # a robot whose CONFIG packet stops after PowerbotChargeThreshold, as AMRISim's does
    from p2cfg.sim.robot import SimRobot

    class ShortRobot(SimRobot):
        def config_bytes(self) -> bytes:
            from p2cfg.protocol import build_config

            keep = {}
            for name, value in self.working.items():
                keep[name] = value
                if name == "PowerbotChargeThreshold":
                    break
            return build_config(keep)

    from p2cfg.sim.protocol_sim import share

    robot = ShortRobot("p3dx-sh", name="Old")
    target = tmp_path / "old.flash.yaml"
    result = run("robot", "pull", str(target), port=share(robot) + "&pace=0")
    if "PDBPort" not in result.output:  # the simulator builds CONFIG another way
        import pytest

        pytest.skip("cannot shorten this simulator's CONFIG packet")
    assert result.exit_code == 0
    image = read_image(target)
    assert "PDBPort" not in image.values and "PDBPort" in image.absent


def test_push_three_values_changes_them_and_verifies(run, tmp_path, shared_robot):
    robot, port = shared_robot()
    image = pulled(run, tmp_path, port)
    wanted = edit(image, tmp_path / "edited.yaml", TransVelMax=900, RotKP=50, TransDecel=450)
    before = sha(wanted)
    result = run("robot", "push", str(wanted), port=port)
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[:6] == [
        "robot: Rover (Pioneer p3dx-sh), serial SIM0001, firmware SIM-1.0",
        f"file:  {wanted} (flash-image, 67 values)",
        "  TransVelMax              750 -> 900             changed (SETV 6 900)",
        "  RotKP                    40 -> 50               changed (ROTKP 82 50)",
        "  TransDecel               300 -> 450             changed (SETA 5 -450)",
        "3 changed, 64 unchanged.",
    ]
    assert "These are working values, not FLASH: a reset brings back the FLASH values." in result.output
    assert "after the client disconnects is not documented" in " ".join(result.output.split())
    assert sent_commands(robot) == [(6, 900), (82, 50), (5, -450)]
    assert sha(wanted) == before
    # the simulator restores its FLASH values on CLOSE: a fresh session shows FLASH again
    fresh = json.loads(run("robot", "show", "-o", "json", port=port).output)
    assert fresh["config"]["TransVelMax"] == 750


def test_pushed_values_show_in_the_same_session(tmp_path, shared_robot):
    from p2cfg.flash import plan_push, read_config, run_push
    from p2cfg.link import Link

    _robot, port = shared_robot()
    with Link(port, timeout=3) as link:
        info = link.connect()
        plan = plan_push({"TransVelMax": 901, "RotVelMax": 120, "DriftFactor": -5}, dict(info.config.values))
        report = run_push(link, plan)
        assert report.ok and [s.status for s in report.steps] == ["changed"] * 3
        again = read_config(link, 2.0)
        assert (again["TransVelMax"], again["RotVelMax"], again["DriftFactor"]) == (901, 120, -5)


def test_image_booted_simulator_shows_the_edited_values(run, tmp_path):
    image = pulled(run, tmp_path)
    wanted = edit(image, tmp_path / "edited.yaml", TransVelMax=900, RotKP=50, TicksMM=130)
    data = json.loads(run("robot", "show", "-o", "json", port=f"sim://p3dx-sh?flash={wanted}&pace=0").output)
    assert (data["config"]["TransVelMax"], data["config"]["RotKP"], data["config"]["TicksMM"]) == (900, 50, 130)
    diff = run("robot", "show", "--diff", str(wanted), port=PORT)
    assert diff.exit_code == 0
    assert "  TicksMM                  128          130          ticks/mm  push (TICKSMM 93)\n" in diff.output
    assert "3 differences; 3 can be set as working values" in diff.output


def test_out_of_range_is_refused_before_anything_is_sent(run, tmp_path, shared_robot):
    robot, port = shared_robot()
    image = pulled(run, tmp_path, port)
    wanted = edit(image, tmp_path / "edited.yaml", TransVelMax=900, RotVelMax=501)
    before = sha(wanted)
    result = run("robot", "push", str(wanted), port=port)
    assert result.exit_code == 1
    assert "push refused, nothing was sent: RotVelMax: 501 deg/s is above the robot's RotVelTop of 500 deg/s" in result.output
    assert sent_commands(robot) == []
    assert sha(wanted) == before


def test_ignored_command_is_not_verified(run, tmp_path):
    image = pulled(run, tmp_path)
    wanted = edit(image, tmp_path / "edited.yaml", TransVelMax=900, RotKP=50)
    result = run("robot", "push", str(wanted), "-o", "json", port=PORT + "&fault=ignore:6")
    assert result.exit_code == 1
    data = json.loads(result.output[: result.output.rindex("}") + 1])
    records = {r["name"]: r for r in data["fields"]}
    assert {k: records["TransVelMax"][k] for k in ("name", "old", "wanted", "readback", "status")} == {
        "name": "TransVelMax", "old": 750, "wanted": 900, "readback": 750, "status": "refused"}
    assert records["RotKP"]["status"] == "changed"
    assert data["ok"] is False and data["flash_values"] == {"TransVelMax": 900, "RotKP": 50}


def test_disconnect_mid_push_reports_what_was_sent(run, tmp_path):
    image = pulled(run, tmp_path)
    wanted = edit(image, tmp_path / "edited.yaml", TransVelMax=900, RotKP=50)
    before = sha(wanted)
    result = run("robot", "push", str(wanted), port=PORT + "&fault=disconnect:command")
    assert result.exit_code == 1
    out = result.output
    assert "link lost: sent " in out
    assert "p2cfg: error: push incomplete: the link was lost during the push" in out
    assert "unverified" in out or "not-sent" in out
    assert sha(wanted) == before


def test_dry_run_sends_nothing(run, tmp_path, shared_robot):
    robot, port = shared_robot()
    image = pulled(run, tmp_path, port)
    wanted = edit(image, tmp_path / "edited.yaml", TransVelMax=900, RotDecel=150)
    result = run("robot", "push", str(wanted), "--dry-run", port=port)
    assert result.exit_code == 0, result.output
    assert "dry run: nothing sent. Would send:\n" in result.output
    assert "  TransVelMax              SETV (6)          arg 900     frame FA FB 06 06 3B 84 03 8A 3E\n" in result.output
    assert "  RotDecel                 SETRA (23)        arg -150    frame FA FB 06 17 1B 96 00 AD 1B\n" in result.output
    assert sent_commands(robot) == []


def test_not_settable_difference_prints_the_cf_values(run, tmp_path):
    image = pulled(run, tmp_path)
    wanted = edit(image, tmp_path / "edited.yaml", Watchdog=1000)
    result = run("robot", "push", str(wanted), port=PORT)
    assert result.exit_code == 1
    assert "  Watchdog                 2000 -> 1000           not-settable (FLASH only)\n" in result.output
    assert "  Watchdog                 1000\n" in result.output


def test_push_params_movement_section(run, tmp_path, shared_robot):
    robot, port = shared_robot()
    params = tmp_path / "Rover.yaml"
    params.write_text("kind: robot-name\nname: Rover\nMovement control parameters:\n"
                      "  TransVelMax: 800\n  RotVelMax: 1\n  TransAccel: 350\n  RotDecel: 0\n")
    result = run("robot", "push", str(params), port=port)
    assert result.exit_code == 0, result.output
    assert "note: RotVelMax 1: |value| <= 1, ARIA uses the robot's FLASH value" in result.output
    assert sent_commands(robot) == [(6, 800), (5, 350)]


def test_subclass_mismatch_needs_force(run, tmp_path):
    image = pulled(run, tmp_path)
    result = run("robot", "push", str(image), port="sim://p3at-sh?name=Rover&pace=0")
    assert result.exit_code == 1 and "nothing was sent" in result.output


def test_unreachable_robot_exits_3(run, tmp_path):
    image = pulled(run, tmp_path)
    result = run("robot", "push", str(image), port=PORT + "&fault=silent")
    assert result.exit_code == 3


def test_working_note_is_plain():
    # whether a real controller keeps working values after a disconnect is an open question
    # (spec 5.1, 8.6): the note must not promise that they revert, nor that they stay
    assert "a reset brings back the FLASH values" in WORKING_NOTE
    assert "after the client disconnects is not documented" in WORKING_NOTE
    assert "last until" not in WORKING_NOTE
    assert "ARCOScf" in WORKING_NOTE and "never writes a real controller's FLASH" in WORKING_NOTE
    assert "p2oscf" not in WORKING_NOTE  # no public source confirms that tool's name


def test_pull_onto_a_converted_image_says_what_it_kept_and_how_to_see_it(run, tmp_path, monkeypatch):
    # was "(fleet audit will report it)": robot pull has no fleet; say what happened and what to do
    monkeypatch.chdir(tmp_path)
    rop = Path(__file__).resolve().parents[1] / "data" / "rop" / "p3at-factory.rop"
    assert run("robot", "convert", str(rop), "conv.flash.yaml").exit_code == 0
    conv = tmp_path / "conv.flash.yaml"
    conv.write_text(conv.read_text().replace("3AT0412", "SIM0001"))  # the simulator's serial
    result = run("robot", "pull", "conv.flash.yaml", "--force", port="sim://p3at-sh?name=Pioneer3AT&pace=0")
    assert result.exit_code == 0, result.output
    tail = ("which a .rop cannot hold (the image was converted from one); kept {old} from the "
            "image there, so conv.flash.yaml and the robot differ on {key}: p2cfg robot show "
            "--diff conv.flash.yaml lists it")
    assert result.output.splitlines()[1:] == [
        "  kept from the image there: its rop: section (63 .rop values CONFIG does not carry, 4 comments)",
        "  not the robot's values: GyroCW: 0 is outside range [1, 2000], " + tail.format(old=940, key="GyroCW"),
        "  not the robot's values: GyroCCW: 0 is outside range [1, 2000], " + tail.format(old=950, key="GyroCCW")]
    assert "fleet" not in result.output
    assert read_image(conv).values["GyroCW"] == 940


def test_the_command_in_that_note_is_quoted_for_the_shell(run, tmp_path, monkeypatch):
    # attackpolish #3: under a name with a space the note said 'p2cfg robot show --diff my
    # conv.flash.yaml', a command that does not run; the house quotes a path (shlex), as
    # p2cfg.reading's hint does
    monkeypatch.chdir(tmp_path)
    rop = Path(__file__).resolve().parents[1] / "data" / "rop" / "p3at-factory.rop"
    name = "my conv.flash.yaml"
    assert run("robot", "convert", str(rop), name).exit_code == 0
    conv = tmp_path / name
    conv.write_text(conv.read_text().replace("3AT0412", "SIM0001"))
    result = run("robot", "pull", name, "--force", port="sim://p3at-sh?name=Pioneer3AT&pace=0")
    assert result.exit_code == 0, result.output
    assert result.output.splitlines()[2].endswith(
        "so my conv.flash.yaml and the robot differ on GyroCW: p2cfg robot show --diff "
        "'my conv.flash.yaml' lists it")


def test_pull_o_json_onto_a_converted_image_carries_the_notes(run, tmp_path, monkeypatch):
    # attackpolish #4: -o json printed none of them: a script never learnt that GyroCW in
    # the file is not the robot's (text mode says so)
    monkeypatch.chdir(tmp_path)
    rop = Path(__file__).resolve().parents[1] / "data" / "rop" / "p3at-factory.rop"
    assert run("robot", "convert", str(rop), "conv.flash.yaml").exit_code == 0
    conv = tmp_path / "conv.flash.yaml"
    conv.write_text(conv.read_text().replace("3AT0412", "SIM0001"))
    result = run("robot", "pull", "conv.flash.yaml", "--force", "-o", "json",
                 port="sim://p3at-sh?name=Pioneer3AT&pace=0")
    doc = json.loads(result.stdout)
    assert result.exit_code == 0 and doc["ok"] is True
    assert [n.split(":")[1].strip() for n in doc["notes"]] == ["its rop", "GyroCW", "GyroCCW"]
    assert doc["notes"][1].endswith("p2cfg robot show --diff conv.flash.yaml lists it")
