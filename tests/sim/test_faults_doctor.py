"""The simulator's health faults (issue 23, "The simulator"): each one changes the bytes the
robot sends as diagnostics.md says a real controller does, seen by a real client
(p2cfg's Link on a ``sim://`` port) and, where the spec gives bytes, as golden frames."""

from __future__ import annotations

from typing import Any

import pytest
from click.testing import CliRunner

from p2cfg.errors import SettingError
from p2cfg.link import Link
from p2cfg.protocol import SipReceived
from p2cfg.protocol.connection import ConfigReply, OtherPacket
from p2cfg.sim.health import OPTIONS, Health, battery_system, parse_health
from p2cfg.sim.robot import SimRobot

from .helpers import VirtualHost, sips

ENABLE, ENCODER, IOREQUEST, SONAR, GYRO, VEL = 4, 19, 40, 28, 58, 11


def _sips(url: str, *commands: tuple[int, int], seconds: float = 0.55) -> list[Any]:
    """The SIPs a real client gets from ``sim://URL`` after ``commands``."""
    import p2cfg.sim

    p2cfg.sim.install()
    sep = "&" if "?" in url else "?"
    link = Link(f"sim://{url}{sep}clock=virtual")
    try:
        link.connect()
        for command, arg in commands:
            link.send(command, arg)
        return [e.sip for e in link.events(seconds) if isinstance(e, SipReceived)]
    finally:
        link.close()


def _last(url: str, *commands: tuple[int, int]) -> dict[str, int]:
    return dict(_sips(url, *commands)[-1].fields)


def _host(model: str = "p3dx-sh", **health: Any) -> tuple[SimRobot, VirtualHost]:
    robot = SimRobot(model, health=Health(**health))
    host = VirtualHost(robot)
    host.handshake()
    return robot, host


# ---------------------------------------------------------------- the healthy default


def test_a_healthy_robot_reports_healthy_values() -> None:
    sip = _sips("p3dx-sh", (ENABLE, 1), (SONAR, 1))[-1]
    f = sip.fields
    assert (f["battery"], f["battery_x10"]) == (130, 130)
    assert f["flags"] & 0x1 and not f["flags"] & 0x0860  # motors on, no e-stop, not hot
    assert f["stall_bumpers"] == 0 and f["fault_flags"] == 0
    assert f["temperature"] == -127  # no sensor, as AMRISim sends
    ranges = dict(sip.sonar)
    assert len(ranges) == 16 and all(300 < r < 5000 for r in ranges.values())


def test_a_healthy_24v_powerbot_reports_its_real_voltage_and_a_12v_scale() -> None:
    assert battery_system("powerbot-sh") == 24 and battery_system("p3dx-sh") == 12
    f = _last("powerbot-sh")
    assert (f["battery"], f["battery_x10"], f["fault_flags"]) == (130, 260, 0)


def test_healthy_sonar_readings_vary_and_no_disc_is_stuck() -> None:
    got = _sips("p3dx-sh", (SONAR, 1), seconds=1.05)
    per_disc: dict[int, set[int]] = {}
    for sip in got:
        for disc, rng in sip.sonar:
            per_disc.setdefault(disc, set()).add(rng)
    assert sorted(per_disc) == list(range(16))
    assert all(len(ranges) > 1 for ranges in per_disc.values())


# ---------------------------------------------------------------- battery


@pytest.mark.parametrize(("url", "battery", "x10", "low"), [
    ("p3dx-sh?battery=12.6", 126, 126, False),
    ("p3dx-sh?battery=10.4", 104, 104, True),  # below ShutdownVoltage 110: FAULTFLAGS bit 3
    ("powerbot-sh?battery=25.5", 127, 255, False),  # ROS p2os would warn: < 11.75 on 12 V
    ("powerbot-sh?battery=21.0", 105, 210, True),
])
def test_battery(url: str, battery: int, x10: int, low: bool) -> None:
    f = _last(url)
    assert (f["battery"], f["battery_x10"]) == (battery, x10)
    assert bool(f["fault_flags"] & 0x08) is low


def test_battery_follows_the_working_shutdown_voltage() -> None:
    assert _last("p3dx-sh?battery=11.2&ShutdownVoltage=115")["fault_flags"] == 0x08
    assert _last("p3dx-sh?battery=11.2")["fault_flags"] == 0


# ---------------------------------------------------------------- e-stop, stall, bumpers


def test_estop_sets_flags_bits_5_and_6_and_refuses_enable() -> None:
    f = _last("p3dx-sh?estop=1", (ENABLE, 1))
    assert f["flags"] & 0x60 == 0x60 and not f["flags"] & 1
    robot, host = _host(estop=True)
    host.send(ENABLE, 1)
    host.send(VEL, 200)
    host.run(0.5)
    assert not robot.motors_enabled and robot.drive.x == 0


@pytest.mark.parametrize(("wheel", "bits"), [("left", 0x0001), ("right", 0x0100), ("both", 0x0101)])
def test_stall(wheel: str, bits: int) -> None:
    assert _last(f"p3dx-sh?stall={wheel}")["stall_bumpers"] == bits


def test_bumpers_are_held_as_sent_like_the_patrolbot_snapshot() -> None:
    # diagnostics.md: a PatrolBot at its charger sends stall_value 4096 (bit 12) at idle
    f = _last("patrolbot-sh?bumpers=1000")
    assert f["stall_bumpers"] == 4096
    assert _last("p3dx-sh?bumpers=0x0206&stall=right")["stall_bumpers"] == 0x0306


def test_invert_bumps_sets_every_sip_bumper_bit_but_not_the_raw_io_bits() -> None:
    robot, host = _host(invert_bumps=True)
    host.run(0.15)
    assert sips(host.run(0.1))[-1].fields["stall_bumpers"] == 0xFEFE
    (io,) = [e for e in host.send(IOREQUEST, 1) if isinstance(e, OtherPacket)]
    # nDigIn 4: DIGIN, FRONTBUMPS, REARBUMPS, IRS (raw inputs, idle high), nDigOut 1, DIGOUT
    assert io.data[:8] == bytes((4, 0xFF, 0xFF, 0xFF, 0xFF, 1, 0xFF, 4))


def test_io_packet_raw_bumper_bits_go_low_when_triggered() -> None:
    robot, host = _host(bumpers=0x1002)
    (io,) = [e for e in host.send(IOREQUEST, 1) if isinstance(e, OtherPacket)]
    assert io.type == 0xF0
    # FRONTBUMPS: SIP bit 12 is high-byte bit 4; REARBUMPS: SIP bit 1
    assert io.data[2:4] == bytes((0xFF & ~0x10, 0xFF & ~0x02))
    # with InvertBumps wrong, a bit the SIP sends is one that is NOT pressed
    robot, host = _host(bumpers=0xFEFC, invert_bumps=True)
    (io,) = [e for e in host.send(IOREQUEST, 1) if isinstance(e, OtherPacket)]
    assert io.data[2:4] == bytes((0xFF, 0xFD))


def _frame(body: bytes) -> bytes:
    """A packet as the spec frames it: FA FB, count, body, checksum (16-bit big-endian pair
    sum, an odd last byte XORed in)."""
    total = sum((body[i] << 8) | body[i + 1] for i in range(0, len(body) - 1, 2)) & 0xFFFF
    if len(body) % 2:
        total ^= body[-1]
    return bytes((0xFA, 0xFB, len(body) + 2)) + body + total.to_bytes(2, "big")


def test_io_packet_golden_bytes() -> None:
    # the manual's layout: nDigIn, DIGIN, FRONTBUMPS, REARBUMPS, IRS, nDigOut, DIGOUT, nAn, analogs
    robot, host = _host()
    host.raw.clear()
    host.send(IOREQUEST, 1)
    body = bytes((0xF0, 4, 0xFF, 0xFF, 0xFF, 0xFF, 1, 0xFF, 4)) + bytes(8)
    assert bytes(host.raw) == _frame(body)
    assert _frame(bytes.fromhex("2A2B026162")) == bytes.fromhex("FAFB072A2B0261622CEE")  # spec #21


# ---------------------------------------------------------------- sonar


def test_sonar_dead_discs_never_fire() -> None:
    got = _sips("p3dx-sh?sonar_dead=3,7", (SONAR, 1), seconds=1.05)
    seen = {disc for sip in got for disc, _ in sip.sonar}
    assert seen == set(range(16)) - {3, 7}


def test_sonar_stuck_disc_always_reads_the_same() -> None:
    got = _sips("p3dx-sh?sonar_stuck=4", (SONAR, 1), seconds=1.05)
    stuck = {rng for sip in got for disc, rng in sip.sonar if disc == 4}
    other = {rng for sip in got for disc, rng in sip.sonar if disc == 5}
    assert len(stuck) == 1 and len(other) > 1


def test_open_space_reads_maximum_range_everywhere() -> None:
    sip = _sips("p3dx-sh?open_space=1", (SONAR, 1))[-1]
    assert {rng for _, rng in sip.sonar} == {5000}


# ---------------------------------------------------------------- gyro, temperature, faults


def test_gyro_fault_sets_faultflags_bit_4_and_stops_gyro_packets() -> None:
    robot = SimRobot("p3dx-sh", overrides={"GyroType": 1})
    host = VirtualHost(robot)
    host.handshake()
    host.send(GYRO, 1)
    events = host.run(0.35)
    gyro = [e for e in events if isinstance(e, OtherPacket) and e.type == 0x98]
    assert len(gyro) == len(sips(events)) == 3
    assert gyro[0].data == bytes((4,)) + bytes((0x00, 0x02, 25)) * 4  # 512 at rest, 25 C
    assert sips(events)[-1].fields["fault_flags"] == 0
    faulty = SimRobot("p3dx-sh", overrides={"GyroType": 1}, health=Health(gyro_fault=True))
    host = VirtualHost(faulty)
    host.handshake()
    host.send(GYRO, 1)
    events = host.run(0.35)
    assert not [e for e in events if isinstance(e, OtherPacket) and e.type == 0x98]
    assert sips(events)[-1].fields["fault_flags"] == 0x10


def test_gyro_fault_keeps_a_firmware_gyro_off() -> None:
    f = _last("p3dx-sh?gyro_fault=1&GyroType=2", (GYRO, 1))
    assert f["fault_flags"] == 0x10


@pytest.mark.parametrize(("c", "hot"), [(45, False), (80, False), (81, True), (-20, False)])
def test_temperature(c: int, hot: bool) -> None:
    f = _last(f"p3dx-sh?temperature={c}")  # HighTemperatureShutdown 80
    assert f["temperature"] == c
    assert bool(f["flags"] & 0x0800) is hot and bool(f["fault_flags"] & 0x02) is hot


def test_faultflags_are_held() -> None:
    assert _last("p3dx-sh?faultflags=0600")["fault_flags"] == 0x0600
    assert _last("p3dx-sh?faultflags=0001&gyro_fault=1")["fault_flags"] == 0x0011


# ---------------------------------------------------------------- encoders, CONFIG size


@pytest.mark.parametrize("wheel", ["left", "right"])
def test_encoder_dead_wheel_count_does_not_change_under_motion(wheel: str) -> None:
    robot, host = _host(encoder_dead=frozenset((wheel,)))
    host.send(ENABLE, 1)
    host.send(VEL, 200)
    host.run(1.0)
    (packet,) = [e for e in host.send(ENCODER, 1) if isinstance(e, OtherPacket)]
    left = int.from_bytes(packet.data[:4], "little", signed=True)
    right = int.from_bytes(packet.data[4:8], "little", signed=True)
    dead, alive = (left, right) if wheel == "left" else (right, left)
    assert dead == 0 and alive > 10000


@pytest.mark.parametrize(("big", "at_least_128"), [("1", True), ("0", False)])
def test_big_packets(big: str, at_least_128: bool) -> None:
    robot = SimRobot("p3dx-sh", health=parse_health([("big_packets", big)]))
    host = VirtualHost(robot)
    host.handshake()
    host.raw.clear()
    (reply,) = [e for e in host.send(18, 1) if isinstance(e, ConfigReply)]
    count = host.raw[2]
    assert (count >= 128) is at_least_128
    assert reply.config["Type"] == "Pioneer"
    if not at_least_128:
        assert reply.config.absent and "HighTemperatureShutdown" in reply.config.absent


# ---------------------------------------------------------------- stale close


def test_stale_close_refuses_until_close_and_the_close_loop() -> None:
    robot = SimRobot("p3dx-sh", health=Health(stale_close=True))
    host = VirtualHost(robot)
    assert host.send(0) == [] and host.send(0, dt=0.5) == []  # no SYNC0 echo
    host.send(2, 1)  # CLOSE: the close loop runs
    assert host.send(0, dt=0.1) == []
    host.run(0.5)
    host.handshake()
    assert robot.is_open


def test_stale_close_after_an_unclean_close_the_next_link_fails_the_one_after_works() -> None:
    robot = SimRobot("p3dx-sh", health=Health(stale_close=True))
    robot.stale = False  # a robot that has been up a while
    host = VirtualHost(robot)
    host.handshake()
    robot.link_reset(host.t)  # the client left without CLOSE
    host = VirtualHost(robot, host.t + 0.1)
    assert host.send(0) == []  # refused
    robot.link_reset(host.t)  # that client gives up
    host = VirtualHost(robot, host.t + 0.1)
    host.handshake()
    assert robot.is_open
    host.send(2, 1)  # a clean CLOSE leaves nothing stale
    robot.link_reset(host.t)
    VirtualHost(robot, host.t).handshake()
    assert robot.is_open


# ---------------------------------------------------------------- parsing, URL and CLI


@pytest.mark.parametrize(("option", "value", "message"), [
    ("battery", "x", "expected a number 0..51"),
    ("battery", "-1", "expected a number 0..51"),
    ("stall", "middle", "use left, right or both"),
    ("bumpers", "zz", "expected 16 bits in hexadecimal"),
    ("bumpers", "0101", "bits 0101 are not bumper bits"),
    ("estop", "maybe", "use 1 or 0"),
    ("sonar_dead", "a,b", "expected sonar disc numbers"),
    ("sonar_stuck", "1,2", "one disc number"),
    ("temperature", "300", "expected a number -127..127"),
    ("encoder_dead", "both", "use left or right"),
    ("faultflags", "10000", "expected 16 bits in hexadecimal"),
])
def test_bad_values_are_clear_errors(option: str, value: str, message: str) -> None:
    with pytest.raises(SettingError, match=message):
        parse_health([(option, value)])


def test_model_limits() -> None:
    with pytest.raises(SettingError, match="a 12 V robot .* reports at most 25.5 V"):
        SimRobot("p3dx-sh", health=Health(battery=30.0))
    SimRobot("powerbot-sh", health=Health(battery=30.0))
    with pytest.raises(SettingError, match="sonar_dead: disc 16 does not exist on a p3dx-sh"):
        SimRobot("p3dx-sh", health=Health(sonar_dead=frozenset((16,))))


def test_bad_url_option_is_a_serial_error_with_the_message() -> None:
    import serial

    import p2cfg.sim

    p2cfg.sim.install()
    with pytest.raises(serial.SerialException, match="sim option stall='up'"):
        serial.serial_for_url("sim://p3dx-sh?stall=up")


@pytest.mark.parametrize("option", sorted(OPTIONS))
def test_every_option_is_a_sim_cli_option(option: str) -> None:
    from p2cfg.cli.sim import sim

    flags = {opt for param in sim.params for opt in getattr(param, "opts", ())}
    assert "--" + option.replace("_", "-") in flags


@pytest.mark.parametrize(("args", "message"), [
    (["--battery", "x"], "sim option battery='x': expected a number 0..51"),
    (["--stall", "up"], "sim option stall='up': use left, right or both"),
    (["--bumpers", "0001"], "sim option bumpers='0001': bits 0001 are not bumper bits"),
    (["--sonar-dead", "99"], "sim option sonar_dead: disc 99 does not exist on a p3dx-sh"),
])
def test_sim_cli_bad_values_exit_1_without_a_traceback(args: list[str], message: str) -> None:
    from p2cfg.cli import cli

    result = CliRunner().invoke(cli, ["sim", "--listen", "127.0.0.1:0", *args])
    assert result.exit_code == 1
    assert f"p2cfg: error: {message}" in result.output
    assert "Traceback" not in result.output


def test_sim_cli_options_reach_the_robots() -> None:
    from p2cfg.cli.sim import _make_robots, sim

    ctx = sim.make_context("sim", ["--battery", "24.5", "--estop", "--model", "powerbot-sh",
                                   "--sonar-dead", "1,2", "--big-packets", "0"])
    given = {k: v for k, v in ctx.params.items() if k in OPTIONS and v is not None}
    assert given == {"battery": "24.5", "estop": True, "sonar_dead": "1,2", "big_packets": "0"}
    health = parse_health((k, "1" if v is True else v) for k, v in given.items())
    (robot,) = _make_robots("powerbot-sh", 1, name=None, flash=None, faults=[], seed=0, trace=None,
                            keep_working=False, physics=None, truth=None, health=health)
    assert robot.health.describe() == "battery=24.5 estop=1 sonar_dead=1,2 big_packets=0"
    assert robot.sip_fields()["battery_x10"] == 245


# ---------------------------------------------------------------- negative pose (issue 23 fidelity)


def test_negative_pose_goes_out_as_16_bit_twos_complement_like_amrisim() -> None:
    robot, host = _host(open_space=True)
    robot.drive.y, robot.drive.x = -64.0, -1.0
    host.raw.clear()
    host.run(0.1)
    wire = bytes(host.raw)
    assert wire[:4] == bytes((0xFA, 0xFB, wire[2], 0x32))
    assert wire[4:8] == bytes.fromhex("FFFF C0FF".replace(" ", ""))  # x = -1, y = -64 (0xFFC0)
    sip = sips(host.run(0.1))[-1]
    y = sip.fields["y"]
    assert int.from_bytes(y.to_bytes(2, "little"), "little", signed=True) == -64
    low15 = y & 0x7FFF
    assert (low15 - 0x8000 if low15 >= 0x4000 else low15) == -64  # ARIA's reading still works


def test_stale_close_seen_by_a_real_client_send_close_wait_retry() -> None:
    import p2cfg.sim
    from p2cfg.errors import HandshakeError
    from p2cfg.protocol import Connection, Role

    p2cfg.sim.install()
    link = Link("sim://p3dx-sh?stale_close=1&clock=virtual", timeout=2, baud_rates=[9600])
    try:
        with pytest.raises(HandshakeError, match="timed out during SYNC0"):
            link.connect()
        link.send(2, 1)  # CLOSE, then wait for the close loop
        list(link.events(0.6))
        link.conn = Connection(Role.HOST)
        assert link.connect().as_dict()["name"] == "p2cfg-sim"
    finally:
        link.close()


def test_stale_close_on_the_tcp_server_fails_every_other_reconnect() -> None:
    from p2cfg.protocol import SyncEcho
    from p2cfg.sim.server import ServerThread, SimServer

    from .helpers import wait_until
    from .test_server_cli import SocketClient

    def refused(address: tuple[str, int]) -> bool:
        """Whether SYNC0 goes unanswered (a client turned away while the server has not
        yet seen the last one leave connects again)."""
        import time

        for _ in range(40):
            client = SocketClient(address)
            try:
                client.send(0)
                client.read_until(lambda ev: SyncEcho(0) in ev, 0.6)
                return False
            except AssertionError:
                return True
            except ConnectionError:
                time.sleep(0.05)
            finally:
                client.close()
        raise AssertionError("the server kept turning clients away")

    robot = SimRobot("p3dx-sh", health=Health(stale_close=True))
    server = SimServer()
    address = server.add_tcp(robot, "127.0.0.1", 0)
    with ServerThread(server):
        assert refused(address)  # at start: as if a client had just left without CLOSE
        wait_until(lambda: not robot.stale, 2.0, "the refused link to end")
        b = SocketClient(address)
        b.handshake()
        b.send(1, 1)
        wait_until(lambda: robot.is_open, 2.0, "the session to open")
        b.close()  # gone without CLOSE
        wait_until(lambda: robot.stale, 2.0, "the robot to notice")
        assert refused(address)
        wait_until(lambda: not robot.stale, 2.0, "the refused link to end")
        c = SocketClient(address)
        c.handshake()
        c.send(2, 1)  # a clean CLOSE
        c.close()
        assert not refused(address)


def test_p2cfg_sim_serves_robots_with_the_health_options(monkeypatch: pytest.MonkeyPatch) -> None:
    import p2cfg.cli.sim as sim_cli
    from p2cfg.cli import cli

    served: list[Any] = []

    def serve(server: Any, robots: list[Any], *args: Any, **kwargs: Any) -> bool:
        served.extend(robots)
        server.close()
        return False

    monkeypatch.setattr(sim_cli, "_serve", serve)
    result = CliRunner().invoke(cli, [
        "sim", "--listen", "127.0.0.1:0", "--count", "2", "--model", "patrolbot-sh",
        "--bumpers", "1000", "--invert-bumps", "--stall", "right", "--temperature", "85",
        "--faultflags", "0080", "--gyro-fault", "--encoder-dead", "left", "--stale-close"])
    assert result.exit_code == 0, result.output
    assert len(served) == 2 and served[0].health is not served[1].health
    for robot in served:
        f = robot.sip_fields()
        assert f["stall_bumpers"] == 0x1000 | 0x0100 and f["temperature"] == 85
        assert f["fault_flags"] == 0x0080 | 0x10 | 0x02 and f["flags"] & 0x0800
        assert robot.health.encoder_dead == {"left"} and robot.stale


def test_a_shared_robot_takes_health_options_from_the_url() -> None:
    import serial

    import p2cfg.sim
    from p2cfg.sim.protocol_sim import share

    p2cfg.sim.install()
    robot = SimRobot("p3dx-sh")
    url = share(robot) + "&estop=1"
    port = serial.serial_for_url(url)
    port.close()
    assert robot.health.estop
    with pytest.raises(serial.SerialException, match="sonar_stuck: disc 20"):
        serial.serial_for_url(share(robot) + "&sonar_stuck=20")
