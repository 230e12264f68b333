"""``p2cfg command``: exact output and exit codes, and what reaches the simulated robot."""

from __future__ import annotations

import json
import re
import socket
from collections.abc import Callable
from typing import Any

import pytest

SAY_WIRE = "FA FB 09 0F 2B 04 01 06 02 45 19 6B"


def wire_of(robot: Any, name: str) -> list[str]:
    """The wire bytes (uppercase hex) of every ``name`` command the robot logged."""
    out = []
    for line in robot.trace_lines:
        m = re.match(rf"> {name}\b.*\[([0-9a-f ]+)\]$", line)
        if m:
            out.append(m.group(1).upper())
    return out


def test_dry_run_prints_the_exact_frame(run: Callable[..., Any]) -> None:
    result = run("command", "SAY", "--bytes", r"\1\6\2\105", "--dry-run")
    assert result.exit_code == 0
    assert result.stdout == SAY_WIRE + "\n"
    assert result.stderr == ""


def test_dry_run_does_not_connect(run: Callable[..., Any], sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "SETV", "500", "--dry-run")
    assert result.stdout == "FA FB 06 06 3B F4 01 FA 3C\n"
    assert sim_robot.received == []


def test_dry_run_json(run: Callable[..., Any]) -> None:
    result = run("command", "DIGOUT", "0xFF,0x0F", "--dry-run", "-o", "json")
    assert result.exit_code == 0
    assert json.loads(result.stdout) == {
        "dry_run": True,
        "sent": {"command": "DIGOUT", "number": 30, "arg": -241,
                 "frame": "FA FB 06 1E 1B F1 00 0F 1B", "two_bytes": [255, 15]},
    }


def test_dry_run_by_number_and_hex_bytes(run: Callable[..., Any]) -> None:
    result = run("command", "15", "--bytes", "0x01060245", "--dry-run")
    assert result.stdout == SAY_WIRE + "\n"
    result = run("command", "tty2", "hello", "--nul", "--dry-run")
    assert result.stdout == "FA FB 0B 2A 2B 05 68 65 6C 6C 6F 00 01 6E\n"


def test_negative_argument_without_double_dash(run: Callable[..., Any]) -> None:
    result = run("command", "SETA", "-300", "--dry-run")
    assert result.exit_code == 0, result.output
    assert result.stdout == "FA FB 06 05 1B 2C 01 31 1C\n"


def test_say_bytes_reach_the_robot_exactly(run: Callable[..., Any], sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "SAY", "--bytes", r"\1\6\2\105")
    assert result.exit_code == 0, result.output
    assert result.stdout == f"sent SAY '\\x01\\x06\\x02E': {SAY_WIRE}\n"
    assert wire_of(sim_robot, "SAY") == [SAY_WIRE]
    assert (15, b"\x01\x06\x02\x45") in sim_robot.commands()
    assert sim_robot.commands()[-1] == (2, 1)  # CLOSE sent at the end


def test_config_expect_config_json(run: Callable[..., Any], sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "CONFIG", "--expect", "CONFIG", "-o", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert data["sent"] == {"command": "CONFIG", "number": 18, "arg": 1,
                            "frame": "FA FB 06 12 3B 01 00 13 3B"}
    reply = data["reply"]
    assert reply["type"] == "CONFIG" and reply["code"] == 0x20
    assert reply["fields"]["SubType"] == "p3dx-sh"
    assert reply["fields"] == {k: v for k, v in sim_robot.working.items()
                               if k in reply["fields"]}
    assert data["robot"]["name"] == "p2cfg-sim"
    assert "config_requested" not in data


def test_setv_then_config_shows_the_working_value(run: Callable[..., Any],
                                                   sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "SETV", "500", "--expect", "CONFIG")
    assert result.exit_code == 0, result.output
    lines = result.stdout.splitlines()
    assert lines[0] == "sent SETV 500: FA FB 06 06 3B F4 01 FA 3C"
    assert re.search(r"^  TransVelMax: +500$", result.stdout, re.M)
    assert lines[-1] == "SETV changes TransVelMax: now 500"
    cmds = sim_robot.commands()
    i = cmds.index((6, 500))
    assert (18, 1) in cmds[i + 1:]  # CONFIG asked for after SETV, in the same session
    assert cmds[-1] == (2, 1)
    result = run("--port", sim_robot.url, "command", "SETV", "600", "--expect", "config",
                 "-o", "json")
    data = json.loads(result.stdout)
    assert data["reply"]["fields"]["TransVelMax"] == 600
    assert data["config_requested"] is True


def test_sips(run: Callable[..., Any], sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "PULSE", "--sips", "3", "-o", "json")
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert len(data["sips"]) == 3
    assert all(s["type"] == "SIP" for s in data["sips"])
    result = run("--port", sim_robot.url, "command", "SONAR", "0", "--sips", "2")
    lines = result.stdout.splitlines()
    assert lines[0].startswith("sent SONAR 0")
    assert lines[1].startswith("SIP: x=") and lines[2].startswith("SIP: x=")
    assert re.fullmatch(r"2 SIPs in \d+\.\d\d s", lines[3])


def test_expect_timeout_is_exit_3(run: Callable[..., Any], sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "PULSE", "--expect", "0x77", "--wait", "0.3")
    assert result.exit_code == 3
    assert "no 0x77 packet from the robot within 0.3 s" in result.stderr
    assert sim_robot.commands()[-1] == (2, 1)


MOTION = [
    ["VEL", "100"], ["VEL", "-100"], ["RVEL", "10"], ["VEL2", "1,1"], ["MOVE", "100"],
    ["ROTATE", "5"], ["HEAD", "90"], ["DHEAD", "10"], ["DCHEAD", "10"], ["ENABLE", "1"],
    ["4", "1"], ["JOYDRIVE", "1"],
]


@pytest.mark.parametrize("args", MOTION)
def test_motion_is_refused_and_nothing_is_sent(run: Callable[..., Any], sim_robot: Any,
                                               args: list[str]) -> None:
    result = run("--port", sim_robot.url, "command", *args)
    assert result.exit_code == 1
    assert result.stdout == ""
    assert "can move the robot or enable its motors; nothing was sent" in result.stderr
    assert "--allow-motion" in result.stderr
    assert sim_robot.received == []  # not even a handshake


def test_motion_refused_before_connecting(run: Callable[..., Any]) -> None:
    # an unreachable port: a refusal must come first, as exit 1, not 3
    result = run("--port", "socket://127.0.0.1:9", "command", "VEL", "100")
    assert result.exit_code == 1


def test_allow_motion_and_stops(run: Callable[..., Any], sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "--allow-motion", "VEL", "-200")
    assert result.exit_code == 0, result.output
    assert (11, -200) in sim_robot.commands()
    for name in ("STOP", "E_STOP", "estop"):
        result = run("--port", sim_robot.url, "command", name)
        assert result.exit_code == 0, result.output
    assert [c for c, _ in sim_robot.commands()].count(55) == 2
    result = run("--port", sim_robot.url, "command", "ENABLE", "0")
    assert result.exit_code == 0 and (4, 0) in sim_robot.commands()


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["HOSTBAUD", "2"], "HOSTBAUD (50) needs --raw: HOSTBAUD changes the baud rate"),
        (["RESET"], "RESET (253) needs --raw"),
        (["MAINTENANCE"], "MAINTENANCE (255) needs --raw"),
        (["117"], "SKRMAINT (117) needs --raw"),
        (["200"], "command number 200 is not in p2cfg's command table"),
        (["SETV", "40000"], "integer argument 40000 is outside -32767..32767"),
        (["HOSTBAUD", "7", "--raw"], None),
        (["LCDWRITE", "x" * 200], "over the protocol's limit of 199"),
        (["SAY", "--bytes", "0x" + "00" * 41], "SAY takes at most 40 bytes"),
        (["ENABLE", "3"], "ENABLE takes 0..1, not 3"),
    ],
)
def test_refusals_exit_1_and_send_nothing(run: Callable[..., Any], sim_robot: Any,
                                          args: list[str], message: str | None) -> None:
    if message is None:  # --raw accepts it: check it would be sent, but only as a dry run
        result = run("--port", sim_robot.url, "command", *args, "--dry-run")
        assert result.exit_code == 0
        return
    result = run("--port", sim_robot.url, "command", *args)
    assert result.exit_code == 1, result.output
    assert result.stderr.startswith("p2cfg: error: ")
    assert message in result.stderr
    assert sim_robot.received == []


def test_raw_sends_an_unknown_number(run: Callable[..., Any], sim_robot: Any) -> None:
    result = run("--port", sim_robot.url, "command", "--raw", "--allow-motion", "200", "7")
    assert result.exit_code == 0, result.output
    assert (200, 7) in sim_robot.commands()


def test_raw_alone_does_not_send_an_unknown_number(run: Callable[..., Any], sim_robot: Any) -> None:
    # p2cfg cannot tell whether a number outside its table moves the robot (ARIA's
    # RECENTERWHEELS 120 does)
    result = run("--port", sim_robot.url, "command", "--raw", "120", "1")
    assert result.exit_code == 1, result.output
    assert "cannot tell whether it moves the robot" in result.stderr
    assert sim_robot.received == []


def test_c_escapes_typed_as_text_are_refused_with_the_bytes_spelling(
    run: Callable[..., Any], sim_robot: Any
) -> None:
    """The manual's sfRobotComStrn(sfCOMSAY, "\\1\\6\\2\\105", 4), typed as text, would send
    ten characters (backslashes and digits): refused, naming --bytes; nothing is sent."""
    result = run("--port", sim_robot.url, "command", "SAY", r"\1\6\2\105")
    assert result.exit_code == 2
    assert ("SAY: '\\1\\6\\2\\105' looks like C escapes, but a text argument is sent as typed "
            "(10 characters, backslashes included); for the bytes the escapes mean give "
            "--bytes '\\1\\6\\2\\105' (or --raw to send the characters as typed)") in result.stderr
    assert sim_robot.received == []


@pytest.mark.parametrize(
    ("text", "frame"),
    [
        ("hello", "FA FB 0A 0F 2B 05 68 65 6C 6C 6F E6 6E"),  # plain text: no escape, sent
        ("a/b", "FA FB 08 0F 2B 03 61 2F 62 41 EE"),  # 0x0F2B + 0x0361 + 0x2F62 = 0x41EE
    ],
)
def test_plain_text_is_sent_as_typed(run: Callable[..., Any], text: str, frame: str) -> None:
    result = run("command", "SAY", text, "--dry-run")
    assert result.exit_code == 0, result.stderr
    assert result.stdout == frame + "\n"


def test_raw_sends_backslashes_as_typed(run: Callable[..., Any]) -> None:
    result = run("command", "SAY", "--raw", r"\1\6", "--dry-run")
    assert result.exit_code == 0, result.stderr
    assert result.stdout == "FA FB 09 0F 2B 04 5C 31 5C 36 44 D5\n"


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["FOO"], "unknown command 'FOO'"),
        (["300"], "command number 300 is not 0..255"),
        (["SETV"], "SETV needs an argument: an integer"),
        (["SETV", "fast"], "argument 'fast' is not an integer"),
        (["STOP", "1"], "STOP takes no argument"),
        (["SAY", "--bytes", "\\q"], "unknown escape"),
        (["SETV", "--bytes", "\\1"], "not bytes"),
        (["PULSE", "--expect", "NOPE"], "unknown packet type"),
        (["PULSE", "--expect", "SIP", "--sips", "2"], "not both"),
        ([], "give a command NAME or NUMBER"),
        (["LCDWRITE", "caf\u00e9"], "not ASCII"),
    ],
)
def test_usage_errors_exit_2(run: Callable[..., Any], sim_robot: Any, args: list[str],
                             message: str) -> None:
    result = run("--port", sim_robot.url, "command", *args)
    assert result.exit_code == 2, result.output
    assert message in result.stderr
    assert sim_robot.received == []


def test_unreachable_robot_exit_3(run: Callable[..., Any]) -> None:
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()  # nothing listens there now
    result = run("--port", f"socket://127.0.0.1:{port}", "--timeout", "0.5", "command", "PULSE")
    assert result.exit_code == 3
    assert result.stderr.startswith("p2cfg: error: ")


def test_list(run: Callable[..., Any]) -> None:
    result = run("command", "--list")
    assert result.exit_code == 0
    assert "  6  SETV           int       [working] working maximum translational" in result.stdout
    assert " 11  VEL            int       [MOTION] " in result.stdout
    assert " 50  HOSTBAUD       int       [RAW] set the HOST port's baud" in result.stdout
    result = run("command", "--list", "hostbaud")
    assert result.stdout.startswith("HOSTBAUD (50)\n  argument: integer")
    data = json.loads(run("command", "--list", "-o", "json").stdout)
    assert {d["name"] for d in data} >= {"SETV", "SAY", "VEL2", "E_STOP"}
    assert json.loads(run("command", "--list", "VEL2", "-o", "json").stdout)["arg"] == "two-bytes"


def test_help_has_examples(run: Callable[..., Any]) -> None:
    result = run("command", "--help")
    assert result.exit_code == 0
    assert "Examples:" in result.stdout and "--allow-motion" in result.stdout


def test_connection_lost_after_send_exit_3(run: Callable[..., Any]) -> None:
    result = run("--port", "sim://p3dx-sh?pace=0&fault=disconnect:command", "command",
                 "SONAR", "0", "--expect", "CONFIG", "--wait", "1")
    assert result.exit_code == 3, result.output
    assert "p2cfg: error: the link to " in result.stderr
