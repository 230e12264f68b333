"""The command table as data, argument parsing and the checks before sending."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from p2cfg.commandtable import (
    BY_NAME,
    BY_NUMBER,
    COMMANDS,
    ArgumentSyntaxError,
    Motion,
    help_text,
    lookup,
    names,
    parse_bytes,
    prepare,
)
from p2cfg.errors import EXIT_USAGE, RefusedCommand
from p2cfg.protocol import Arg, Command
from p2cfg.replies import parse_packet_type


def test_numbers_and_names_are_unique() -> None:
    assert len(BY_NUMBER) == len(COMMANDS)
    all_names = names()
    assert len(all_names) == len(set(all_names))
    for spec in COMMANDS:
        assert 0 <= spec.number <= 255
        assert spec.meaning and spec.families


def test_every_protocol_command_is_in_the_table() -> None:
    for member in Command:
        assert member.value in BY_NUMBER, member
        assert member.name in BY_NAME, member


def test_lateral_velocity_is_motion_and_setlatv_is_not_its_name() -> None:
    # ARIA ArCommands.h: LATVEL = 110 "sets the lateral velocity"; SETLATV = 0 "set max.
    # lat. vel. (not available yet)": calling 110 SETLATV makes a motion command look like
    # a limit setting
    assert BY_NUMBER[110].name == "LATVEL" and BY_NUMBER[110].moves
    assert "SETLATV" not in BY_NAME
    with pytest.raises(ArgumentSyntaxError):
        lookup("SETLATV")


def test_meanings_follow_the_spec() -> None:
    # RevCount: ticks for a 180 degree turn, as the ARCOS manual says (some notes say 360)
    assert "180 degree" in BY_NAME["REVCOUNT"].meaning and "full turn" not in BY_NAME["REVCOUNT"].meaning
    for name in ("LOWBATTERY", "GYRORATELIMIT"):  # CONFIG table: cmd 54 / 25, ARCOS 2.3+
        assert BY_NAME[name].firmware_note == "ARCOS 2.3"
    for n in (1, 2, 3):
        assert BY_NAME[f"AUX{n}BAUD"].working == (f"Aux{n}Baud",)


@pytest.mark.parametrize("name", ["VEL", "RVEL", "VEL2", "MOVE", "ROTATE", "HEAD", "DHEAD",
                                  "DCHEAD", "LATVEL", "ENABLE", "JOYDRIVE", "GRIPPER", "PTUPOS",
                                  "CHARGE"])
def test_motion_commands_are_marked(name: str) -> None:
    assert BY_NAME[name].moves


@pytest.mark.parametrize("name", ["SETO", "SETV", "SETA", "SETRV", "SONAR", "CONFIG", "PULSE"])
def test_configuration_commands_do_not_move(name: str) -> None:
    assert BY_NAME[name].motion is Motion.NO


def test_stops_are_always_allowed() -> None:
    for name in ("STOP", "E_STOP", "ESTOP"):
        assert BY_NAME[name].stops and not BY_NAME[name].moves
        assert prepare(name).arg is None


def test_working_values_name_config_fields() -> None:
    from p2cfg.protocol import CONFIG_FIELD_NAMES

    for spec in COMMANDS:
        for field in spec.working:
            assert field in CONFIG_FIELD_NAMES, (spec.name, field)
    assert BY_NAME["SETV"].working == ("TransVelMax",)


def test_argument_kinds_follow_the_spec() -> None:
    kinds = {"SAY": Arg.STR, "TTY2": Arg.STR, "POLLING": Arg.STR, "VEL2": Arg.TWO_BYTES,
             "DIGOUT": Arg.TWO_BYTES, "PTUPOS": Arg.TWO_BYTES, "SETV": Arg.INT,
             "STOP": Arg.NONE, "E_STOP": Arg.NONE, "RESET": Arg.NONE, "MAINTENANCE": Arg.NONE}
    for name, kind in kinds.items():
        assert BY_NAME[name].arg is kind, name


def test_lookup_by_name_alias_and_number() -> None:
    assert lookup("setv") == (6, BY_NAME["SETV"])
    assert lookup("EStop")[0] == 55
    assert lookup("0x12")[0] == 18
    assert lookup("6")[1] is BY_NAME["SETV"]
    assert lookup("200") == (200, None)
    for bad in ("FOO", "256", "-1", ""):
        with pytest.raises(ArgumentSyntaxError):
            lookup(bad)
    assert ArgumentSyntaxError("x").exit_code == EXIT_USAGE


# ---------------------------------------------------------------- --bytes


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (r"\1\6\2\105", b"\x01\x06\x02\x45"),
        (r"\x0a\x64\x0A\x00", b"\x0a\x64\x0a\x00"),
        (r"\xfff", b"\xff" + b"f"),
        (r"\0\00\000\0000", b"\x00\x00\x00\x00" + b"0"),
        (r"\377", b"\xff"),
        (r"a\tb\n\\\"", b"a\tb\n\\\""),
        ("hello world", b"hello world"),
        ("0x01060245", b"\x01\x06\x02\x45"),
        ("0x01 06:02,45", b"\x01\x06\x02\x45"),
        ("", b""),
    ],
)
def test_parse_bytes(text: str, expected: bytes) -> None:
    assert parse_bytes(text) == expected


@pytest.mark.parametrize("text", ["\\", r"\400", r"\x", r"\q", "0x123", "0xzz", "caf\u00e9",
                                  "tab\there"])
def test_parse_bytes_errors(text: str) -> None:
    with pytest.raises(ArgumentSyntaxError):
        parse_bytes(text)


def _escape(data: bytes, styles: list[int]) -> str:
    out = []
    for b, style in zip(data, styles, strict=False):
        if style == 0 and 0x20 <= b < 0x7F and b != 0x5C:
            out.append(chr(b))
        elif style == 1:
            out.append(f"\\{b:03o}")  # three octal digits: never swallows what follows
        else:
            out.append(f"\\x{b:02x}")
    return "".join(out)


@settings(max_examples=150)
@given(st.binary(max_size=60), st.lists(st.integers(0, 2), min_size=60, max_size=60))
def test_parse_bytes_round_trip(data: bytes, styles: list[int]) -> None:
    text = _escape(data, styles)
    if text[:2].lower() == "0x":  # a leading 0x means hex: escape the 0 instead
        text = "\\x30" + text[1:]
    assert parse_bytes(text) == data


# ---------------------------------------------------------------- the spec's vectors

VECTORS = [
    (("ENABLE", "1"), {"allow_motion": True}, "FA FB 06 04 3B 01 00 05 3B"),
    (("ENABLE", "0"), {}, "FA FB 06 04 3B 00 00 04 3B"),
    (("CONFIG",), {}, "FA FB 06 12 3B 01 00 13 3B"),
    (("SETA", "-300"), {}, "FA FB 06 05 1B 2C 01 31 1C"),
    (("SETA", "300"), {}, "FA FB 06 05 3B 2C 01 31 3C"),
    (("VEL", "-200"), {"allow_motion": True}, "FA FB 06 0B 1B C8 00 D3 1B"),
    (("SETV", "750"), {}, "FA FB 06 06 3B EE 02 F4 3D"),
    (("SETRV", "100"), {}, "FA FB 06 0A 3B 64 00 6E 3B"),
    (("ROTKP", "50"), {}, "FA FB 06 52 3B 32 00 84 3B"),
    (("HOSTBAUD", "2"), {"raw": True}, "FA FB 06 32 3B 02 00 34 3B"),
    (("ENCODER", "2"), {}, "FA FB 06 13 3B 02 00 15 3B"),
    (("SONAR", "0"), {}, "FA FB 06 1C 3B 00 00 1C 3B"),
    (("TTY2", "hello"), {"nul": True}, "FA FB 0B 2A 2B 05 68 65 6C 6C 6F 00 01 6E"),
    (("TTY2", "hello"), {}, "FA FB 0A 2A 2B 05 68 65 6C 6C 6F 01 6E"),
    (("TTY2", "ab"), {}, "FA FB 07 2A 2B 02 61 62 2C EE"),
    (("VEL2", "-5,5"), {"allow_motion": True}, "FA FB 06 20 1B FB 04 1B 1F"),
    (("VEL2", "5,-5"), {"allow_motion": True}, "FA FB 06 20 3B FB 05 1B 40"),
    (("DIGOUT", "0xFF,0x0F"), {}, "FA FB 06 1E 1B F1 00 0F 1B"),
    (("PULSE",), {}, "FA FB 03 00 00 00"),
    (("OPEN", "1"), {}, "FA FB 06 01 3B 01 00 02 3B"),
    (("CLOSE", "1"), {}, "FA FB 06 02 3B 01 00 03 3B"),
]


@pytest.mark.parametrize(("args", "kw", "wire"), VECTORS)
def test_spec_vectors(args: tuple[str, ...], kw: dict[str, bool], wire: str) -> None:
    assert prepare(*args, **kw).frame_hex == wire


def test_say_bytes_vectors() -> None:
    assert prepare("SAY", data=parse_bytes(r"\1\6\2\105")).frame_hex == (
        "FA FB 09 0F 2B 04 01 06 02 45 19 6B")
    assert prepare("SAY", data=bytes((10, 100, 10, 0))).frame_hex == (
        "FA FB 09 0F 2B 04 0A 64 0A 00 77 3F")


# ---------------------------------------------------------------- refusals


@pytest.mark.parametrize(
    ("args", "kw"),
    [
        (("VEL", "100"), {}),
        (("VEL2", "1,1"), {}),
        (("ENABLE", "1"), {}),
        (("HEAD", "0"), {}),
        (("MOVE", "-10"), {}),
        (("JOYDRIVE", "1"), {}),
        (("LATVEL", "5"), {}),
        (("HOSTBAUD", "2"), {"allow_motion": True}),
        (("RESET",), {}),
        (("MAINTENANCE",), {}),
        (("SKRMAINT",), {}),
        (("253",), {}),
        (("200",), {}),
        (("SETV", "32768"), {}),
        (("SETV", "-32768"), {"raw": True}),
        (("SETV", "-1"), {}),
        (("ENABLE", "2"), {}),
        (("HOSTBAUD", "5"), {}),
        (("DIGOUT", "256,0"), {}),
        (("LCDWRITE", "x" * 200), {}),
        (("SAY", "x" * 41), {}),
    ],
)
def test_refused(args: tuple[str, ...], kw: dict[str, bool]) -> None:
    with pytest.raises(RefusedCommand):
        prepare(*args, **kw)


def test_refusal_messages_say_why() -> None:
    with pytest.raises(RefusedCommand, match="move the robot") as info:
        prepare("VEL", "100")
    assert "--allow-motion" in info.value.hint
    with pytest.raises(RefusedCommand, match="baud rate of the very link"):
        prepare("HOSTBAUD", "2")
    with pytest.raises(RefusedCommand, match="maintenance"):
        prepare("MAINTENANCE")
    with pytest.raises(RefusedCommand, match="not in p2cfg's command table"):
        prepare("200")


def test_zero_velocity_is_not_motion() -> None:
    for name in ("VEL", "RVEL", "MOVE", "DHEAD", "ENABLE"):
        assert not prepare(name, "0").moves
    assert not prepare("VEL2", "0,0").moves


def test_raw_allows_and_guesses() -> None:
    assert prepare("200", raw=True, allow_motion=True).frame_hex == "FA FB 03 C8 00 C8"
    assert prepare("200", "-2", raw=True, allow_motion=True).arg == -2
    assert prepare("200", "1,2", raw=True, allow_motion=True).arg == 0x0102
    assert prepare("200", "hi", raw=True, allow_motion=True).arg == b"hi"
    assert prepare("SETO", "5", raw=True).arg == 5
    assert prepare("HOSTBAUD", "9", raw=True).arg == 9
    with pytest.raises(RefusedCommand):  # --raw never waives --allow-motion
        prepare("VEL", "100", raw=True)


@pytest.mark.parametrize("number", ["120", "72", "77", "95", "224"])
def test_unknown_numbers_may_move(number: str) -> None:
    # numbers the table does not know may move something (ARIA: RECENTERWHEELS 120, the P2 arm's
    # 72-81, SIM_SET_POSE 224) or cut power (POWER_PC 95): --raw alone is not enough
    with pytest.raises(RefusedCommand, match="cannot tell whether it moves") as info:
        prepare(number, "1", raw=True)
    assert "--allow-motion" in info.value.hint
    prepared = prepare(number, "1", raw=True, allow_motion=True)
    assert prepared.moves  # the console asks before sending it


@pytest.mark.parametrize(
    ("args", "kw"),
    [
        (("SETV",), {}),
        (("SETV", "fast"), {}),
        (("STOP", "1"), {}),
        (("VEL2", "1,2,3"), {"allow_motion": True}),
        (("SAY",), {}),
        (("LCDWRITE", "caf\u00e9"), {}),
        (("SETV",), {"data": b"\x01"}),
        (("SAY", "x"), {"data": b"\x01"}),
    ],
)
def test_usage_errors(args: tuple[str, ...], kw: dict[str, object]) -> None:
    with pytest.raises(ArgumentSyntaxError):
        prepare(*args, **kw)  # type: ignore[arg-type]


def test_help_text() -> None:
    text = help_text(BY_NAME["VEL"])
    assert text.startswith("VEL (11)")
    assert "needs --allow-motion" in text and "firmware: all" in text
    assert "TransVelMax" in help_text(BY_NAME["SETV"])
    assert "needs --raw" in help_text(BY_NAME["RESET"])
    assert "P2OS from 1.M" in help_text(BY_NAME["ROTKP"])


def test_packet_types() -> None:
    assert parse_packet_type("config") == ("CONFIG", frozenset({0x20}))
    assert parse_packet_type("SIP")[1] == frozenset(range(0x30, 0x40))
    assert parse_packet_type("0x90") == ("ENCODER", frozenset({0x90}))
    assert parse_packet_type("240")[0] == "IO"
    assert parse_packet_type("0x77") == ("0x77", frozenset({0x77}))
    with pytest.raises(ArgumentSyntaxError):
        parse_packet_type("BOGUS")


def test_accel_commands_change_one_field_by_sign() -> None:
    # SETA +300 sets the acceleration, SETA -300 the deceleration (spec vectors 9, 10)
    assert BY_NAME["SETA"].working_for(300) == ("TransAccel",)
    assert BY_NAME["SETA"].working_for(-300) == ("TransDecel",)
    assert BY_NAME["SETA"].working_for(0) == ("TransAccel",)  # zero goes out as 3B 00 00
    assert BY_NAME["SETRA"].working_for(-5) == ("RotDecel",)
    assert BY_NAME["LATACCEL"].working_for(5) == ("LatAccel",)
    assert BY_NAME["SETV"].working_for(750) == ("TransVelMax",)
    for spec in COMMANDS:
        assert len(spec.working) <= 2
        if len(spec.working) == 2:
            assert spec.number in (5, 23, 113)


def test_two_byte_argument_with_high_bit_and_zero_low_byte() -> None:
    """DIGOUT 0x80,0x00 is the short -32768: ARIA's comInt sends it as 1B 00 80."""
    prepared = prepare("DIGOUT", "0x80,0")
    assert prepared.frame_hex == "FA FB 06 1E 1B 00 80 1E 9B"
