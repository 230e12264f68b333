"""FLASH image files: rendering, reading, validation, file names, the real capture."""

from __future__ import annotations

from pathlib import Path

import pytest

from p2cfg.errors import ParamFileError
from p2cfg.flash import (
    _parse_text,
    default_image_name,
    image_problems,
    read_image,
    render_image,
    safe_stem,
    write_new,
    yaml_str,
)
from p2cfg.protocol import ConfigReply, Connection, Role, parse_config
from p2cfg.protocol.framing import NEED_DATA
from p2cfg.yamlio import load_yaml

from ..protocol.capture import read_capture

CAPTURE = Path(__file__).resolve().parents[1] / "data" / "captures" / "aria-client_amrisim-p3dx-sh.hexdump.txt"


def capture_config():
    conn = Connection(Role.HOST)
    for chunk in read_capture(CAPTURE)["<"]:
        conn.receive_data(chunk)
    while (event := conn.next_event()) is not NEED_DATA:
        if isinstance(event, ConfigReply):
            return event.config
    raise AssertionError("no CONFIG packet in the capture")


class FakeInfo:
    """What pull_text needs of a RobotInfo."""

    def __init__(self, name: str, cls: str, sub: str, port: str = "socket://127.0.0.1:8101"):
        from p2cfg.protocol import Identity

        self.identity = Identity(name, cls, sub)
        self.port = port
        self.simulator = (True, "test")


def test_the_real_capture_pulls_into_a_valid_image(tmp_path):
    from p2cfg.flash import pull_text
    from p2cfg.sim.models import load_flash_image

    config = capture_config()
    text, image = pull_text(FakeInfo("AMRISim", "Pioneer", "p3dx-sh"), config,
                            date="2026-01-02T03:04:05Z", tool="p2cfg test")
    assert image_problems(_parse_text(text)) == []
    assert image.absent == ["PDBPort", "GyroRateLimit", "HighTemperatureShutdown", "PowerBits",
                            "BatteryType", "StateOfChargeLow", "StateOfChargeShutdown",
                            "FirmwareBootloaderVersion", "ConfigFlags", "GyroFWVersion"]
    assert "  absent: [PDBPort, GyroRateLimit, HighTemperatureShutdown," in text
    path = tmp_path / "AMRISim.flash.yaml"
    path.write_text(text)
    back = read_image(path)
    assert back.values == dict(config.values)
    assert "PDBPort" not in back.values
    assert back.identity == {"name": "AMRISim", "class": "Pioneer", "subclass": "p3dx-sh"}
    # the simulator's loader reads it too
    sim = load_flash_image(path)
    assert sim.values == dict(config.values) and sim.name == "AMRISim"


def test_render_is_deterministic_and_grouped_with_units():
    values = dict(capture_config().values)
    a = render_image(values, identity={"name": "R"}, source={"tool": "t", "date": "d"})
    b = render_image(dict(reversed(list(values.items()))), identity={"name": "R"},
                     source={"tool": "t", "date": "d"})
    assert a == b
    assert "  TransVelMax: 3000                # mm/s, push: SETV 6\n" in a
    assert "  SerialNumber: SIM                # read-only\n" in a
    assert "  Watchdog: 2000                   # ms, FLASH only\n" in a
    assert a.index("# Identity and versions") < a.index("# Intrinsic (top) limits") < a.index("# Current limits")


@pytest.mark.parametrize("text", ["", "yes", "No", "null", "1.0", "0x10", "a: b", "#x", "-", "S.",
                                  " lead", "it's", 'q"uote', "back\\slash", "\x01ctl", "tab\there",
                                  "1e3", "~", "[x]", "{y}", "&a", "*b", "!t", "%p", "@a", "`b",
                                  "p3dx-sh", "S.0", "SIM-1.0", "Rover"])
def test_strings_round_trip_through_yaml(text):
    doc = load_yaml(f"k: {yaml_str(text)}\n")
    assert doc.ok, doc.problems
    assert doc.data == {"k": text}


def test_hostile_robot_strings_make_a_safe_image():
    values = {"Type": "Pioneer", "SubType": "p3dx-sh", "Name": "x\n# injected: 1"}
    text = render_image(values, identity={"name": "x\n# injected: 1"})
    data = _parse_text(text)
    assert data["flash"]["Name"] == "x\n# injected: 1"
    assert "injected" not in data
    assert "\n# injected" not in text.split("kind:")[0]  # the title comment is escaped


@pytest.mark.parametrize("name,stem", [
    ("Rover", "Rover"), ("../../etc/passwd", "etc_passwd"), ("..", "robot"), ("", "robot"),
    ("a/b\\c", "a_b_c"), ("nul\x00x", "nul_x"), ("\x1b[31mred", "31mred"), (".hidden", "hidden"),
    ("x" * 200, "x" * 64), ("My Robot", "My_Robot"), ("p3dx-sh", "p3dx-sh"),
])
def test_safe_stem(name, stem):
    assert safe_stem(name) == stem
    assert default_image_name(name) == stem + ".flash.yaml"


def test_write_new_refuses_to_overwrite(tmp_path):
    path = tmp_path / "a.flash.yaml"
    write_new(path, "one\n")
    with pytest.raises(ParamFileError, match="already exists"):
        write_new(path, "two\n")
    assert path.read_text() == "one\n"
    write_new(path, "two\n", force=True)
    assert path.read_text() == "two\n"
    assert [p.name for p in tmp_path.iterdir()] == ["a.flash.yaml"]  # no temporary files left


@pytest.mark.parametrize("body,message", [
    ("kind: flash-image\nflash:\n  TransVelMax: 70000\n", "flash.TransVelMax: 70000 is greater than"),
    ("kind: flash-image\nflash:\n  Bogus: 1\n", "Bogus"),
    ("kind: flash-image\nflash:\n  Name: " + "x" * 20 + "\n", "flash.Name"),
    ("kind: flash-image\nflash:\n  HostBaud: 5\n", "flash.HostBaud: 5 is greater than the maximum 4"),
    ("kind: flash-image\nflash:\n  DriftFactor: -40000\n", "flash.DriftFactor"),
    ("kind: flash-image\nflash:\n  TicksMM: \"128\"\n", "flash.TicksMM"),
    ("kind: robot-type\nflash: {}\n", "kind"),
    ("kind: flash-image\n", "'flash' is a required property"),
])
def test_invalid_images_are_refused(tmp_path, body, message):
    path = tmp_path / "bad.yaml"
    path.write_text(body)
    with pytest.raises(ParamFileError) as info:
        read_image(path)
    assert message in str(info.value) + info.value.hint


def test_config_packet_values_from_bytes_validate():
    # every field at its wire extreme still validates where the schema only bounds the wire
    config = parse_config(bytes.fromhex(
        "50696f6e65657200703364782d73680053494d0000ffffffff"))
    text = render_image(dict(config.values))
    assert image_problems(_parse_text(text)) == []
