"""The simulator's drive: velocity ramps, position goals, odometry, ENCODER and IO packets.

Virtual time throughout (no clock, no sleeps).  Units as the SIP carries them:
XPOS/YPOS mm (16-bit two's complement, as AMRISim), THPOS 4096 per turn, velocities mm/s, ROTVEL deg/s x10.
"""

from __future__ import annotations

import math
from typing import Any

import pytest

from p2cfg.commandtable import event_to_dict
from p2cfg.protocol import encode_two_bytes
from p2cfg.protocol.connection import OtherPacket
from p2cfg.sim.kinematics import DIFF_CONV, STEP, Drive, Limits, ramp, track_mm
from p2cfg.sim.models import MODELS
from p2cfg.sim.robot import ESTOP_FLAG, IO_ANALOG, SimRobot

from .helpers import VirtualHost, sips

ENABLE, SETA, SETV, SETO, MOVE, SETRV, VEL, HEAD, DHEAD = 4, 5, 6, 7, 8, 10, 11, 12, 13
ENCODER, RVEL, DCHEAD, STOP, DIGOUT, VEL2 = 19, 21, 22, 29, 30, 32
IOREQUEST, E_STOP, REVCOUNT, TICKSMM = 40, 55, 88, 93
THPOS_PER_DEG = 4096 / 360


def _host(**overrides: Any) -> tuple[SimRobot, VirtualHost]:
    robot = SimRobot("p3dx-sh", overrides=overrides or None)
    host = VirtualHost(robot)
    host.handshake()
    return robot, host


def _enabled(**overrides: Any) -> tuple[SimRobot, VirtualHost]:
    robot, host = _host(**overrides)
    host.send(ENABLE, 1)
    return robot, host


def _last_sip(host: VirtualHost, seconds: float) -> Any:
    """The last SIP ``seconds`` from now (a microsecond more: SIP times are sums of 0.1 s)."""
    got = sips(host.run(seconds + 1e-6))
    assert got, "no SIP"
    return got[-1]


def _packets(events: list[Any], code: int) -> list[dict[str, Any]]:
    return [event_to_dict(e) for e in events if isinstance(e, OtherPacket) and e.type == code]


def _signed15(raw: int) -> int:
    """XPOS/YPOS as ARIA reads them: the low 15 bits, wrapping."""
    raw &= 0x7FFF
    return raw - 0x8000 if raw >= 0x4000 else raw


# ---------------------------------------------------------------- translation


@pytest.mark.parametrize("accel", [None, 1000])
def test_forward_300_for_one_second_is_300_mm_less_the_ramp(accel: int | None) -> None:
    robot, host = _enabled()
    if accel is not None:
        host.send(SETA, accel)
    used = accel or int(robot.working["TransAccel"])  # 300 mm/s^2 by default
    host.send(VEL, 300)
    sip = _last_sip(host, 1.0)  # the SIP at exactly one second
    ramp_loss = 300**2 / (2 * used)  # the time spent accelerating costs v^2 / 2a
    assert sip.fields["x"] == pytest.approx(300 * 1.0 - ramp_loss, abs=1)
    assert (sip.fields["y"], sip.fields["th"]) == (0, 0)
    assert sip.fields["left_vel"] == sip.fields["right_vel"] == 300
    assert sip.moving and sip.fields["rot_vel"] == 0


def test_velocity_ramps_at_transaccel_and_is_capped_at_transvelmax() -> None:
    robot, host = _enabled()
    host.send(SETV, 200)
    host.send(VEL, 500)
    speeds = [s.fields["left_vel"] for s in sips(host.run(1.0))]
    assert speeds == [30, 60, 90, 120, 150, 180, 200, 200, 200, 200]  # 300 mm/s^2, cap 200
    host.send(SETV, 400)  # a higher cap takes effect on the running command
    assert _last_sip(host, 1.0).fields["left_vel"] == 400


def test_stop_decelerates_at_transdecel_and_the_sip_type_follows() -> None:
    robot, host = _enabled()
    host.send(SETA, -600)  # TransDecel 600
    host.send(VEL, 300)
    assert _last_sip(host, 1.0).fields["left_vel"] == 300
    host.send(STOP)
    got = sips(host.run(0.6 + 1e-6))
    assert [s.fields["left_vel"] for s in got] == [240, 180, 120, 60, 0, 0]
    assert [s.moving for s in got[:4]] == [True] * 4 and not got[-1].moving
    assert robot.motors_enabled and got[-1].fields["flags"] & 1  # STOP leaves them on


def test_sip_type_0x33_while_moving_0x32_at_rest() -> None:
    robot, host = _enabled()
    host.raw.clear()
    host.run(0.1)
    assert bytes(host.raw)[3] == 0x32
    host.send(VEL, 100)
    host.raw.clear()
    host.run(0.1)
    assert bytes(host.raw)[3] == 0x33
    assert all(s.moving for s in sips(host.run(1.0)))


def test_reversing_slows_to_zero_then_backs_up_and_xpos_is_twos_complement() -> None:
    robot, host = _enabled()
    host.send(VEL, -300)
    sip = _last_sip(host, 1.0)
    assert sip.fields["left_vel"] == -300
    assert sip.fields["x"] == 0x10000 - 150  # -150 mm as AMRISim sends it: 0xFF6A
    assert _signed15(sip.fields["x"]) == -150  # and ARIA's 15-bit reading still works


def test_move_drives_the_distance_and_stops() -> None:
    robot, host = _enabled(Watchdog=0)
    host.send(MOVE, 1000)
    got = sips(host.run(6.0))
    assert max(s.fields["left_vel"] for s in got) <= int(robot.working["TransVelMax"])
    assert got[-1].fields["x"] == 1000 and not got[-1].moving
    assert got[-1].fields["left_vel"] == 0
    host.send(MOVE, -400)
    assert _last_sip(host, 4.0).fields["x"] == 600


def test_vel_cancels_a_move_and_move_cancels_vel() -> None:
    robot, host = _enabled()
    host.send(MOVE, 5000)
    host.run(0.5)
    host.send(VEL, 0)
    sip = _last_sip(host, 1.0)
    assert not sip.moving and sip.fields["x"] < 100
    host.send(VEL, 300)
    host.run(0.5)
    host.send(MOVE, 0)  # a goal right here: brake and stop
    assert not _last_sip(host, 1.5).moving


# ---------------------------------------------------------------- rotation


def test_rotation_changes_thpos_and_the_wheel_velocities() -> None:
    robot, host = _enabled()
    host.send(RVEL, 45)  # RotAccel 100 deg/s^2
    sip = _last_sip(host, 1.5)
    degrees = 45 * 1.5 - 45**2 / (2 * 100)
    assert sip.fields["th"] == pytest.approx(degrees * THPOS_PER_DEG, abs=2)
    assert (sip.fields["x"], sip.fields["y"]) == (0, 0)  # turning on the spot
    left, right = sip.fields["left_vel"], sip.fields["right_vel"]
    assert left == -right and right > 0  # counter-clockwise: the right wheel forward
    # ARIA's rotational velocity from the wheels: (vR - vL) * DiffConvFactor / 2 rad/s
    aria_deg = math.degrees((right - left) * DIFF_CONV["p3dx-sh"] / 2)
    assert aria_deg == pytest.approx(45, abs=0.5)
    assert sip.fields["rot_vel"] == 450  # ROTVEL, deg/s x10


def test_rotate_is_a_rotational_velocity_and_rvel_is_capped_at_rotvelmax() -> None:
    robot, host = _enabled()
    host.send(SETRV, 30)
    host.send(9, 90)  # ROTATE: deg/s, as RVEL
    assert _last_sip(host, 1.0).fields["rot_vel"] == 300


def test_thpos_wraps_at_half_a_turn() -> None:
    robot, host = _enabled(Watchdog=0)
    host.send(DHEAD, 170)
    host.run(4.0)
    host.send(DHEAD, 20)  # 190 degrees in all
    sip = _last_sip(host, 3.0)
    assert sip.fields["th"] == round(-170 * THPOS_PER_DEG)


def test_dhead_head_and_dchead_turn_to_their_goals_and_stop() -> None:
    robot, host = _enabled(Watchdog=0)
    host.send(DHEAD, 90)
    sip = _last_sip(host, 3.0)
    assert sip.fields["th"] == 1024 and not sip.moving
    host.send(HEAD, -45)  # absolute: the shorter way, 135 degrees clockwise
    got = sips(host.run(4.0))
    assert min(s.fields["rot_vel"] for s in got) < 0
    assert got[-1].fields["th"] == -512 and not got[-1].moving
    host.send(DHEAD, 30)
    host.run(0.2)
    host.send(DCHEAD, 30)  # from the setpoint (-15), not from where it is now
    assert _last_sip(host, 3.0).fields["th"] == round(15 * THPOS_PER_DEG)


def test_driving_an_arc_with_vel2() -> None:
    robot, host = _enabled()
    host.send(VEL2, encode_two_bytes(10, 15))  # left 200, right 300 mm/s
    sip = _last_sip(host, 1.5)
    assert (sip.fields["left_vel"], sip.fields["right_vel"]) == (200, 300)
    assert sip.fields["x"] > 0 and _signed15(sip.fields["y"]) > 0 and sip.fields["th"] > 0


# ---------------------------------------------------------------- motors, stops, SETO


def test_motors_disabled_means_no_motion() -> None:
    robot, host = _host()
    for command, arg in ((VEL, 300), (RVEL, 30), (MOVE, 500), (DHEAD, 90),
                         (VEL2, encode_two_bytes(5, 5))):
        host.send(command, arg)
    got = sips(host.run(2.0))
    assert all(s.fields["flags"] & 1 == 0 for s in got)
    assert all((s.fields["x"], s.fields["y"], s.fields["th"], s.fields["left_vel"],
                s.fields["right_vel"], s.moving) == (0, 0, 0, 0, 0, False) for s in got)
    host.send(ENABLE, 1)  # what was sent while the motors were off does not come back
    assert not _last_sip(host, 0.5).moving


def test_enable_0_stops_at_once() -> None:
    robot, host = _enabled()
    host.send(VEL, 300)
    host.run(1.0)
    host.send(ENABLE, 0)
    sip = _last_sip(host, 0.1)
    assert sip.fields["left_vel"] == 0 and not sip.moving and sip.fields["flags"] & 1 == 0


def test_e_stop_stops_at_once_and_flags_until_the_next_motion_command() -> None:
    robot, host = _enabled()
    host.send(VEL, 300)
    x = _last_sip(host, 1.0).fields["x"]
    host.send(E_STOP)
    got = sips(host.run(0.5))
    assert all(s.fields["left_vel"] == 0 and not s.moving for s in got)
    assert all(s.fields["x"] == x for s in got)  # not one more mm
    assert all(s.fields["flags"] & ESTOP_FLAG for s in got)
    assert robot.motors_enabled
    host.send(VEL, 100)
    sip = _last_sip(host, 0.5)
    assert sip.fields["flags"] & ESTOP_FLAG == 0 and sip.moving


def test_watchdog_stops_at_once() -> None:
    robot, host = _enabled()  # Watchdog 2000 ms
    host.send(VEL, 300)
    host.run(1.9)
    got = sips(host.run(0.2))
    assert robot.watchdog_trips and got[-1].fields["left_vel"] == 0 and not got[-1].moving


def test_seto_resets_the_pose_but_not_the_encoders() -> None:
    robot, host = _enabled()
    host.send(VEL2, encode_two_bytes(10, 15))
    host.run(1.5)
    host.send(STOP)
    sip = _last_sip(host, 1.5)
    assert not sip.moving and sip.fields["x"] and sip.fields["th"]
    (before,) = _packets(host.send(ENCODER, 1), 0x90)
    host.send(SETO)
    sip = _last_sip(host, 0.1)
    assert (sip.fields["x"], sip.fields["y"], sip.fields["th"]) == (0, 0, 0)
    (after,) = _packets(host.send(ENCODER, 1), 0x90)
    assert (after["left"], after["right"]) == (before["left"], before["right"])
    host.send(SETO, 1)  # with an argument, as ARIA may send it
    host.send(VEL, 200)
    assert _last_sip(host, 1.0).fields["y"] == 0


def test_close_returns_to_the_origin() -> None:
    robot, host = _enabled()
    host.send(VEL, 300)
    host.run(1.0)
    host.send(2)  # CLOSE
    host.conn.reset()
    host.handshake()
    sip = _last_sip(host, 0.1)
    assert (sip.fields["x"], sip.fields["left_vel"], sip.moving) == (0, 0, False)
    assert robot.encoder_stream == robot.io_stream == 0


# ---------------------------------------------------------------- ENCODER


def test_encoder_1_gives_one_packet_with_ticks_from_ticksmm() -> None:
    robot, host = _enabled()
    host.send(VEL, 300)
    host.run(1.0)  # 150 mm on each wheel
    events = host.send(ENCODER, 1)
    (packet,) = _packets(events, 0x90)
    assert packet["type"] == "ENCODER" and packet["code"] == 0x90
    ticks_mm = int(robot.working["TicksMM"])  # 128
    assert packet["left"] == packet["right"] == pytest.approx(150 * ticks_mm, abs=ticks_mm)
    assert _packets(host.run(1.0), 0x90) == []  # once means once


def test_encoder_2_streams_one_packet_per_sip_until_0() -> None:
    robot, host = _enabled()
    host.send(ENCODER, 2)
    host.send(VEL, -200)
    events = host.run(1.0)
    packets = _packets(events, 0x90)
    assert len(packets) == len(sips(events)) == 10
    lefts = [p["left"] for p in packets]
    assert lefts == sorted(lefts, reverse=True) and lefts[-1] < 0  # backwards: counting down
    host.send(ENCODER, 0)
    assert _packets(host.run(1.0), 0x90) == []


def test_encoder_ticks_follow_each_wheel_and_the_working_ticksmm() -> None:
    robot, host = _enabled()
    host.send(TICKSMM, 200)
    host.send(MOVE, 100)
    host.run(2.0)
    (packet,) = _packets(host.send(ENCODER, 1), 0x90)
    assert packet["left"] == packet["right"] == pytest.approx(100 * 200, abs=1)


def test_turning_ticks_follow_revcount_not_ticksmm() -> None:
    # the manual: RevCount is the differential count for 180 degrees; TicksMM is for distance
    robot, host = _enabled()
    host.send(TICKSMM, 200)
    host.send(REVCOUNT, 24855)  # 1.5 x the FLASH 16570
    host.send(RVEL, 45)
    host.run(1.0)
    (packet,) = _packets(host.send(ENCODER, 1), 0x90)
    assert packet["left"] == -packet["right"] and packet["right"] > 0
    turned = math.radians(robot.drive.th)
    assert packet["right"] == pytest.approx(turned * track_mm("p3dx-sh") / 2 * 128 * 1.5, abs=2)


def test_ticksmm_0_uses_the_model_default() -> None:
    robot, host = _enabled(TicksMM=0)
    assert robot.ticks_mm() == 128
    host.send(MOVE, 100)
    host.run(2.0)
    (packet,) = _packets(host.send(ENCODER, 1), 0x90)
    assert packet["left"] == packet["right"] == 100 * 128


# ---------------------------------------------------------------- IOREQUEST


def test_ioreq_1_gives_one_io_packet_with_the_sip_digital_bytes() -> None:
    robot, host = _host()
    (packet,) = _packets(host.send(IOREQUEST, 1), 0xF0)
    sip = _last_sip(host, 0.1)
    assert packet["type"] == "IO" and packet["code"] == 0xF0
    # nDigIn 4: DIGIN, then the raw FRONTBUMPS, REARBUMPS and IRS bytes (idle high)
    assert packet["digin"] == [sip.fields["digin"], 0xFF, 0xFF, 0xFF] == [0xFF] * 4
    assert packet["digout"] == [sip.fields["digout"]] == [0xFF]
    assert packet["analog"] == list(IO_ANALOG) and len(IO_ANALOG) == 4
    assert _packets(host.run(1.0), 0xF0) == []


def test_digout_shows_in_the_sip_and_the_io_stream() -> None:
    robot, host = _host()
    host.send(IOREQUEST, 2)
    host.send(DIGOUT, encode_two_bytes(0x0F, 0x05))  # low nibble to 0101
    events = host.run(0.5)
    packets = _packets(events, 0xF0)
    assert len(packets) == len(sips(events)) == 5
    assert all(p["digout"] == [0xF5] for p in packets)
    assert sips(events)[-1].fields["digout"] == 0xF5
    host.send(IOREQUEST, 0)
    assert _packets(host.run(0.5), 0xF0) == []


# ---------------------------------------------------------------- determinism and the model


def test_same_commands_same_bytes() -> None:
    def session() -> bytes:
        robot, host = _enabled()
        host.send(ENCODER, 2)
        host.send(VEL2, encode_two_bytes(12, -3))
        host.run(1.3)
        host.send(MOVE, 250, dt=0.05)
        host.send(DHEAD, -60)
        host.run(1.7)
        return bytes(host.raw)

    assert session() == session()


def test_every_model_has_a_wheel_track() -> None:
    assert set(MODELS) <= set(DIFF_CONV)
    for subclass in MODELS:
        assert 150 < track_mm(subclass) < 700


def test_ramp_is_exact_within_a_step() -> None:
    # from 0 toward 300 at 300 mm/s^2 for 0.5 s: 150 mm/s, 37.5 mm
    assert ramp(0.0, 300.0, 300.0, 300.0, 0.5) == (150.0, 37.5)
    # reversing: 100 -> 0 at decel 1000 (0.1 s, 5 mm), then 0 -> -100 at accel 500 (0.2 s)
    v, d = ramp(100.0, -100.0, 500.0, 1000.0, 0.4)
    assert v == -100.0 and d == pytest.approx(5 - 10 - 10)
    # instant when the rate is infinite
    assert ramp(0.0, 300.0, math.inf, math.inf, 0.1) == (300.0, 30.0)


def test_drive_without_the_robot() -> None:
    limits = Limits(750, 300, 300, 100, 100, 100)
    drive = Drive(track=400.0)
    drive.move(200)
    for _ in range(300):
        drive.advance(STEP, limits, 10)
    assert (drive.x, drive.v, drive.trans_goal) == (pytest.approx(200), 0.0, None)
    assert drive.encoders() == (2000, 2000)
