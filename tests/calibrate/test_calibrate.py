"""p2cfg calibrate: formulas, safety, faults (stop and restore), the image file, the CLI."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

from p2cfg.calibrate import (
    MotionStopped,
    Settings,
    calibrate,
    drift_update,
    parse_measurement,
    proportional,
)
from p2cfg.cli import cli
from p2cfg.errors import P2cfgError, RefusedCommand, SettingError
from p2cfg.sim.kinematics import Physics
from p2cfg.sim.protocol_sim import VirtualClock, share
from p2cfg.sim.robot import SimRobot

from .helpers import Bench

E_STOP, STOP = 55, 29
VIRTUAL = "clock=virtual&pace=0"


# ---------------------------------------------------------------- formulas


def test_proportional_update() -> None:
    assert proportional(128, 2000, 2060) == 124
    assert proportional(16570, 360, 382.3) == 15603
    assert proportional(950, 360, 352.8) == 969


def test_drift_update_straightens_the_arc_and_keeps_the_sign_convention() -> None:
    # left wheel 1 % larger on a 357 mm track: 2000 mm ends about 56 mm to the right
    assert drift_update(0, -56.0, 2000, 357.0) == 82
    assert drift_update(0, 56.0, 2000, 357.0) == -82
    assert drift_update(0, -56.0, 2000, 357.0, sign=-1) == -82
    assert drift_update(30, 0.0, 2000, 357.0) == 30


@pytest.mark.parametrize(("text", "what", "value"), [
    ("2043", "distance", 2043.0), (" 2,043 mm", "distance", 2043.0),
    ("-12.5", "lateral offset", -12.5), ("361 deg", "turn", 361.0)])
def test_measurements_people_type(text: str, what: str, value: float) -> None:
    assert parse_measurement(text, what) == value


@pytest.mark.parametrize("text", ["two metres", "nan", "inf", "1e999"])
def test_measurement_that_is_not_a_number(text: str) -> None:
    with pytest.raises(SettingError):
        parse_measurement(text, "distance")


# ---------------------------------------------------------------- safety


def test_nothing_moves_without_allow_motion() -> None:
    robot = SimRobot("p3dx-sh")
    url = share(robot, clock=VirtualClock())
    with pytest.raises(RefusedCommand, match="--allow-motion"):
        calibrate(url, ["ticks"], Settings(), ask=lambda p: "1", say=lambda t: None)
    assert robot.received == []  # not even connected
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "ticks"])
    assert result.exit_code == 2 and "nothing moves without --allow-motion" in result.output
    assert robot.received == []


def _fault_bench(tmp_path: Path, fault: str = "") -> Bench:
    bench = Bench.make(tmp_path, Physics(wheel_scale=1.03))
    bench.robot.working["TicksMM"] = 130  # a working value that differs from FLASH
    if fault:
        from p2cfg.sim.faults import parse_faults

        parse_faults(fault, into=bench.robot.faults)
    return bench


def _after_fault(bench: Bench, since: int) -> list[tuple[int, Any]]:
    return [(r.command, r.arg) for r in bench.robot.received[since:] if not r.sync]


@pytest.mark.parametrize(("fault", "message"), [("stall:300", "wheel stalled"),
                                                ("bump:300", "bumper was hit")])
def test_stall_and_bumper_stop_at_once_and_restore(tmp_path: Path, fault: str, message: str) -> None:
    bench = _fault_bench(tmp_path, fault)
    with pytest.raises(P2cfgError, match=message) as info:
        bench.run(["ticks"], distance=2000)
    assert info.value.exit_code == 3 and "restored the working values" in str(info.value)
    commands = [c for c, _ in bench.robot.commands()]
    stop_at = commands.index(E_STOP)
    assert commands[stop_at + 1] == STOP
    assert 300 <= bench.robot.truth[0] < 400  # stopped where it hit
    # the speed cap for the run is undone and TicksMM kept as it was
    assert bench.robot.working["TransVelMax"] == 750 and bench.robot.working["TicksMM"] == 130
    assert bench.tape.answers == []  # nothing was asked


def test_ctrl_c_while_driving_stops_and_restores(tmp_path: Path) -> None:
    bench = _fault_bench(tmp_path)
    seen = []

    def on_sip(sip: Any) -> None:
        seen.append(sip)
        if sip.moving and len(seen) > 40:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        calibrate(bench.url, ["ticks"], Settings(allow_motion=True, distance=2000), ask=bench.tape,
                  say=bench.said.append, on_sip=on_sip)
    commands = [c for c, _ in bench.robot.commands()]
    assert commands[commands.index(E_STOP) + 1] == STOP
    assert bench.robot.working["TransVelMax"] == 750 and bench.robot.working["TicksMM"] == 130
    assert bench.robot.truth[0] < 1500 and any("interrupted" in s for s in bench.said)


def test_ctrl_c_at_the_prompt_restores(tmp_path: Path) -> None:
    bench = _fault_bench(tmp_path)

    def ask(prompt: str) -> str:
        raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        calibrate(bench.url, ["revcount"], Settings(allow_motion=True), ask=ask, say=bench.said.append)
    assert bench.robot.working["RotVelMax"] == 100 and bench.robot.working["RevCount"] == 16570


def test_lost_link_reconnects_to_stop_and_restore(tmp_path: Path) -> None:
    bench = _fault_bench(tmp_path, "disconnect:motion")
    sessions = bench.robot.sessions
    with pytest.raises(P2cfgError, match="failed while reading") as info:
        bench.run(["ticks"], distance=2000)
    assert info.value.exit_code == 3
    assert "reconnected, stopped the robot (E_STOP, STOP) and restored" in str(info.value)
    assert bench.robot.sessions == sessions + 2  # the run, then the recovery
    last = [r for r in bench.robot.received if not r.sync]
    recovery = [r.command for r in last if r.time >= max(r.time for r in last if r.command == 1)]
    assert [c for c in recovery if c not in (0, 18)][:3] == [1, E_STOP, STOP]  # OPEN, then stop
    assert bench.robot.working["TransVelMax"] == 750 and bench.robot.working["TicksMM"] == 130


def test_a_value_outside_the_push_range_is_refused_and_nothing_changes(tmp_path: Path) -> None:
    robot = SimRobot("p3dx-sh", overrides={"RevCount": 30000}, keep_working=True)
    url = share(robot, clock=VirtualClock())
    with pytest.raises(P2cfgError, match="RevCount: 33750 .* above the maximum of 32767") as info:
        calibrate(url, ["revcount"], Settings(allow_motion=True), ask=lambda p: "320",
                  say=lambda t: None)
    assert info.value.exit_code == 1
    assert robot.working["RevCount"] == 30000 and 88 not in [c for c, _ in robot.commands()]


def test_a_measurement_far_from_the_odometry_is_refused(tmp_path: Path) -> None:
    bench = _fault_bench(tmp_path)
    bench.tape.wrong = "900"  # a mis-read tape
    with pytest.raises(P2cfgError, match="too far from the 2000.0"):
        bench.run(["ticks"], distance=2000)
    assert bench.robot.working["TicksMM"] == 130


def test_the_gyro_step_needs_a_firmware_gyro(tmp_path: Path) -> None:
    bench = _fault_bench(tmp_path)
    with pytest.raises(P2cfgError, match="no firmware gyro"):
        bench.run(["gyro"])


# ---------------------------------------------------------------- the image


def _image(tmp_path: Path, url: str) -> Path:
    path = tmp_path / "Rover.flash.yaml"
    result = CliRunner().invoke(cli, ["--port", url, "robot", "pull", str(path)])
    assert result.exit_code == 0, result.output
    return path


def test_image_values_are_pushed_first_and_the_new_one_written(tmp_path: Path) -> None:
    bench = Bench.make(tmp_path, Physics(wheel_scale=1.03))
    image = _image(tmp_path, bench.url)
    text = image.read_text().replace("RevCount: 16570", "RevCount: 16000")
    image.write_text(text)
    report: Any = bench.run(["ticks"], distance=2000, runs=2, image=str(image))
    assert report.image_start == ["RevCount 16570 -> 16000"]
    assert bench.robot.working["RevCount"] == 16000 and bench.robot.working["TicksMM"] == 124
    assert report.steps[0].image_diff == [f"{image}: flash.TicksMM 128 -> 124"]
    assert len(report.steps[0].runs) == 2 and len(bench.tape.answers) == 2
    after = image.read_text()
    assert "TicksMM: 124" in after and after.replace("TicksMM: 124", "TicksMM: 128") == text


def test_a_read_only_image_is_refused_before_anything_moves(tmp_path: Path) -> None:
    bench = Bench.make(tmp_path, Physics())
    image = _image(tmp_path, bench.url)
    before = len(bench.robot.received)
    os.chmod(image, 0o444)
    try:
        with pytest.raises(P2cfgError, match="is read-only"):
            bench.run(["ticks"], image=str(image))
    finally:
        os.chmod(image, 0o644)
    assert len(bench.robot.received) == before
    with pytest.raises(P2cfgError, match="not a regular file"):
        bench.run(["ticks"], image=str(tmp_path))
    with pytest.raises(P2cfgError, match="no such calibration image"):
        bench.run(["ticks"], image=str(tmp_path / "missing.yaml"))
    rop = tmp_path / "Rover.rop"
    rop.write_text("[General]\nTicksMM=128\n")  # not the vendor's layout: refused, nothing moves
    with pytest.raises(P2cfgError, match="Rover.rop"):
        bench.run(["ticks"], image=str(rop))
    assert len(bench.robot.received) == before


ROP_DATA = Path(__file__).parent.parent / "data" / "rop"


def _rop_image(tmp_path: Path) -> tuple[Path, bytes]:
    golden = (ROP_DATA / "p3at-tuned.rop").read_bytes()
    path = tmp_path / "rover.rop"
    path.write_bytes(golden)
    return path, golden


def test_a_rop_image_is_pushed_first_and_only_the_value_bytes_change(tmp_path: Path) -> None:
    image, golden = _rop_image(tmp_path)
    url = f"sim://p3atiw-sh?{VIRTUAL}&wheel_scale=1.02&name=Pioneer3AT&serial=3AT0412"  # the .rop's robot
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "ticks", "--allow-motion",
                                      "--distance", "2000", "--image", str(image)], input="2040\n")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[:5] == [
        f"pushed first from {image}: TicksMM 128 -> 164, RevCount 16570 -> 29500, GyroCW 0 -> 940, "
        "GyroCCW 0 -> 950",
        "ticks: run 1: reported 2000.0, lateral 0.0 mm, measured 2040",
        "ticks: TicksMM 164 -> 161 (working value, verified; TicksMM x reported / measured distance)",
        f"  {image}: Ticks/mm 164 -> 161",
        "new FLASH values: TicksMM 161",
    ]
    assert f"  ARCOScf -rp PORT    then, in its menu:  r {image}  and  save" in lines
    assert f"  or in batch mode:  ARCOScf -rp PORT -r {image} -b" in lines
    after = image.read_bytes()
    old_line = b"Ticks/mm 164             ; range [0, 200],  Ticks/mm (max 200)\n"
    assert after == golden.replace(old_line, old_line.replace(b"164", b"161"))


def test_a_rop_image_json(tmp_path: Path) -> None:
    image, golden = _rop_image(tmp_path)
    url = f"sim://p3atiw-sh?{VIRTUAL}&flash={ROP_DATA / 'p3at-tuned.rop'}"  # its gyro on
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "gyro", "--allow-motion",
                                      "--image", str(image), "-o", "json"], input="372\n352\n")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["ok"] and data["image"] == str(image)
    assert data["flash_values"] == {"GyroCCW": 919, "GyroCW": 961}
    assert data["steps"][0]["image_diff"] == [f"{image}: GyroCCW 950 -> 919",
                                              f"{image}: gyroCW 940 -> 961"]
    assert f"ARCOScf -rp PORT -r {image} -b" in data["image_vendor_step"]
    expected = golden.replace(b"gyroCW 940 ", b"gyroCW 961 ").replace(b"GyroCCW 950 ", b"GyroCCW 919 ")
    assert image.read_bytes() == expected
    plain = CliRunner().invoke(cli, ["--port", url, "calibrate", "check", "--allow-motion",
                                     "--image", str(image), "-o", "json"])
    assert plain.exit_code == 0 and json.loads(plain.stdout)["image_vendor_step"] is None
    assert image.read_bytes() == expected  # nothing calibrated: the file is left alone


# ---------------------------------------------------------------- the CLI


def test_cli_session_text(tmp_path: Path) -> None:
    url = f"sim://p3dx-sh?{VIRTUAL}&wheel_scale=1.03&wheel_diff=0.01&track_scale=0.97"
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "drift", "ticks", "revcount",
                                      "--allow-motion", "--distance", "2000"], input="-61\n2059\n382\n")
    assert result.exit_code == 0, result.output
    out = result.stdout
    assert out.splitlines()[:6] == [
        "drift: run 1: reported 2000.0, lateral 0.0 mm, measured -61",
        "drift: DriftFactor 0 -> 89 (working value, verified; drift from the arc: e = -2 b y / d^2, "
        "b = 357.1 mm; sign +1)",
        "ticks: run 1: reported 2000.0, lateral 0.0 mm, measured 2059",
        "ticks: TicksMM 128 -> 124 (working value, verified; TicksMM x reported / measured distance)",
        "revcount: run 1: reported 360.0, measured 382",
        "revcount: RevCount 16570 -> 15616 (working value, verified; RevCount x reported / measured turn)",
    ]
    assert "new FLASH values: DriftFactor 89, TicksMM 124, RevCount 15616" in out
    assert "client side (parameter file): DistConvFactor 1, AngleConvFactor 0.00153, " \
           "DiffConvFactor 0.0056" in out
    err = result.stderr
    assert "lateral offset at the end, in mm, left positive, measured: -61" in err
    assert "distance travelled, in mm, measured: 2059" in err
    assert "turned, in degrees, measured: 382" in err


def test_cli_json_success_and_failure() -> None:
    url = f"sim://p3dx-sh?{VIRTUAL}"
    ok = CliRunner().invoke(cli, ["--port", url, "calibrate", "ticks", "--allow-motion", "-o", "json",
                                  "--distance", "1000"], input="1010\n")
    assert ok.exit_code == 0
    data = json.loads(ok.stdout)
    assert data["ok"] and data["flash_values"] == {"TicksMM": 127}
    assert data["steps"][0]["runs"] == [{"reported": 1000.0, "measured": 1010.0, "reported_lateral": 0.0}]
    bad = CliRunner().invoke(cli, ["--port", url, "calibrate", "ticks", "--allow-motion", "-o", "json",
                                   "--distance", "1000"], input="")
    assert bad.exit_code == 1
    failure = json.loads(bad.stdout)
    assert failure["ok"] is False and "standard input ended" in failure["error"]["message"]
    check = CliRunner().invoke(cli, ["--port", url, "calibrate", "check", "--allow-motion", "--turns", "1",
                                     "-o", "json"])
    assert check.exit_code == 0
    assert json.loads(check.stdout)["steps"][0]["runs"][0]["reported"] == pytest.approx(360, abs=0.1)


def test_cli_stall_exit_3(tmp_path: Path) -> None:
    url = f"sim://p3dx-sh?{VIRTUAL}&fault=stall:200"
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "ticks", "--allow-motion"], input="")
    assert result.exit_code == 3
    assert "p2cfg: error: ticks: the left and right wheel stalled" in result.stderr
    assert "Traceback" not in result.output


def test_motion_stopped_is_a_robot_problem() -> None:
    assert MotionStopped("x").exit_code == 3
