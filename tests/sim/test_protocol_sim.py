"""The sim:// pyserial handler: real time, pacing, baud, timeouts, faults."""

from __future__ import annotations

import time

import pytest
import serial

from p2cfg.protocol import (
    ConfigReply,
    Connection,
    IdentityReply,
    Role,
    SendCommand,
    SipReceived,
    SyncEcho,
    encode_frame,
)
from p2cfg.sim import install, live_resources
from p2cfg.sim.protocol_sim import last_robot, share
from p2cfg.sim.robot import SimRobot
from tests.loadsafe import LOADED

from .helpers import read_events, wait_until

install()

SYNC0 = encode_frame(b"\x00")


def open_port(url: str, baud: int = 9600, timeout: float = 0.5) -> serial.SerialBase:
    return serial.serial_for_url(url, baudrate=baud, timeout=timeout)


def handshake(port: serial.SerialBase, conn: Connection) -> list:
    events = []
    for n in (0, 1, 2):
        port.write(conn.send(SendCommand(n)))
        got = read_events(port, conn, lambda ev: bool(ev), 1.0)
        assert got, f"no reply to SYNC{n}"
        events += got
    return events


def test_handshake_open_sips_and_config_over_sim_url() -> None:
    with open_port("sim://p3dx-sh?name=Rover&TransVelMax=900") as port:
        conn = Connection(Role.HOST)
        events = handshake(port, conn)
        assert isinstance(events[-1], IdentityReply) and events[-1].identity.name == "Rover"
        port.write(conn.send(SendCommand(1, 1)))
        port.write(conn.send(SendCommand(18, 1)))
        got = read_events(port, conn, lambda ev: any(isinstance(e, ConfigReply) for e in ev)
                          and sum(isinstance(e, SipReceived) for e in ev) >= 2, 2.0)
        (cfg,) = [e.config for e in got if isinstance(e, ConfigReply)]
        assert cfg["TransVelMax"] == 900 and cfg["Name"] == "Rover"
        robot = last_robot()
        assert robot is not None and robot.commands() == [(1, 1), (18, 1)]
    assert live_resources() == []
    with pytest.raises(serial.PortNotOpenError):
        port.read(1)


def test_pacing_takes_honest_time_and_pace0_does_not() -> None:
    def round_trip(url: str) -> float:
        with open_port(url, baud=9600, timeout=1.0) as port:
            start = time.monotonic()
            port.write(SYNC0)
            assert port.read(6) == SYNC0
            return time.monotonic() - start

    paced = round_trip("sim://p3dx-sh")
    assert paced >= 12 * 10 / 9600 * 0.95  # 6 bytes out, 6 bytes back at 960 bytes/s
    unpaced = round_trip("sim://p3dx-sh?pace=0")
    assert unpaced < paced


def test_a_wrong_client_baud_garbles_both_ways() -> None:
    with open_port("sim://p3dx-sh?fault=baud:38400", baud=9600, timeout=0.3) as port:
        conn = Connection(Role.HOST)
        port.write(SYNC0)
        assert port.read(6) == b""  # the robot heard garbage and said nothing
        robot = last_robot()
        assert robot is not None and robot.received == []
        port.baudrate = 38400
        port.write(SYNC0)
        assert read_events(port, conn, bool, 1.0) == [SyncEcho(0)]
        # a robot at 38400 streaming SIPs read at 9600 is just junk
        port.write(encode_frame(b"\x01"))
        port.write(encode_frame(b"\x02"))
        port.write(encode_frame(b"\x01\x3b\x01\x00"))
        read_events(port, conn, lambda ev: isinstance(ev[-1], IdentityReply) if ev else False, 1.0)
        port.baudrate = 9600
        port.reset_input_buffer()
        port.timeout = 0.35
        junk = port.read(200)
        assert junk and 0xFA not in junk


def test_player_style_baud_scan_finds_the_robot() -> None:
    with open_port("sim://p2dx?fault=baud:19200", timeout=0.2) as port:
        found = None
        for rate in (9600, 38400, 19200, 115200, 57600):
            port.baudrate = rate
            conn = Connection(Role.HOST)
            for _ in range(2):
                port.write(conn.send(SendCommand(0)))
                events = read_events(port, conn, lambda ev: SyncEcho(0) in ev, 0.2)
                if SyncEcho(0) in events:
                    found = rate
                    break
            if found:
                break
        assert found == 19200


def test_read_timeout_in_waiting_and_buffers() -> None:
    with open_port("sim://p3dx-sh?fault=silent", timeout=0.15) as port:
        start = time.monotonic()
        assert port.read(10) == b""
        elapsed = time.monotonic() - start
        assert 0.14 <= elapsed < 0.15 + LOADED  # waited for the timeout, did not hang
        port.timeout = 0
        assert port.read(10) == b"" and port.in_waiting == 0
    with open_port("sim://p3dx-sh?pace=0", timeout=0.5) as port:
        port.write(SYNC0)
        wait_until(lambda: port.in_waiting == 6, 1.0, "the echo")
        port.reset_input_buffer()
        assert port.in_waiting == 0
        port.write(SYNC0)
        port.flush()
        assert port.read(6) == SYNC0
        port.reset_output_buffer()
    for call in (lambda: port.write(b"x"), lambda: port.in_waiting, port.reset_input_buffer):
        with pytest.raises(serial.PortNotOpenError):
            call()


@pytest.mark.parametrize(("delay", "answered"), [(0.35, True), (0.45, False)])
def test_delay_fault_against_a_400ms_sync_timeout(delay: float, answered: bool) -> None:
    with open_port(f"sim://p3dx-sh?pace=0&fault=delay:{delay}", timeout=0.4) as port:
        port.write(SYNC0)
        got = port.read(6)
        assert (got == SYNC0) is answered
        if not answered:
            port.timeout = 0.5
            assert port.read(6) == SYNC0  # it does come, late


def test_disconnect_mid_config_reads_part_then_raises() -> None:
    with open_port("sim://p3dx-sh?fault=disconnect:config", timeout=0.5) as port:
        conn = Connection(Role.HOST)
        handshake(port, conn)
        port.write(conn.send(SendCommand(1, 1)))
        port.write(conn.send(SendCommand(18, 1)))
        data = bytearray()
        with pytest.raises(serial.SerialException, match="disconnected"):
            deadline = time.monotonic() + 2
            while time.monotonic() < deadline:
                data += port.read(64)
        assert b"\xfa\xfb" in data
        with pytest.raises(serial.SerialException):
            port.write(SYNC0)


def test_disconnect_mid_handshake() -> None:
    with open_port("sim://p3dx-sh?fault=disconnect:handshake", timeout=0.5) as port:
        port.write(SYNC0)
        assert port.read(6) == SYNC0
        port.write(encode_frame(b"\x01"))
        with pytest.raises(serial.SerialException):
            port.read(6)


def test_hostbaud_switch_and_fallback_over_sim_url() -> None:
    robot = SimRobot("p3dx-sh")
    url = share(robot)
    with open_port(url, timeout=0.5) as port:
        conn = Connection(Role.HOST)
        handshake(port, conn)
        port.write(conn.send(SendCommand(1, 1)))
        # ARIA: HOSTBAUD at the old rate, switch, PULSE: the robot stays at 38400
        port.write(conn.send(SendCommand(50, 2)))
        port.flush()
        port.baudrate = 38400
        port.write(conn.send(SendCommand(0)))
        port.reset_input_buffer()
        port.write(conn.send(SendCommand(18, 1)))
        got = read_events(port, conn, lambda ev: any(isinstance(e, ConfigReply) for e in ev), 1.5)
        (cfg,) = [e.config for e in got if isinstance(e, ConfigReply)]
        assert cfg["HostBaud"] == 2 and robot.baud == 38400
        # now switch to 115200 but do not follow: after ~0.5 s it falls back to 38400
        port.write(conn.send(SendCommand(50, 4)))
        port.flush()
        port.baudrate = 9600
        port.write(conn.send(SendCommand(0)))  # garbled at the robot
        wait_until(lambda: (port.in_waiting, robot.baud == 38400)[1], 2.0, "the fall-back")
        assert robot.baud_fallbacks
        port.baudrate = 38400
        port.reset_input_buffer()
        port.write(conn.send(SendCommand(18, 1)))
        got = read_events(port, conn, lambda ev: any(isinstance(e, ConfigReply) for e in ev), 1.5)
        assert [e.config["HostBaud"] for e in got if isinstance(e, ConfigReply)] == [2]
    assert [c for c, _ in robot.commands()].count(50) == 2


def test_shared_robot_keeps_streaming_between_opens() -> None:
    robot = SimRobot("p3dx-sh")
    url = share(robot)
    with open_port(url) as port:
        conn = Connection(Role.HOST)
        handshake(port, conn)
        port.write(conn.send(SendCommand(1, 1)))
        port.flush()
    assert robot.is_open  # a serial client that just closes its port leaves it open
    with open_port(url) as port:
        conn = Connection(Role.HOST)
        port.write(conn.send(SendCommand(0)))
        got = read_events(port, conn, lambda ev: any(isinstance(e, SipReceived) for e in ev), 1.0)
        assert any(isinstance(e, SipReceived) for e in got)
        assert not any(isinstance(e, SyncEcho) for e in got)


def test_bad_urls() -> None:
    with pytest.raises(serial.SerialException, match="unknown simulator model 'nosuch'.*p3dx-sh"):
        serial.serial_for_url("sim://nosuch")
    with pytest.raises(serial.SerialException, match="unknown fault"):
        serial.serial_for_url("sim://p3dx-sh?fault=explode")
    with pytest.raises(serial.SerialException, match="unknown CONFIG field"):
        serial.serial_for_url("sim://p3dx-sh?colour=red")
    with pytest.raises(serial.SerialException, match="not a shared robot"):
        serial.serial_for_url("sim://p3dx-sh?robot=999999")


def test_garbage_fault_still_connects_with_the_link() -> None:
    link = pytest.importorskip("p2cfg.link")
    info = link.identify_robot("sim://p3dx-sh?fault=garbage:0.5,badchecksum:1&seed=1", timeout=5.0)
    assert info.identity.subclass == "p3dx-sh"
    robot = last_robot()
    assert robot is not None and robot.commands()[-1] == (2, 1)  # the link closed politely
    assert info.garbage_bytes > 0
