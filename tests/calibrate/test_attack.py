"""A hostile tester's attack on the calibrate safety work (issue 21, classes 2 and 3):
the restore after an interrupted push (#1), each run's measurement checked (#2), a bounded
DriftFactor (#3), only an empty line starts a drive (#4, #5), the stop path surviving a
broken trace or stderr (#6), SIGTERM/SIGHUP stopping the robot (#7), a signed clockwise
turn (#10), re-prompting on a terminal (#11), refusals before the first motion (#12),
check's --turns with --distance (#13), huge numbers (#14), where the prompts go (#15) and
the messages (#16)."""

from __future__ import annotations

import fractions
import json
import os
import select
import signal
import sys
import time
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

import p2cfg
from p2cfg.calibrate import Session, Settings, calibrate, parse_measurement, write_image_values
from p2cfg.cli import cli
from p2cfg.errors import SettingError
from p2cfg.sim.kinematics import Physics
from p2cfg.sim.protocol_sim import VirtualClock, share
from p2cfg.sim.robot import SimRobot

from .helpers import Bench

CLOSE, MOVE, DHEAD, STOP, E_STOP, TICKSMM = 2, 8, 13, 29, 55, 93
VIRTUAL = "clock=virtual&pace=0"
PLAIN = f"sim://p3dx-sh?{VIRTUAL}"


def _robot(**overrides: Any) -> tuple[SimRobot, str]:
    robot = SimRobot("p3dx-sh", keep_working=True, overrides=overrides or None)
    return robot, share(robot, clock=VirtualClock())


def _motion(robot: SimRobot) -> list[tuple[int, Any]]:
    return [(c, a) for c, a in robot.commands() if c in (MOVE, DHEAD)]


def _terminal(patch: pytest.MonkeyPatch, stdin: bool = True, stderr: bool = False) -> None:
    """A person at a terminal (stdin a terminal) who sees the prompts on the runner's stderr."""
    import p2cfg.cli.calibrate as command

    patch.setattr(command, "_stdin_is_terminal", lambda: stdin)
    patch.setattr(command, "_stderr_is_terminal", lambda: stderr)
    patch.setattr(command, "_prompt_stream", lambda: sys.stderr, raising=False)


def _invoke(url: str, *args: str, stdin: str = "") -> Any:
    return CliRunner().invoke(cli, ["--port", url, "calibrate", *args], input=stdin)


# ---------------------------------------------------------------- pty: a real terminal


def _on_pty(argv: list[str], script: list[tuple[str, str]], *, limit: float = 60.0) -> tuple[str, int]:
    """Run ``argv`` on a new pseudo-terminal; each time the next pattern appears in its
    output, type the text paired with it.  The output and the exit code."""
    import pty

    pid, fd = pty.fork()
    if pid == 0:  # pragma: no cover - the child
        os.execvp(argv[0], argv)
    out, seen, end = b"", 0, time.monotonic() + limit
    while time.monotonic() < end:
        ready, _, _ = select.select([fd], [], [], 0.1)
        if ready:
            try:
                data = os.read(fd, 65536)
            except OSError:
                data = b""
            if not data:
                break
            out += data
        while script and script[0][0].encode() in out[seen:]:
            pattern, typed = script.pop(0)
            seen = out.index(pattern.encode(), seen) + len(pattern)
            os.write(fd, typed.encode())
    else:
        os.kill(pid, signal.SIGKILL)
    _, status = os.waitpid(pid, 0)
    os.close(fd)
    return out.decode(errors="replace"), os.waitstatus_to_exitcode(status)


def _p2cfg() -> str:
    return str(Path(sys.executable).with_name("p2cfg"))


# ---------------------------------------------------------------- #1: restore after a push


@pytest.mark.parametrize("when", ["> TICKSMM", "< CONFIG"])
def test_attack_01_an_interrupted_push_is_restored(tmp_path: Path, when: str) -> None:
    """Ctrl-C as the new TicksMM goes out or while its read-back is on its way: the robot had
    the new value, and "restored the working values" was said while it kept it."""
    bench = Bench.make(tmp_path, Physics(wheel_scale=1.03))
    bench.robot.working["TicksMM"] = 130
    state = {"sent": False, "fired": False}

    def trace(line: str) -> None:
        if line.startswith("> TICKSMM") and not state["fired"]:
            state["sent"] = True
        if state["sent"] and line.startswith(when) and not state["fired"]:
            state["fired"] = True
            raise KeyboardInterrupt  # Ctrl-C during the push's read-back

    with pytest.raises(KeyboardInterrupt):
        calibrate(bench.url, ["ticks"], Settings(allow_motion=True, distance=2000), ask=bench.tape,
                  say=bench.said.append, trace=trace)
    assert state["fired"]
    ticks = [a for c, a in bench.robot.commands() if c == TICKSMM]
    assert len(ticks) == 2 and ticks[-1] == 130  # the new value, then the old one back
    assert bench.robot.working["TicksMM"] == 130
    assert "interrupted: stopped (E_STOP, STOP) and restored the working values from before " \
           "the step" in bench.said


# ---------------------------------------------------------------- #2: each run checked


def test_attack_02_each_runs_measurement_is_checked() -> None:
    """3000, 3000, 30 averaged to a plausible 2010: TicksMM 128 -> 191, exit 0."""
    robot, url = _robot()
    result = _invoke(url, "ticks", "--allow-motion", "--runs", "3", stdin="3000\n3000\n30\n")
    assert result.exit_code == 1, result.output
    assert "p2cfg: error: ticks: run 3 of 3: measured 30 is too far from the 3000.0 the robot " \
           "reports for the distance" in result.stderr
    assert TICKSMM not in [c for c, _ in robot.commands()]


def test_attack_02_a_bad_first_run_stops_before_the_second_drives() -> None:
    robot, url = _robot()
    result = _invoke(url, "ticks", "--allow-motion", "--runs", "3", stdin="30\n3000\n3000\n")
    assert result.exit_code == 1
    assert "ticks: run 1 of 3: measured 30 is too far" in result.stderr
    assert len(_motion(robot)) == 1


# ---------------------------------------------------------------- #3: DriftFactor bounded


def test_attack_03_a_drift_offset_implying_a_huge_wheel_difference_is_refused() -> None:
    """24 mm over 100 mm: DriftFactor -14043, a negative left-wheel scale."""
    robot, url = _robot()
    result = _invoke(url, "drift", "--allow-motion", "--distance", "100", stdin="24\n")
    assert result.exit_code == 1, result.output
    assert "measured lateral offset 24 mm over 100 mm is far too large for a drift correction" \
           in result.stderr
    assert robot.working["DriftFactor"] == 0 and 89 not in [c for c, _ in robot.commands()]


def test_attack_03_a_new_drift_factor_beyond_the_sane_range_is_refused() -> None:
    robot, url = _robot()
    robot.working["DriftFactor"] = 2040
    with pytest.raises(SettingError, match=r"the new DriftFactor 2064 is beyond -2048\.\.2048"):
        p2cfg.calibrate_robot(url, "drift", measure=lambda request: -30.0, allow_motion=True,
                              distance=3000)
    assert robot.working["DriftFactor"] == 2040


# ---------------------------------------------------------------- #4 #5: only Enter drives


def test_attack_04_a_stray_enter_does_not_start_the_next_drive() -> None:
    """``3000⏎⏎`` at the measurement: the second Enter started run 2 at once."""
    out, code = _on_pty(
        [_p2cfg(), "--port", PLAIN, "--trace", "calibrate", "ticks", "--allow-motion", "--runs", "2",
         "--distance", "1000"],
        [("press Enter to drive", "\n"), ("measured: ", "1000\n\n"), ("press Enter to drive", "no\n")])
    assert code == 1, out
    assert "not started: 'no' typed instead of Enter (drive 1000 mm straight ahead); nothing moved" in out
    assert out.count("> MOVE") == 1


@pytest.mark.parametrize("typed", ["no", "n", "q", " stop "])
def test_attack_05_anything_but_an_empty_line_stops_without_motion(
        monkeypatch: pytest.MonkeyPatch, typed: str) -> None:
    _terminal(monkeypatch)
    robot, url = _robot()
    result = _invoke(url, "ticks", "--allow-motion", "--distance", "1000", stdin=f"{typed}\n1000\n")
    assert result.exit_code == 1, result.output
    assert f"not started: {typed.strip()!r} typed instead of Enter (drive 1000 mm straight ahead); " \
           "nothing moved" in result.stderr
    assert _motion(robot) == []


# ---------------------------------------------------------------- #6: a failing trace or stderr


def test_attack_06_a_failing_trace_does_not_keep_the_stop_back(tmp_path: Path) -> None:
    """A broken stderr (the trace raises from the first MOVE on) and a Ctrl-C while driving:
    E_STOP, STOP, the restore and CLOSE still reach the robot."""
    bench = Bench.make(tmp_path, Physics())
    bench.robot.working["TicksMM"] = 130
    state = {"broken": False, "sips": 0}

    def trace(line: str) -> None:
        if line.startswith("> MOVE"):
            state["broken"] = True
        if state["broken"]:
            raise BrokenPipeError(32, "Broken pipe")

    def on_sip(sip: Any) -> None:
        state["sips"] += 1 if sip.moving else 0
        if state["sips"] == 20:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        calibrate(bench.url, ["ticks"], Settings(allow_motion=True, distance=2000), ask=bench.tape,
                  say=bench.said.append, trace=trace, on_sip=on_sip)
    sent = [c for c, _ in bench.robot.commands() if c != 0]  # PULSEs left out
    after = sent[sent.index(MOVE):]
    assert after[:3] == [MOVE, E_STOP, STOP] and after[-1] == CLOSE
    assert bench.robot.working["TransVelMax"] == 750 and bench.robot.working["TicksMM"] == 130


def test_attack_06_halt_sends_stop_after_e_stop_failed() -> None:
    class Link:
        sent: list[int] = []

        def send(self, command: int, arg: Any = None) -> None:
            self.sent.append(command)
            if command == E_STOP:
                raise OSError(5, "Input/output error")

    link = Link()
    session = Session(link, None, {}, Settings(), measure=lambda r: 0.0, say=print,
                      reconnect=lambda: None)
    session.halt()
    assert link.sent == [E_STOP, STOP]


def test_attack_06_a_failing_say_does_not_replace_the_interrupt(tmp_path: Path) -> None:
    bench = Bench.make(tmp_path, Physics())
    bench.robot.working["TicksMM"] = 130

    def say(text: str) -> None:
        if text.startswith("interrupted"):
            raise BrokenPipeError(32, "Broken pipe")

    def on_sip(sip: Any) -> None:
        if sip.moving:
            raise KeyboardInterrupt

    with pytest.raises(KeyboardInterrupt):
        calibrate(bench.url, ["ticks"], Settings(allow_motion=True, distance=2000), ask=bench.tape,
                  say=say, on_sip=on_sip)
    assert bench.robot.working["TicksMM"] == 130 and bench.robot.commands()[-1][0] == CLOSE


# ---------------------------------------------------------------- #7: SIGTERM, SIGHUP


class _Killed(Exception):
    """What the test's own handler raises: on the old code the signal got through unhandled."""


@pytest.mark.parametrize(("name", "code"), [("SIGTERM", 143), ("SIGHUP", 129)])
def test_attack_07_sigterm_and_sighup_stop_the_robot(monkeypatch: pytest.MonkeyPatch, name: str,
                                                     code: int) -> None:
    number = getattr(signal, name)

    def ours(signum: int, frame: Any) -> None:
        raise _Killed(name)

    previous = signal.signal(number, ours)
    try:
        import p2cfg.calibrate as library

        update = library.Odometry.update
        state = {"sent": False}

        def signalled(self: Any, fields: dict[str, int]) -> None:
            update(self, fields)
            if self.x > 200 and not state["sent"]:  # while driving
                state["sent"] = True
                os.kill(os.getpid(), number)

        monkeypatch.setattr(library.Odometry, "update", signalled)
        robot, url = _robot()
        robot.working["TicksMM"] = 130
        result = _invoke(url, "ticks", "--allow-motion", "--distance", "2000", "-o", "json",
                         stdin="2000\n")
        assert signal.getsignal(number) is ours  # put back after the session
    finally:
        signal.signal(number, previous)
    assert state["sent"]
    assert result.exit_code == code, result.output
    assert f"p2cfg: terminated ({name})" in result.stderr
    assert f"interrupted ({name}): stopped (E_STOP, STOP) and restored the working values" \
        in result.stderr
    assert json.loads(result.stdout)["error"]["exit"] == code
    sent = [c for c, _ in robot.commands() if c != 0]  # PULSEs left out
    assert sent[sent.index(MOVE) + 1:sent.index(MOVE) + 3] == [E_STOP, STOP] and sent[-1] == CLOSE
    assert robot.working["TransVelMax"] == 750


# ---------------------------------------------------------------- #10: a signed clockwise turn


def test_attack_10_a_clockwise_turn_may_be_given_negative() -> None:
    """-360 for a clockwise turn was "too far from 360"; the prompt says a sign is allowed."""
    from tests.calibrate.test_calibrate import ROP_DATA

    url = f"sim://p3atiw-sh?{VIRTUAL}&flash={ROP_DATA / 'p3at-tuned.rop'}"
    result = _invoke(url, "gyro", "--allow-motion", "-o", "json", stdin="372\n-352\n")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["flash_values"] == {"GyroCCW": 919, "GyroCW": 961}
    assert "turned clockwise, in degrees (its size; a minus sign is allowed), measured: " \
        in result.stderr
    backwards = _invoke(url, "gyro", "--allow-motion", stdin="-372\n352\n")
    assert backwards.exit_code == 1  # counter-clockwise measured negative: turned the wrong way


# ---------------------------------------------------------------- #11: a typo on a terminal


def test_attack_11_a_typo_on_a_terminal_asks_again(monkeypatch: pytest.MonkeyPatch) -> None:
    _terminal(monkeypatch)
    robot, url = _robot()
    result = _invoke(url, "ticks", "--allow-motion", "--distance", "1000", "--yes",
                     stdin="1000 deg\n\n1000\n")
    assert result.exit_code == 0, result.output
    assert "the distance is measured in mm, not 'deg'; type the distance in mm, the number only, " \
           "e.g. 2043 (try 2 of 3)" in result.stderr
    assert "no distance measured (an empty line); type the distance in mm and Enter (try 3 of 3)" \
        in result.stderr
    assert result.stderr.count("distance travelled, in mm, measured: ") == 3


def test_attack_11_three_typos_on_a_terminal_and_a_pipe_stop(monkeypatch: pytest.MonkeyPatch) -> None:
    piped = _invoke(PLAIN, "ticks", "--allow-motion", "--distance", "1000", stdin="\n1000\n")
    assert piped.exit_code == 1
    assert "no distance measured (an empty line)" in piped.stderr
    assert "standard input ended" not in piped.stderr
    _terminal(monkeypatch)
    robot, url = _robot()
    result = _invoke(url, "ticks", "--allow-motion", "--distance", "1000", "--yes",
                     stdin="a\nb\nc\n1000\n")
    assert result.exit_code == 1 and "'c' is not a number" in result.stderr
    assert TICKSMM not in [c for c, _ in robot.commands()]


# ---------------------------------------------------------------- #12: refusals at connect


def test_attack_12_a_step_that_cannot_run_is_refused_before_any_drive() -> None:
    """ticks revcount gyro on a robot without a firmware gyro drove both, then refused."""
    robot, url = _robot()
    result = _invoke(url, "ticks", "revcount", "gyro", "--allow-motion", stdin="3000\n360\n")
    assert result.exit_code == 1
    assert "gyro: this robot has no firmware gyro" in result.stderr
    assert _motion(robot) == []


def test_attack_12_ticksmm_0_is_refused_before_the_revcount_drive() -> None:
    robot, url = _robot()
    robot.working["TicksMM"] = 0
    result = _invoke(url, "revcount", "ticks", "--allow-motion", stdin="360\n3000\n")
    assert result.exit_code == 1
    assert "ticks: the working TicksMM is 0 (the firmware default)" in result.stderr
    assert _motion(robot) == []


# ---------------------------------------------------------------- #13: check's run


def test_attack_13_check_with_turns_and_distance_is_refused() -> None:
    robot, url = _robot()
    result = _invoke(url, "check", "--allow-motion", "--turns", "2", "--distance", "500")
    assert result.exit_code == 2
    assert "p2cfg: error: check: --turns and --distance both given" in result.stderr
    assert robot.received == []


def test_attack_13_check_turn_must_be_a_bool() -> None:
    robot, url = _robot()
    with pytest.raises(SettingError, match=r"check_turn='no': give True or False") as info:
        p2cfg.calibrate_robot(url, "check", measure=lambda r: r.reported, allow_motion=True,
                              check_turn="no")  # type: ignore[arg-type]
    assert info.value.exit_code == 2 and robot.received == []


# ---------------------------------------------------------------- #14: huge numbers


def test_attack_14_a_huge_track_is_a_setting_error() -> None:
    robot, url = _robot()
    with pytest.raises(SettingError, match=r"track=10{19}\.\.\. \(401 characters\): "
                                           r"give 100\.\.2000 mm") as info:
        p2cfg.calibrate_robot(url, "drift", measure=lambda r: 0.0, allow_motion=True,
                              track=10**400)
    assert info.value.exit_code == 2 and robot.received == []


@pytest.mark.parametrize("value", [10**400, fractions.Fraction(10**400, 3)])
def test_attack_14_a_huge_measurement_is_a_measurement_error(value: Any) -> None:
    robot, url = _robot()
    with pytest.raises(SettingError, match=r"^ticks: \d{20}\.\.\. \(\d+ digits\) is not a "
                                           "measurement of the distance; stopped"):
        p2cfg.calibrate_robot(url, "ticks", measure=lambda r: value, allow_motion=True)
    assert TICKSMM not in [c for c, _ in robot.commands()]


# ---------------------------------------------------------------- #15: where the prompt goes


def test_attack_15_with_stderr_in_a_log_the_prompt_shows_on_the_terminal(tmp_path: Path) -> None:
    log = tmp_path / "log"
    out, code = _on_pty(
        ["sh", "-c", f'exec "$0" --port "{PLAIN}" calibrate ticks --allow-motion --distance 1000 '
                     f'2>"{log}"', _p2cfg()],
        [("press Enter to drive 1000 mm straight ahead", "\n"), ("measured: ", "1000\n")], limit=30)
    assert code == 0, out + log.read_text()
    assert "press Enter" not in log.read_text()


# ---------------------------------------------------------------- #16: the messages


def test_attack_16_a_value_is_shown_as_typed() -> None:
    robot, url = _robot()
    result = _invoke(url, "drift", "--allow-motion", "--track", "2000.0001")
    assert result.exit_code == 2
    assert result.stderr.splitlines()[0] == "p2cfg: error: --track 2000.0001: give 100..2000 mm"


def test_attack_16_a_comma_and_a_point_cannot_be_read() -> None:
    with pytest.raises(SettingError) as info:
        parse_measurement("1.000,5", "distance")
    assert "it cannot be read: write the number without commas, decimals with a point" in str(info.value)
    assert "1.000.5" not in str(info.value)


def test_attack_16_the_step_is_named_once() -> None:
    robot, url = _robot()
    with pytest.raises(SettingError) as info:
        p2cfg.calibrate_robot(url, "ticks", measure=lambda r: "abc", allow_motion=True)  # type: ignore[arg-type, return-value]
    assert str(info.value).startswith("ticks: measure returned str 'abc'")


def test_attack_16_an_unset_old_value_is_said_so(tmp_path: Path) -> None:
    image = tmp_path / "m.flash.yaml"
    assert CliRunner().invoke(cli, ["--port", PLAIN, "robot", "pull", str(image)]).exit_code == 0
    image.write_text("".join(line for line in image.read_text().splitlines(keepends=True)
                             if "TicksMM:" not in line))
    assert write_image_values(str(image), {"TicksMM": 128}) == [f"{image}: flash.TicksMM (unset) -> 128"]


@pytest.mark.parametrize("option", ["--distance", "--turns", "--runs", "--max-speed", "--track"])
def test_attack_16_non_ascii_digits_are_refused_in_options(option: str) -> None:
    robot, url = _robot()
    result = _invoke(url, "ticks", "--allow-motion", option, "\u0661\u0660\u0660", stdin="100\n")
    assert result.exit_code == 2
    assert "is not a number in ASCII digits (0-9)" in result.stderr
    assert robot.received == []


def test_attack_16_an_empty_image_is_refused() -> None:
    robot, url = _robot()
    with pytest.raises(SettingError, match="image='': give the path of a FLASH image") as info:
        p2cfg.calibrate_robot(url, "ticks", measure=lambda r: r.reported, allow_motion=True, image="")
    assert info.value.exit_code == 2 and robot.received == []


def test_attack_16_a_missing_image_is_a_usage_error(tmp_path: Path) -> None:
    robot, url = _robot()
    result = _invoke(url, "ticks", "--allow-motion", "--image", str(tmp_path / "none.yaml"),
                     stdin="3000\n")
    assert result.exit_code == 2
    assert "no such calibration image; nothing was driven" in result.stderr
    assert _motion(robot) == []


def test_attack_07_a_sigterm_while_stopping_waits_for_the_stop(tmp_path: Path) -> None:
    """Ctrl-C while driving, then SIGTERM as E_STOP goes out: the stop and the restore finish,
    then the SIGTERM is delivered (to the handler it had)."""
    bench = Bench.make(tmp_path, Physics())
    bench.robot.working["TicksMM"] = 130

    def ours(signum: int, frame: Any) -> None:
        raise _Killed("SIGTERM")

    def on_sip(sip: Any) -> None:
        if sip.moving:
            raise KeyboardInterrupt

    def trace(line: str) -> None:
        if line.startswith("> E_STOP"):
            os.kill(os.getpid(), signal.SIGTERM)

    previous = signal.signal(signal.SIGTERM, ours)
    try:
        with pytest.raises(_Killed):
            calibrate(bench.url, ["ticks"], Settings(allow_motion=True, distance=2000),
                      ask=bench.tape, say=bench.said.append, on_sip=on_sip, trace=trace)
        assert signal.getsignal(signal.SIGTERM) is ours
    finally:
        signal.signal(signal.SIGTERM, previous)
    sent = [c for c, _ in bench.robot.commands() if c != 0]
    assert sent[sent.index(MOVE) + 1:sent.index(MOVE) + 3] == [E_STOP, STOP] and sent[-1] == CLOSE
    assert bench.robot.working["TicksMM"] == 130 and bench.robot.working["TransVelMax"] == 750
