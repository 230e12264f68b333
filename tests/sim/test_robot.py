"""The SimRobot model, in virtual time: real clients' byte sequences, values, faults."""

from __future__ import annotations

from pathlib import Path

import pytest

from p2cfg.errors import LookupFailed, ParamFileError, SettingError
from p2cfg.protocol import (
    CONFIG_FIELD_NAMES,
    ConfigReply,
    CorruptFrame,
    Garbage,
    IdentityReply,
    SipReceived,
    State,
    SyncEcho,
    encode_frame,
    encode_two_bytes,
    parse_config,
)
from p2cfg.sim import faults as faults_mod
from p2cfg.sim.faults import FAULTS, parse_faults
from p2cfg.sim.health import Health
from p2cfg.sim.models import MODELS, flash_defaults, known_models, load_flash_image, model_spec
from p2cfg.sim.robot import SimRobot, garble

from .helpers import VirtualHost, sips

REPO = Path(__file__).resolve().parents[2]
CAPTURE = "aria-client_amrisim-p3dx-sh.hexdump.txt"


def _capture_path(request: pytest.FixtureRequest) -> Path:
    own = REPO / "tests" / "data" / "captures" / CAPTURE
    if own.is_file():
        return own
    return request.getfixturevalue("shared_dir") / "captures" / CAPTURE


def _client_chunks(path: Path) -> list[bytes]:
    from tests.protocol.capture import read_capture

    return read_capture(path)[">"]


# ---------------------------------------------------------------- ARIA


def test_aria_capture_replayed_against_the_sim(request: pytest.FixtureRequest) -> None:
    chunks = _client_chunks(_capture_path(request))
    robot = SimRobot("p3dx-sh", name="Rover")
    host = VirtualHost(robot)
    # SYNC0, SYNC1, SYNC2: echoes and identity
    assert host.send_raw(chunks[0]) == [SyncEcho(0)]
    assert host.send_raw(chunks[1]) == [SyncEcho(1)]
    (ident,) = host.send_raw(chunks[2])
    assert isinstance(ident, IdentityReply)
    assert (ident.identity.name, ident.identity.robot_class, ident.identity.subclass) == (
        "Rover", "Pioneer", "p3dx-sh")
    # OPEN with an int arg, CONFIG with arg 1
    assert host.send_raw(chunks[3], dt=0.1) == []
    (cfg,) = host.send_raw(chunks[4])
    assert isinstance(cfg, ConfigReply)
    assert cfg.config["TransVelMax"] == 750 and not cfg.config.warnings
    # SIPs flow at the SIP cycle
    got = sips(host.run(0.35))
    assert len(got) == 3 and all(s.complete and s.fields["flags"] & 0x1E for s in got)
    # then ARIA's BATTERYINFO, SETV 3000, SETA 300, SETA -300, SETRV 150, SETRA +-100, PULSE
    for chunk in chunks[5:9]:
        host.send_raw(chunk)
    assert robot.commands()[-8:] == [(62, 1), (6, 3000), (5, 300), (5, -300), (10, 150),
                                     (23, 100), (23, -100), (0, None)]
    after = host.config()
    assert after["TransVelMax"] == 2200  # clamped to TransVelTop
    assert (after["TransAccel"], after["TransDecel"]) == (300, 300)
    assert after["RotVelMax"] == 150
    assert (after["RotAccel"], after["RotDecel"]) == (100, 100)
    # ENABLE 0, CLOSE 1: SIPs stop, back to NOCONN, FLASH values back
    host.send_raw(chunks[9])
    host.send_raw(chunks[10])
    assert robot.state is State.NOCONN
    assert sips(host.run(0.5)) == []
    assert robot.working == robot.flash


def test_sip_matches_amrisim_bytes_at_rest(request: pytest.FixtureRequest) -> None:
    from tests.protocol.capture import read_capture

    robot_side = read_capture(_capture_path(request))["<"]
    amr_sip = robot_side[4][:89]
    robot = SimRobot("p3dx-sh", health=Health(open_space=True))  # AMRISim has no map here
    host = VirtualHost(robot)
    host.handshake()
    host.raw.clear()
    host.run(0.1)
    assert bytes(host.raw) == amr_sip  # 16 sonar at 5000 mm, digin/digout 0xFF, temp -127


# ---------------------------------------------------------------- Player


def test_player_bare_open_pulse_close() -> None:
    robot = SimRobot("p2dx")
    host = VirtualHost(robot)
    host.handshake(open_arg=None)
    assert robot.state is State.OPEN
    host.send(0, dt=0.2)  # bare PULSE
    assert len(sips(host.run(0.3))) >= 3
    host.send(2)  # bare CLOSE
    assert robot.state is State.NOCONN
    assert sips(host.run(0.5)) == []
    assert robot.commands() == [(1, None), (0, None), (2, None)]


def test_player_recovers_a_robot_still_connected() -> None:
    robot = SimRobot("p3dx-sh", faults="connected")
    host = VirtualHost(robot)
    # SYNC0 on an open robot is a PULSE: the client sees SIPs, not an echo
    assert host.send(0) == []
    assert sips(host.run(0.25))
    # Player: one bare CLOSE, 400 ms, flush, restart at SYNC0
    host.send(2)
    host.run(0.4)
    assert robot.state is State.NOCONN
    host.handshake(open_arg=None)
    assert robot.state is State.OPEN


def test_open_close_config_bare_or_with_argument() -> None:
    for arg in (None, 1, 0):
        robot = SimRobot()
        host = VirtualHost(robot)
        host.handshake(open_arg=arg)
        assert robot.state is State.OPEN
        assert host.config(arg)["Name"] == "p2cfg-sim"
        host.send(2, arg)
        assert robot.state is State.NOCONN


# ---------------------------------------------------------------- handshake details


def test_out_of_order_sync_restarts_at_sync0() -> None:
    robot = SimRobot()
    host = VirtualHost(robot)
    assert host.send(1) == []  # SYNC1 first: ignored, still NOCONN
    assert host.send(2) == []
    assert robot.state is State.NOCONN
    assert host.send(0) == [SyncEcho(0)]
    assert host.send(0) == [SyncEcho(0)]  # a repeated SYNC0 is echoed again
    assert host.send(1) == [SyncEcho(1)]
    assert host.send(0) == [SyncEcho(0)]  # out of order: restart, answered as a fresh SYNC0
    assert robot.state is State.SYNCED0
    assert host.send(2) == []  # SYNC2 while expecting SYNC1: restart
    assert robot.state is State.NOCONN


def test_bad_checksum_dropped_silently_and_commands_before_sync_ignored() -> None:
    robot = SimRobot()
    host = VirtualHost(robot)
    bad = bytearray(encode_frame(b"\x00"))
    bad[-1] ^= 1
    assert host.send_raw(bytes(bad)) == []
    assert robot.received == []
    assert host.send(18, 1) == []  # CONFIG before the handshake: no answer
    assert robot.commands() == [(18, 1)]


def test_identity_strings_capped_at_19_characters() -> None:
    robot = SimRobot(name="A" * 40)
    host = VirtualHost(robot)
    host.send(0)
    host.send(1)
    (ident,) = host.send(2)
    assert ident.identity.name == "A" * 19
    assert host.conn.last_wire.count(b"\x00") >= 3


def test_unknown_commands_ignored_but_logged() -> None:
    robot = SimRobot()
    host = VirtualHost(robot)
    host.handshake()
    assert host.send(199, 5) == []
    assert host.send(77, b"hello") == []
    assert robot.commands()[-2:] == [(199, 5), (77, b"hello")]
    assert robot.is_open


# ---------------------------------------------------------------- values


def test_config_decodes_to_the_values_given(tmp_path: Path) -> None:
    image = tmp_path / "flash.yaml"
    image.write_text("kind: flash-image\nidentity: {name: Rover, class: Pioneer, subclass: p3dx-sh}\n"
                     "flash:\n  RotKP: 55\n  SerialNumber: \"X123\"\n  DriftFactor: -7\n")
    robot = SimRobot("p3dx-sh", flash=str(image), overrides={"transvelmax": "900"})
    host = VirtualHost(robot)
    host.handshake()
    cfg = host.config()
    expected = dict(flash_defaults(model_spec("p3dx-sh")))
    expected.update(Name="Rover", RotKP=55, SerialNumber="X123", DriftFactor=-7, TransVelMax=900)
    assert cfg.values == expected
    assert cfg.absent == () and cfg.warnings == ()
    assert parse_config(robot.config_bytes()).values == robot.working


def test_flash_image_flat_form_and_errors(tmp_path: Path) -> None:
    flat = tmp_path / "flat.yaml"
    flat.write_text("TransVelMax: 800\nName: Flat\n")
    image = load_flash_image(flat)
    assert image.values == {"TransVelMax": 800, "Name": "Flat"}
    assert SimRobot(flash=image).identity.name == "Flat"
    bad = tmp_path / "bad.yaml"
    bad.write_text("NoSuchField: 1\n")
    with pytest.raises(ParamFileError, match="unknown CONFIG field 'NoSuchField'"):
        load_flash_image(bad)
    big = tmp_path / "big.yaml"
    big.write_text("SipCycle: 300\n")
    with pytest.raises(ParamFileError, match="SipCycle: 300 does not fit a u8"):
        load_flash_image(big)


@pytest.mark.parametrize(
    ("cmd", "arg", "field", "value"),
    [
        (6, 750, "TransVelMax", 750), (6, 5000, "TransVelMax", 2200), (6, -5, "TransVelMax", 750),
        (10, 100, "RotVelMax", 100), (10, 900, "RotVelMax", 500),
        (5, 400, "TransAccel", 400), (5, -250, "TransDecel", 250), (5, -9000, "TransDecel", 2000),
        (23, 60, "RotAccel", 60), (23, -70, "RotDecel", 70), (23, 30000, "RotAccel", 500),
        (82, 50, "RotKP", 50), (83, 21, "RotKV", 21), (84, 3, "RotKI", 3),
        (85, 31, "TransKP", 31), (86, 22, "TransKV", 22), (87, 4, "TransKI", 4),
        (88, 16000, "RevCount", 16000), (89, -12, "DriftFactor", -12), (93, 130, "TicksMM", 130),
        (48, 60, "SonarCycle", 60), (48, 600, "SonarCycle", 40), (50, 2, "HostBaud", 2),
        (50, 9, "HostBaud", 0), (51, 4, "Aux1Baud", 4), (52, 3, "Aux2Baud", 3),
        (53, 1, "Aux3Baud", 1), (38, 730, "GyroCW", 730), (39, 740, "GyroCCW", 740),
        (54, 120, "LowBattery", 120), (25, 15, "GyroRateLimit", 15), (82, -1, "RotKP", 40),
    ],
)
def test_working_value_commands(cmd: int, arg: int, field: str, value: int) -> None:
    robot = SimRobot("p3dx-sh")
    host = VirtualHost(robot)
    host.handshake()
    host.send(cmd, arg)
    assert host.config()[field] == value


def test_enable_sonar_and_motion_in_the_sip() -> None:
    robot = SimRobot()
    host = VirtualHost(robot)
    host.handshake()
    host.send(4, 1)
    host.send(28, 0)
    host.send(11, 300)
    sip = sips(host.run(1.2))[-1]  # up to speed at TransAccel 300 mm/s^2
    assert sip.fields["flags"] == 1 and sip.fields["left_vel"] == sip.fields["right_vel"] == 300
    assert sip.sonar == ()
    host.send(28, 1)
    host.send(28, (2 << 1) | 0)  # array 2 off
    host.send(32, encode_two_bytes(5, -5))  # VEL2 left +5, right -5 (x 20 mm/s)
    sip = sips(host.run(1.2))[-1]  # 300 -> 0 mm/s at TransDecel 300 mm/s^2
    assert sip.fields["flags"] == 1 | (0x1E & ~0x04)
    assert (sip.fields["left_vel"], sip.fields["right_vel"]) == (100, -100)
    host.send(29)  # STOP: rotation ramps down at RotDecel
    sip = sips(host.run(0.5))[-1]
    assert sip.fields["left_vel"] == sip.fields["right_vel"] == 0


def test_close_and_reset_restore_flash() -> None:
    for ending in (2, 253):
        robot = SimRobot()
        host = VirtualHost(robot)
        host.handshake()
        host.send(6, 1200)
        host.send(82, 99)
        assert host.config()["TransVelMax"] == 1200
        host.send(ending)
        assert robot.state is State.NOCONN
        host.conn.reset()  # the client's view (RESET does not end its session by itself)
        host.handshake()
        cfg = host.config()
        assert (cfg["TransVelMax"], cfg["RotKP"]) == (750, 40)


def test_keep_working_values_survives_close_but_not_reset() -> None:
    robot = SimRobot(keep_working=True)
    host = VirtualHost(robot)
    host.handshake()
    host.send(6, 1200)
    host.send(2)  # CLOSE
    host.conn.reset()
    host.handshake()
    assert host.config()["TransVelMax"] == 1200
    robot.link_reset(host.t)  # a new TCP client
    host.conn.reset()
    host.handshake()
    assert host.config()["TransVelMax"] == 1200
    host.send(253)  # RESET: power-on-like, FLASH values again
    host.conn.reset()
    host.handshake()
    assert host.config()["TransVelMax"] == 750


def test_watchdog_stops_motion() -> None:
    robot = SimRobot()
    host = VirtualHost(robot)
    host.handshake()
    host.send(4, 1)
    host.send(11, 400)
    host.run(1.4)  # up to speed at TransAccel 300 mm/s^2
    host.send(0)
    for _ in range(4):  # PULSE every 0.5 s keeps it going
        assert sips(host.run(0.5))[-1].fields["left_vel"] == 400
        host.send(0)
    assert robot.watchdog_trips == []
    tripped_at = host.t + 2.0
    got = sips(host.run(2.3))
    assert robot.watchdog_trips == [pytest.approx(tripped_at)]
    assert got[-1].fields["left_vel"] == 0 and got[-1].fields["right_vel"] == 0
    host.send(11, 100)  # traffic resumes: motion commands work again
    assert sips(host.run(0.5))[-1].fields["left_vel"] == 100  # after its 0.33 s ramp


def test_sip_cycle_from_flash() -> None:
    robot = SimRobot(overrides={"SipCycle": 50})
    host = VirtualHost(robot)
    host.handshake()
    host.run(1.001)
    times = [t for t, e in host.events if isinstance(e, SipReceived)]
    assert len(times) == 20
    assert all(abs((b - a) - 0.05) < 1e-9 for a, b in zip(times, times[1:], strict=False))


# ---------------------------------------------------------------- HOSTBAUD


def test_hostbaud_switch_is_kept_when_the_client_follows() -> None:
    robot = SimRobot()
    host = VirtualHost(robot)
    host.handshake()
    assert robot.baud == 9600
    host.send(50, 2)
    assert robot.baud == 38400
    host.send(0, dt=0.02)  # PULSE at the new rate (no garbling in virtual time)
    host.run(1.0)
    assert robot.baud == 38400 and robot.baud_fallbacks == []
    assert host.config()["HostBaud"] == 2
    host.send(2)  # CLOSE: back to the FLASH rate
    assert robot.baud == 9600


def test_hostbaud_falls_back_after_half_a_second_of_garbage() -> None:
    robot = SimRobot()
    host = VirtualHost(robot)
    host.handshake()
    host.send(50, 4)
    assert robot.baud == 115200
    t0 = host.t
    # the client stayed at 9600: garbled, not heard
    robot.receive(encode_frame(b"\x00"), t0 + 0.1, baud=9600)
    host.run(0.6)
    assert robot.baud == 9600
    assert robot.baud_fallbacks == [pytest.approx(t0 + 0.5)]
    assert host.config()["HostBaud"] == 0


def test_garble_never_makes_a_header() -> None:
    data = bytes(range(256)) * 2
    for a, b in ((9600, 38400), (38400, 9600), (115200, 9600), (19200, 57600)):
        out = garble(data, a, b)
        assert 0xFA not in out and out
    assert garble(data, 9600, 38400) == garble(data, 9600, 38400)
    assert len(garble(data, 115200, 9600)) < len(data)


# ---------------------------------------------------------------- faults


def _handshake_events(robot: SimRobot, tries: int = 6) -> list:
    host = VirtualHost(robot)
    out = []
    for _ in range(tries):
        out += host.send(0, dt=0.01)
    return out


def test_fault_badchecksum_count() -> None:
    robot = SimRobot(faults="badchecksum:3")
    events = [e for e in _handshake_events(robot) if not isinstance(e, Garbage)]
    assert [type(e) for e in events] == [CorruptFrame] * 3 + [SyncEcho] * 3


def test_fault_badchecksum_and_garbage_rate_are_seeded() -> None:
    a = _handshake_events(SimRobot(faults="badchecksum:0.5,garbage:0.5", seed=3), 20)
    b = _handshake_events(SimRobot(faults="badchecksum:0.5,garbage:0.5", seed=3), 20)
    assert a == b
    kinds = {type(e) for e in a}
    assert kinds == {CorruptFrame, Garbage, SyncEcho}


def test_fault_garbage_between_frames() -> None:
    events = _handshake_events(SimRobot(faults="garbage:2"), 3)
    assert [type(e) for e in events] == [Garbage, SyncEcho, Garbage, SyncEcho, SyncEcho]
    assert all(0xFA not in e.data and 1 <= len(e.data) <= 8 for e in events if isinstance(e, Garbage))


def test_fault_drop_bytes() -> None:
    robot = SimRobot(faults="drop:2")
    host = VirtualHost(robot)
    assert host.send(0) == [Garbage(b"\x03\x00\x00\x00")]  # FA FB dropped
    assert host.send(0) == [SyncEcho(0)]
    events = _handshake_events(SimRobot(faults="drop:0.3"), 10)
    assert any(isinstance(e, Garbage) for e in events)


def test_fault_delay_replies_not_sips() -> None:
    robot = SimRobot(faults="delay:0.45")
    host = VirtualHost(robot)
    assert host.send(0) == []
    assert host.run(0.44) == []
    assert host.run(0.02) == [SyncEcho(0)]
    host.send(1)
    host.run(0.5)
    host.send(2)
    host.run(0.5)
    host.send(1, 1)
    start = host.t
    host.send(18, 1)
    host.run(0.45)
    times = [(t - start, type(e)) for t, e in host.events if t >= start]
    assert times[0] == (pytest.approx(0.1), SipReceived)  # the SIP cycle is not delayed
    assert (pytest.approx(0.45), ConfigReply) in times


def test_fault_silent() -> None:
    robot = SimRobot(faults="silent")
    assert _handshake_events(robot) == []
    assert len(robot.received) == 6


def test_fault_connected_streams_sips_at_start() -> None:
    robot = SimRobot(faults="connected")
    host = VirtualHost(robot)
    assert robot.state is State.NOCONN or robot.is_open
    got = sips(host.run(0.55))
    assert robot.is_open and len(got) == 5


def test_fault_baud_sets_the_listening_rate() -> None:
    robot = SimRobot(faults="baud:38400")
    assert robot.baud == 38400 and robot.flash["HostBaud"] == 0
    host = VirtualHost(robot)
    robot.receive(encode_frame(b"\x00"), 0.0, baud=9600)
    assert host.run(0.1) == []
    assert host.send_raw(b"", dt=0) == []
    out = robot.receive(encode_frame(b"\x00"), 0.2, baud=38400)
    assert out == encode_frame(b"\x00")


def test_fault_disconnect_handshake() -> None:
    robot = SimRobot(faults="disconnect:handshake")
    host = VirtualHost(robot)
    assert host.send(0) == [SyncEcho(0)]
    assert host.send(1) == []
    assert robot.disconnected and robot.link_down and robot.disconnect_reason == "handshake"
    assert host.send(0) == []  # dead until the link is reset
    robot.link_reset(host.t)
    assert host.send(0) == [SyncEcho(0)]


def test_fault_disconnect_config_sends_half_a_packet() -> None:
    robot = SimRobot(faults="disconnect:config")
    host = VirtualHost(robot)
    host.handshake()
    host.raw.clear()
    assert host.send(18, 1) == []
    full = encode_frame(b"\x20" + robot.config_bytes())
    assert bytes(host.raw) == full[: len(full) // 2]
    assert robot.link_down and sips(host.run(0.5)) == []


def test_fault_disconnect_command() -> None:
    robot = SimRobot(faults="disconnect:command")
    host = VirtualHost(robot)
    host.handshake()
    host.send(0)
    host.config()
    assert not robot.disconnected
    host.send(6, 900)
    assert robot.disconnected and robot.commands()[-1] == (6, 900)
    assert robot.working["TransVelMax"] == 750  # not applied


def test_fault_ignore() -> None:
    robot = SimRobot(faults=["ignore:SETV", "ignore:82|83"])
    host = VirtualHost(robot)
    host.handshake()
    host.send(6, 900)
    host.send(82, 10)
    host.send(84, 10)
    cfg = host.config()
    assert (cfg["TransVelMax"], cfg["RotKP"], cfg["RotKI"]) == (750, 40, 10)
    assert (6, 900) in robot.commands()


def test_faults_combine_and_parse() -> None:
    f = parse_faults("garbage:0.2,badchecksum:3,drop:0.01,delay:0.45,silent,connected,baud:38400,"
                     "disconnect:handshake|config|command,ignore:SETV")
    assert f.garbage.rate == 0.2 and f.badchecksum.count == 3 and f.drop.rate == 0.01
    assert f.delay == 0.45 and f.silent and f.connected and f.baud == 38400
    assert f.disconnect == {"handshake", "config", "command"} and f.ignore == {6}
    assert parse_faults(f.describe()).describe() == f.describe()
    for bad, message in [("nope", "unknown fault 'nope'"), ("garbage:2.5", "neither a rate"),
                         ("delay:x", "not a number"), ("baud:fast", "not a baud rate"),
                         ("disconnect:later", "not one of"), ("ignore:FOO", "not a command"),
                         ("silent:1", "takes no value"), ("ignore", "needs a command")]:
        with pytest.raises(SettingError, match=message):
            parse_faults(bad)


def test_every_fault_is_documented() -> None:
    doc = faults_mod.__doc__ or ""
    for name in FAULTS:
        assert f"``{name}" in doc, name
    assert set(FAULTS) == {"garbage", "badchecksum", "drop", "delay", "silent", "connected",
                           "baud", "disconnect", "ignore", "stall", "bump"}


# ---------------------------------------------------------------- models


def test_every_model_builds_a_config_that_fits() -> None:
    required = {"p3dx-sh", "p3at-sh", "p2dx", "p2at", "amigo", "amigo-sh", "peoplebot-sh",
                "powerbot-sh", "patrolbot-sh", "seekur"}
    assert required <= set(MODELS)
    for subclass in known_models():
        robot = SimRobot(subclass, name="N" * 30)
        cfg = parse_config(robot.config_bytes())
        assert not cfg.warnings
        assert cfg["SubType"] == subclass[:19] and cfg["Name"] == "N" * 19
        assert cfg["TransVelTop"] == robot.spec.max_vel
        assert cfg["RotVelTop"] == robot.spec.max_rvel
        # every field that fits is sent, in order
        assert tuple(cfg.values) == CONFIG_FIELD_NAMES[: len(cfg.values)]


def test_model_lookup() -> None:
    assert model_spec("P3DX-SH").subclass == "p3dx-sh"
    assert model_spec("lx").subclass == "pioneer-lx"
    assert model_spec("seekur").max_lat_vel == 2200
    assert SimRobot("seekur").flash["LatVelTop"] == 2200
    with pytest.raises(LookupFailed) as info:
        SimRobot("p9zz")
    assert "unknown simulator model 'p9zz'" in str(info.value)
    assert "p3dx-sh" in str(info.value) and "powerbot-sh" in str(info.value)


def test_bad_overrides() -> None:
    with pytest.raises(SettingError, match="unknown CONFIG field 'Speed'"):
        SimRobot(overrides={"Speed": 5})
    with pytest.raises(SettingError, match="not a controller baud rate"):
        SimRobot(baud=12345)
    assert SimRobot(baud=38400).baud == 38400
