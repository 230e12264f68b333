"""The simulator's physics: odometry (what the controller believes) against the truth.

Virtual time throughout.  The model (p2cfg.sim.kinematics): commanded motion is
turned into ticks with the working TicksMM, RevCount and DriftFactor; the wheels
really travel ticks x their true mm per tick (wheel_scale, wheel_diff), over the
true track (track_scale); a firmware gyro (GyroType 2) measures true rate / gyro_scale.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import pytest
import serial

from p2cfg.link import Link
from p2cfg.sim import install
from p2cfg.sim.kinematics import Physics, track_mm
from p2cfg.sim.protocol_sim import VirtualClock, last_robot, robot_from_url, share
from p2cfg.sim.robot import FRONT_BUMPER_BIT, GYRO_OFF_FLAG, STALL_BITS, SimRobot

from .helpers import VirtualHost, sips

ENABLE, MOVE, DHEAD, STOP, GYRO, REVCOUNT, DRIFTFACTOR, TICKSMM = 4, 8, 13, 29, 58, 88, 89, 93
TRACK = track_mm("p3dx-sh")


def _robot(physics: Physics | None = None, **overrides: Any) -> tuple[SimRobot, VirtualHost]:
    robot = SimRobot("p3dx-sh", overrides=overrides or None, physics=physics)
    host = VirtualHost(robot)
    host.handshake()
    host.send(ENABLE, 1)
    return robot, host


def _run(host: VirtualHost, seconds: float) -> list[Any]:
    """Run with a PULSE every second, as a client does (the watchdog is 2 s)."""
    events = []
    for _ in range(math.ceil(seconds)):
        events += host.run(1.0)
        host.send(0)
    return events


def _straight(host: VirtualHost, mm: int = 2000) -> None:
    host.send(MOVE, mm)
    _run(host, mm / 250 + 6)


def _turn(host: VirtualHost, degrees: int) -> None:
    host.send(DHEAD, degrees)
    _run(host, abs(degrees) / 50 + 4)


def test_default_robot_is_perfect_truth_is_odometry() -> None:
    robot, host = _robot()
    _straight(host, 1500)
    _turn(host, 90)
    x, y, th = robot.truth
    assert (x, y, th) == (pytest.approx(robot.drive.x, abs=1e-6), pytest.approx(robot.drive.y, abs=1e-6),
                          pytest.approx(robot.drive.th, abs=1e-9))
    assert (robot.drive.x, th) == (pytest.approx(1500), pytest.approx(90))


def test_wheel_scale_makes_the_robot_travel_further_than_it_reports() -> None:
    robot, host = _robot(Physics(wheel_scale=1.03))
    _straight(host)
    assert robot.drive.x == pytest.approx(2000)
    assert robot.truth[0] == pytest.approx(2060, abs=0.01)
    # a working TicksMM of 128 / 1.03 (rounded) nearly cancels it
    host.send(TICKSMM, 124)
    start = robot.truth[0]
    _straight(host)
    assert robot.truth[0] - start == pytest.approx(2000 * 1.03 * 124 / 128, abs=0.01)


def test_left_wheel_larger_curves_right_and_driftfactor_straightens_it() -> None:
    robot, host = _robot(Physics(wheel_diff=0.01))
    _straight(host)
    lateral = robot.truth[1]
    assert robot.drive.y == 0 and lateral < 0  # the controller believes it drove straight
    # the arc: y = -eps * d^2 / (2 * track) for a relative wheel difference eps
    assert lateral == pytest.approx(-0.01 / 1.005 * 2000**2 / (2 * TRACK), rel=0.02)
    robot, host = _robot(Physics(wheel_diff=0.01), DriftFactor=0)
    host.send(DRIFTFACTOR, round(8192 * 0.01))
    _straight(host)
    assert abs(robot.truth[1]) < 0.5


def test_driftfactor_is_relative_to_its_flash_value() -> None:
    robot, host = _robot(DriftFactor=30)
    _straight(host)
    assert robot.truth[1] == pytest.approx(0, abs=1e-6)
    host.send(DRIFTFACTOR, 30 + 82)  # the left wheel now counts more than it travels: it lags
    _straight(host)
    assert robot.truth[1] > 30


def test_track_scale_turns_further_and_revcount_corrects_it() -> None:
    robot, host = _robot(Physics(track_scale=0.97))
    _turn(host, 90)
    assert robot.drive.th == pytest.approx(90)
    assert robot.truth[2] == pytest.approx(90 / 0.97, abs=1e-3)
    host.send(REVCOUNT, round(16570 * 0.97))
    before = robot.truth[2]
    _turn(host, 90)
    assert robot.truth[2] - before == pytest.approx(90 * round(16570 * 0.97) / 16570 / 0.97, abs=1e-3)


def test_ticksmm_does_not_change_turns() -> None:
    robot, host = _robot()
    host.send(TICKSMM, 100)
    _turn(host, 180)
    assert robot.truth[2] == pytest.approx(180, abs=1e-6)


def test_firmware_gyro_rules_the_heading_with_gyroccw_and_gyrocw() -> None:
    gyro = {"GyroType": 2, "GyroCW": 940, "GyroCCW": 950}
    robot, host = _robot(Physics(gyro_scale=0.98, track_scale=0.97), **gyro)
    assert robot.gyro_on
    _turn(host, 90)
    assert robot.truth[2] == pytest.approx(90 * 0.98, abs=1e-3)  # track errors do not matter
    host.send(38, round(940 / 0.98))  # GyroCW for clockwise turns
    before = robot.truth[2]
    _turn(host, -90)
    assert robot.truth[2] - before == pytest.approx(-90 * 0.98 * round(940 / 0.98) / 940, abs=1e-3)
    host.send(GYRO, 0)
    assert sips(host.run(0.2))[-1].fields["fault_flags"] & GYRO_OFF_FLAG
    before = robot.truth[2]
    _turn(host, 90)  # encoders and RevCount again
    assert robot.truth[2] - before == pytest.approx(90 / 0.97, abs=1e-3)


def test_gyro_is_ignored_without_a_firmware_gyro() -> None:
    robot, host = _robot(Physics(gyro_scale=0.9))
    host.send(GYRO, 1)
    _turn(host, 90)
    assert not robot.firmware_gyro and robot.truth[2] == pytest.approx(90)
    assert sips(host.run(0.2))[-1].fields["fault_flags"] == 0


def test_truth_survives_close_odometry_does_not() -> None:
    robot, host = _robot(Physics(wheel_scale=1.1))
    _straight(host, 1000)
    host.send(2)  # CLOSE
    host.conn.reset()
    host.handshake()
    assert robot.drive.x == 0 and robot.truth[0] == pytest.approx(1100)


def test_truth_file_gets_one_json_line_per_sip(tmp_path: Path) -> None:
    path = tmp_path / "truth.jsonl"
    robot = SimRobot("p3dx-sh", physics=Physics(wheel_scale=1.03), truth=str(path))
    host = VirtualHost(robot)
    host.handshake()
    host.send(ENABLE, 1)
    host.send(MOVE, 500)
    events = _run(host, 5.0)
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    assert len(lines) == robot.sips_sent and len(sips(events)) <= len(lines)
    assert set(lines[-1]) == {"t", "x", "y", "th"}
    assert lines[-1]["x"] == pytest.approx(515, abs=0.01) and lines[-1]["t"] > lines[0]["t"]
    times = [line["t"] for line in lines]
    assert all(b - a == pytest.approx(0.1) for a, b in zip(times, times[1:], strict=False))


def test_truth_file_must_be_a_regular_file(tmp_path: Path) -> None:
    import os

    from p2cfg.errors import SettingError

    fifo = tmp_path / "fifo"
    os.mkfifo(fifo)
    for target in (tmp_path, fifo):
        with pytest.raises(SettingError, match="not a regular file"):
            SimRobot("p3dx-sh", truth=str(target))


def test_truth_file_unwritable_later_is_dropped_not_fatal(tmp_path: Path) -> None:
    """One that cannot be written at start is refused (review #38); one that goes away later
    stops being written, and the robot runs on."""
    (tmp_path / "dir").mkdir()
    robot = SimRobot("p3dx-sh", truth=str(tmp_path / "dir" / "truth.jsonl"))
    (tmp_path / "dir" / "truth.jsonl").unlink(missing_ok=True)
    (tmp_path / "dir").rmdir()
    host = VirtualHost(robot)
    host.handshake()
    host.run(0.5)
    assert robot.truth_path is None and robot.sips_sent >= 4


@pytest.mark.parametrize(("fault", "bits"), [("stall:300", STALL_BITS), ("bump:300", FRONT_BUMPER_BIT)])
def test_stall_and_bump_stop_the_robot_and_set_their_bits(fault: str, bits: int) -> None:
    robot = SimRobot("p3dx-sh", faults=fault)
    host = VirtualHost(robot)
    host.handshake()
    host.send(ENABLE, 1)
    host.send(MOVE, 2000)
    got = sips(_run(host, 4.0))
    assert got[-1].fields["stall_bumpers"] == bits and not got[-1].moving
    assert 300 <= robot.drive.x < 340
    host.send(MOVE, 100)  # the next motion command clears the bits; the fault fired once
    x = robot.drive.x
    got = sips(_run(host, 3.0))
    assert got[-1].fields["stall_bumpers"] == 0 and robot.drive.x == pytest.approx(x + 100)


def test_disconnect_motion_drops_the_link_once_the_robot_moves() -> None:
    robot = SimRobot("p3dx-sh", faults="disconnect:motion")
    host = VirtualHost(robot)
    host.handshake()
    host.send(ENABLE, 1)
    host.run(0.5)
    assert not robot.disconnected
    host.send(MOVE, 1000)
    host.run(1.0)
    assert robot.disconnected and robot.disconnect_reason == "motion" and not robot.drive.moving


def test_sim_url_options_and_errors(tmp_path: Path) -> None:
    truth = tmp_path / "t.jsonl"
    robot, pace = robot_from_url(f"sim://p3dx-sh?wheel_scale=1.03&wheel_diff=0.01&track_scale=0.97"
                                 f"&gyro_scale=0.98&truth={truth}")
    assert robot.physics == Physics(1.03, 0.01, 0.97, 0.98) and robot.truth_path == str(truth)
    for bad, message in [("wheel_scale=big", "expected a number"), ("track_scale=5", "between 0.5 and 2"),
                         ("wheel_diff=0.9", "between -0.5 and 0.5"), ("clock=fast", "virtual or real")]:
        with pytest.raises(serial.SerialException, match=message):
            robot_from_url(f"sim://p3dx-sh?{bad}")


def test_virtual_clock_drives_a_link_faster_than_real_time() -> None:
    install()
    import time

    started = time.monotonic()
    with Link("sim://p3dx-sh?clock=virtual&wheel_scale=1.03") as link:
        link.connect()
        link.send(ENABLE, 1)
        link.send(MOVE, 2000)
        for _ in link.events(12.0):
            pass
        robot = last_robot()
        assert robot is not None and robot.now >= 12.0
        assert robot.truth[0] == pytest.approx(2060, abs=0.01)
    assert time.monotonic() - started < robot.now  # 12 simulated seconds in less real time


def test_a_shared_robot_on_a_virtual_clock() -> None:
    install()
    robot = SimRobot("p3dx-sh")
    clock = VirtualClock(100.0)
    url = share(robot, clock=clock)
    with Link(url) as link:
        link.connect()
        for _ in link.events(3.0):
            pass
    assert clock() >= 103.0 and math.isclose(robot.now, clock(), abs_tol=0.5)


def test_sim_command_refuses_impossible_physics() -> None:
    from click.testing import CliRunner

    from p2cfg.cli import cli

    result = CliRunner().invoke(cli, ["sim", "--track-scale", "0.1"])
    assert result.exit_code == 2
    assert "physics: track_scale 0.1 is not between 0.5 and 2" in result.output


SYNC0_FRAME = bytes.fromhex("fafb03000000")  # the robot echoes it: 6 bytes, 6.25 ms at 9600


@pytest.mark.parametrize("timeout, arrived", [(1.0, 6), (0.003, 2)])
def test_a_read_on_the_virtual_clock_gets_the_packet_whole_but_never_waits_past_its_timeout(
        timeout: float, arrived: int) -> None:
    """A waiting read jumps to the last byte of what the robot is sending (not byte by
    byte: one read per byte made the link's loop half of a simulated calibration's CPU
    time), but no further than its timeout: then only the bytes arrived by then."""
    install()
    port = serial.serial_for_url("sim://p3dx-sh?clock=virtual", baudrate=9600, timeout=timeout)
    try:
        clock = port.virtual_clock
        port.write(SYNC0_FRAME)
        port.flush()
        sent = clock()
        first = port.read(1)
        waited = clock() - sent
        rest = port.read(port.in_waiting)
    finally:
        port.close()
    assert first + rest == SYNC0_FRAME[:arrived]
    byte = 10 / 9600
    assert waited == pytest.approx(6 * byte if arrived == 6 else timeout, abs=byte / 2)
