"""``--allow-motion``: said before anything moves, E_STOP/STOP and the speed restored on every exit."""

from __future__ import annotations

from typing import Any

import pytest
from click.testing import CliRunner

import p2cfg.doctor as doctor
from p2cfg.cli import cli
from p2cfg.commandtable import BY_NUMBER
from p2cfg.doctor import MOTION_CHECKS, OK

SIM = "sim://p3dx-sh?clock=virtual"
STOP, E_STOP, SETV = 29, 55, 6


@pytest.fixture
def log(monkeypatch: pytest.MonkeyPatch) -> list[Any]:
    """Every command written, and ("say", text) where the user was told something."""
    from p2cfg.link import Link

    record: list[Any] = []
    original = Link._write

    def write(self: Link, cmd: Any, port: Any = None, data: bytes | None = None) -> None:
        record.append((cmd.command, cmd.arg))
        original(self, cmd, port, data)

    monkeypatch.setattr(Link, "_write", write)
    return record


def first_motion(log: list[Any]) -> int:
    return next(i for i, e in enumerate(log) if e[0] != "say" and e[0] in BY_NUMBER
                and BY_NUMBER[e[0]].moves_with(e[1]))


def test_motion_checks_run_after_saying_what_will_move(log: list[Any]) -> None:
    report = doctor.run(SIM, allow_motion=True, say=lambda text: log.append(("say", text)))
    assert [c.name for c in report.checks][-2:] == list(MOTION_CHECKS)
    assert report.check("encoders").verdict == OK
    assert report.check("stall-motion").verdict == OK
    said = next(i for i, e in enumerate(log) if e[0] == "say" and "200 mm straight forward" in e[1])
    assert said < first_motion(log)
    commands = [e for e in log if e[0] != "say"]
    assert (SETV, 150) in commands and commands.index((SETV, 150)) < commands.index((SETV, 750))
    tail = [n for n, _ in commands[-6:]]
    assert E_STOP in tail and STOP in tail


def test_an_interrupted_run_stops_the_robot_and_restores_the_speed(
        log: list[Any], monkeypatch: pytest.MonkeyPatch) -> None:
    from p2cfg.calibrate import Session

    def straight(self: Session, mm: int) -> Any:
        self.link.send(8, mm)  # MOVE goes out, then Ctrl-C
        raise KeyboardInterrupt

    monkeypatch.setattr(Session, "straight", straight)
    with pytest.raises(KeyboardInterrupt):
        doctor.run(SIM, allow_motion=True)
    commands = [e for e in log if e[0] != "say"]
    moved = commands.index((8, 200))
    after = [n for n, _ in commands[moved:]]
    assert after.index(E_STOP) < after.index(STOP)
    assert (SETV, 750) in commands[moved:]


def test_the_cli_says_it_on_stderr_and_prints_the_motion_checks() -> None:
    result = CliRunner().invoke(cli, ["--port", SIM, "doctor", "--allow-motion"])
    assert result.exit_code == 0, result.output
    assert "the robot will drive 200 mm straight forward" in result.stderr
    names = [line.split()[0] for line in result.stdout.splitlines()[:-1]]
    assert names[-2:] == ["encoders", "stall-motion"]


def test_with_the_estop_pressed_the_motion_checks_say_why_nothing_moved() -> None:
    from p2cfg.doctor import NOT_REPORTED

    report = doctor.run(SIM + "&estop=1", allow_motion=True)
    for name in MOTION_CHECKS:
        check = report.check(name)
        assert check.verdict == NOT_REPORTED and "emergency stop" in check.summary, check
