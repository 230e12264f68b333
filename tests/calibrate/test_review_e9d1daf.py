"""The hostile review of e9d1daf, calibrate: motion settings checked before anything moves
(#6, #7, #23, #39, #40), measurements read unambiguously (#8, #46), the read-only image hint
(#28), partial runs reported (#29), a double Ctrl-C (#53), and on a terminal Enter before
each drive and a progress line (issue 21, class 2)."""

from __future__ import annotations

import json
import os
import signal
import sys
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

import p2cfg
from p2cfg.calibrate import MeasurementRequest, Settings, calibrate, parse_measurement
from p2cfg.cli import cli
from p2cfg.errors import EXIT_USAGE, SettingError
from p2cfg.sim.kinematics import Physics
from p2cfg.sim.protocol_sim import VirtualClock, share
from p2cfg.sim.robot import SimRobot

from .helpers import Bench

MOVE, DHEAD = 8, 13
VIRTUAL = "clock=virtual&pace=0"
DRIFTING = f"sim://p3dx-sh?{VIRTUAL}&wheel_diff=0.01"


def _robot() -> tuple[SimRobot, str]:
    robot = SimRobot("p3dx-sh")
    return robot, share(robot, clock=VirtualClock())


def _motion(robot: SimRobot) -> list[tuple[int, Any]]:
    return [(c, a) for c, a in robot.commands() if c in (MOVE, DHEAD)]


# ---------------------------------------------------------------- #6 #7 #23 #39: settings


@pytest.mark.parametrize(("step", "args", "shown"), [
    ("ticks", ["--distance", "0"], "--distance 0: give 100..32767 mm"),
    ("ticks", ["--distance", "-3000"], "--distance -3000: give 100..32767 mm"),
    ("revcount", ["--turns", "0"], "--turns 0: give 1..10"),
    ("drift", ["--track", "0"], "--track 0: give 100..2000 mm"),
    ("drift", ["--track", "-357"], "--track -357: give 100..2000 mm"),
    ("drift", ["--track", "nan"], "--track nan: give 100..2000 mm"),
    ("drift", ["--track", "inf"], "--track inf: give 100..2000 mm"),
    ("drift", ["--track", "1e9"], "--track 1e+09: give 100..2000 mm"),
    ("ticks", ["--max-speed", "0"], "--max-speed 0: give 1..32767 mm/s"),
    ("revcount", ["--max-turn-speed", "-5"], "--max-turn-speed -5: give 1..32767 deg/s"),
    ("ticks", ["--runs", "0"], "--runs 0: give 1..20"),
])
def test_review_06_07_23_39_motion_settings_are_usage_errors_before_anything_moves(
        step: str, args: list[str], shown: str) -> None:
    """#6 (0 was read as the default), #7 (negative track), #23 (NaN track: a traceback
    after driving), #39 (exit 1 where the help says usage is 2): refused, exit 2, unconnected."""
    robot, url = _robot()
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", step, "--allow-motion", *args],
                                input="3000\n-61\n360\n")
    assert result.exit_code == 2, result.output
    assert result.stderr.splitlines()[0] == f"p2cfg: error: {shown}"
    assert robot.received == []  # not even connected
    as_json = CliRunner().invoke(cli, ["--port", url, "calibrate", step, "--allow-motion", *args,
                                       "-o", "json"], input="3000\n")
    error = json.loads(as_json.stdout)["error"]
    assert as_json.exit_code == 2 and error["exit"] == 2 and error["message"] == shown
    assert robot.received == []


def test_review_39_help_lists_the_settings_as_usage_errors() -> None:
    text = "".join(CliRunner().invoke(cli, ["calibrate", "--help"]).output.split())
    assert "".join("2 usage (no --allow-motion; --distance, --turns, --runs, --max-speed, "
                   "--max-turn-speed or --track out of range, before anything moves; also a missing --image, "
                   "check with both --turns and --distance)".split()) in text


@pytest.mark.parametrize(("values", "shown"), [
    ({"track": -357.0}, "track=-357.0: give 100..2000 mm"),
    ({"track": float("nan")}, "track=nan: give 100..2000 mm"),
    ({"track": 0.0}, "track=0.0: give 100..2000 mm"),
    ({"distance": 0}, "distance=0: give 100..32767 mm"),
    ({"max_speed": 0}, "max_speed=0: give 1..32767 mm/s"),
    ({"allow_motion": "no"}, "allow_motion='no': give True to let the robot drive, or False"),
    ({"allow_motion": 1}, "allow_motion=1: give True to let the robot drive, or False"),
])
def test_review_07_23_40_the_api_checks_the_same_before_connecting(values: dict[str, Any],
                                                                     shown: str) -> None:
    """#7/#23: calibrate_robot(track=-357 or NaN) drove; #40: allow_motion="no" drove."""
    robot, url = _robot()
    settings = {"allow_motion": True, **values}
    with pytest.raises(SettingError) as info:
        p2cfg.calibrate_robot(url, "drift", measure=lambda request: -61.0, **settings)
    assert str(info.value) == shown and info.value.exit_code == EXIT_USAGE
    assert robot.received == []


def test_review_46_max_speed_above_trans_vel_max_is_said_not_narrated() -> None:
    """#46: ``--max-speed`` above TransVelMax (750) was narrated as if it applied."""
    result = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?{VIRTUAL}", "calibrate", "ticks",
                                      "--allow-motion", "--distance", "1000", "--max-speed", "1000"],
                                input="1000\n")
    assert result.exit_code == 0, result.output
    err = result.stderr.splitlines()
    assert err[0] == ("--max-speed 1000 is above the robot's TransVelMax (750 mm/s), which stays "
                      "the limit: the runs go at up to 750 mm/s")
    assert err[1].startswith("ticks: drives 1000 mm straight ahead at up to 750 mm/s;")
    assert "1000 mm/s" not in result.stderr.replace("--max-speed 1000", "")


def test_drift_without_a_known_track_is_refused_before_the_first_step_drives() -> None:
    """Found with #23: ``ticks drift`` drove the ticks run before the track was found missing."""
    robot, url = _robot()
    from p2cfg.calibrate import Session

    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(Session, "track", lambda self: (_ for _ in ()).throw(SettingError("no track")))
        with pytest.raises(SettingError, match="no track"):
            calibrate(url, ["ticks", "drift"], Settings(allow_motion=True), ask=lambda p: "3000",
                      say=lambda t: None)
    assert _motion(robot) == []


# ---------------------------------------------------------------- #8 #46: measurements


@pytest.mark.parametrize(("text", "what", "written"), [
    ("-6,1", "lateral offset", "write -6.1 with a decimal point"),
    ("1,5", "lateral offset", "write 1.5 with a decimal point"),
    ("0,500", "distance", "write 0.500 with a decimal point"),
    ("2,04,3", "distance", "write the number without commas"),
])
def test_review_08_a_decimal_comma_is_refused_with_how_to_write_it(text: str, what: str,
                                                                    written: str) -> None:
    with pytest.raises(SettingError) as info:
        parse_measurement(text, what)
    assert f"{text!r} has a decimal comma" in str(info.value) and written in str(info.value)
    assert "thousands separator (2,043 is 2043)" in info.value.hint


@pytest.mark.parametrize(("text", "value"), [("2,043", 2043.0), ("-12,345.5", -12345.5)])
def test_review_08_a_thousands_separator_is_still_read(text: str, value: float) -> None:
    assert parse_measurement(text, "distance") == value


def test_review_08_cli_decimal_comma_changes_nothing() -> None:
    robot = SimRobot("p3dx-sh", physics=Physics(wheel_diff=0.01), keep_working=True)
    url = share(robot, clock=VirtualClock())
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "drift", "--allow-motion",
                                      "--distance", "2000"], input="-6,1\n")
    assert result.exit_code == 1
    assert "'-6,1' has a decimal comma" in result.stderr and "write -6.1" in result.stderr
    assert robot.working["DriftFactor"] == 0


@pytest.mark.parametrize(("text", "what", "message"), [
    ("2059 deg", "distance", "distance: '2059 deg': the distance is measured in mm, not 'deg'"),
    ("382 mm", "turn", "turn: '382 mm': the turn is measured in degrees, not 'mm'"),
    ("2.059 m", "distance", "distance: '2.059 m': the distance is measured in mm, not 'm'"),
])
def test_review_46_a_unit_other_than_the_quantitys_is_refused(text: str, what: str,
                                                               message: str) -> None:
    with pytest.raises(SettingError) as info:
        parse_measurement(text, what)
    assert str(info.value) == message


# ---------------------------------------------------------------- #28: the image's hint


def test_review_28_a_read_only_image_hint_offers_no_force(tmp_path: Path) -> None:
    image = tmp_path / "img.flash.yaml"
    pulled = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?{VIRTUAL}", "robot", "pull", str(image)])
    assert pulled.exit_code == 0, pulled.output
    image.chmod(0o444)
    result = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?{VIRTUAL}", "calibrate", "ticks",
                                      "--allow-motion", "--image", str(image)], input="3000\n")
    assert result.exit_code == 2 and "is read-only" in result.stderr
    assert "--force" not in result.output and "chmod u+w" in result.stderr


# ---------------------------------------------------------------- #29: a partial run


def _pulled(tmp_path: Path) -> Path:
    image = tmp_path / "m.flash.yaml"
    pulled = CliRunner().invoke(cli, ["--port", DRIFTING, "robot", "pull", str(image)])
    assert pulled.exit_code == 0, pulled.output
    return image


def test_review_29_a_failed_later_step_reports_the_finished_ones_json(tmp_path: Path) -> None:
    image = _pulled(tmp_path)
    result = CliRunner().invoke(cli, ["--port", DRIFTING, "calibrate", "drift", "ticks", "--allow-motion",
                                      "--distance", "2000", "--image", str(image), "-o", "json"],
                                input="-61\nabc\n")
    assert result.exit_code == 1
    data = json.loads(result.stdout)  # one document
    assert data["ok"] is False and data["error"]["exit"] == 1
    assert "'abc' is not a number" in data["error"]["message"]
    assert "finished before it, and kept: drift (DriftFactor 0 -> 89, written to" in data["error"]["message"]
    assert [s["step"] for s in data["steps"]] == ["drift"]
    assert data["steps"][0]["values"] == {"DriftFactor": {"old": 0, "new": 89}}
    assert data["steps"][0]["image_diff"] == [f"{image}: flash.DriftFactor 0 -> 89"]
    assert data["flash_values"] == {"DriftFactor": 89}


def test_review_29_a_failed_later_step_reports_the_finished_ones_text(tmp_path: Path) -> None:
    image = _pulled(tmp_path)
    result = CliRunner().invoke(cli, ["--port", DRIFTING, "calibrate", "drift", "ticks", "--allow-motion",
                                      "--distance", "2000", "--image", str(image)], input="-61\nabc\n")
    assert result.exit_code == 1
    assert result.stdout.splitlines()[1:4] == [
        "drift: DriftFactor 0 -> 89 (working value, verified; drift from the arc: e = -2 b y / d^2, "
        "b = 357.1 mm; sign +1)",
        f"  {image}: flash.DriftFactor 0 -> 89",
        "new FLASH values: DriftFactor 89",
    ]
    assert "p2cfg: error: ticks: distance: 'abc' is not a number" in result.stderr


def test_review_29_the_api_error_carries_the_finished_steps() -> None:
    answers = iter([-61.0, 1e6])

    def measure(request: MeasurementRequest) -> float:
        return next(answers)

    with pytest.raises(SettingError) as info:
        p2cfg.calibrate_robot(DRIFTING, ["drift", "ticks"], measure=measure, allow_motion=True,
                              distance=2000)
    partial = info.value.partial_report  # type: ignore[attr-defined]
    assert isinstance(partial, p2cfg.CalibrationReport)
    assert [s.step for s in partial.steps] == ["drift"] and partial.flash_values == {"DriftFactor": 89}


# ---------------------------------------------------------------- #53: a double Ctrl-C


def test_review_53_a_second_ctrl_c_does_not_cut_the_stop_or_its_report(tmp_path: Path) -> None:
    bench = Bench.make(tmp_path, Physics())
    bench.robot.working["TicksMM"] = 130
    sips: list[Any] = []

    def on_sip(sip: Any) -> None:
        sips.append(sip)
        if sip.moving and len(sips) == 40:
            os.kill(os.getpid(), signal.SIGINT)  # the first Ctrl-C, while driving

    def trace(line: str) -> None:
        if line.startswith("> E_STOP"):
            os.kill(os.getpid(), signal.SIGINT)  # the second, while stopping

    with pytest.raises(KeyboardInterrupt):
        calibrate(bench.url, ["ticks"], Settings(allow_motion=True, distance=2000), ask=bench.tape,
                  say=bench.said.append, on_sip=on_sip, trace=trace)
    assert "interrupted: stopped (E_STOP, STOP) and restored the working values from before " \
           "the step" in bench.said
    assert bench.robot.working["TicksMM"] == 130 and bench.robot.working["TransVelMax"] == 750
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# ---------------------------------------------------------------- on a terminal


def _terminal(patch: pytest.MonkeyPatch, stdin: bool, stderr: bool) -> None:
    import p2cfg.cli.calibrate as command

    patch.setattr(command, "_stdin_is_terminal", lambda: stdin, raising=False)
    patch.setattr(command, "_stderr_is_terminal", lambda: stderr, raising=False)
    # the person sees the prompts on (the runner's) stderr
    patch.setattr(command, "_prompt_stream", lambda: sys.stderr, raising=False)


def test_on_a_terminal_enter_is_awaited_before_each_drive(monkeypatch: pytest.MonkeyPatch) -> None:
    _terminal(monkeypatch, stdin=True, stderr=False)
    robot, url = _robot()
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "revcount", "--allow-motion",
                                      "--runs", "2"], input="\n360\n\n360\n")
    assert result.exit_code == 0, result.output
    assert result.stderr.count("press Enter to turn 360 degrees counter-clockwise in place "
                               "(Ctrl-C stops): ") == 2


def test_on_a_terminal_no_enter_means_no_motion(monkeypatch: pytest.MonkeyPatch) -> None:
    _terminal(monkeypatch, stdin=True, stderr=False)
    robot, url = _robot()
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "ticks", "--allow-motion",
                                      "--distance", "1000"], input="")
    assert result.exit_code == 1
    assert "not started: standard input ended before Enter (drive 1000 mm straight ahead)" in result.stderr
    assert _motion(robot) == []


def test_yes_and_a_pipe_do_not_wait(monkeypatch: pytest.MonkeyPatch) -> None:
    _terminal(monkeypatch, stdin=True, stderr=False)
    result = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?{VIRTUAL}", "calibrate", "ticks",
                                      "--allow-motion", "--distance", "1000", "--yes"], input="1000\n")
    assert result.exit_code == 0 and "press Enter" not in result.stderr
    _terminal(monkeypatch, stdin=False, stderr=False)
    piped = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?{VIRTUAL}", "calibrate", "ticks",
                                     "--allow-motion", "--distance", "1000"], input="1000\n")
    assert piped.exit_code == 0 and "press Enter" not in piped.stderr


def test_on_a_terminal_progress_is_shown_while_driving(monkeypatch: pytest.MonkeyPatch) -> None:
    _terminal(monkeypatch, stdin=False, stderr=True)
    result = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?{VIRTUAL}", "calibrate", "ticks",
                                      "--allow-motion", "--distance", "1000"], input="1000\n")
    assert result.exit_code == 0
    assert "\rthe 1000 mm run: 1000 mm, heading +0 degrees so far\x1b[K" in result.stderr
    assert "\r\x1b[K\nthe robot reports 1000.0 mm" in result.stderr  # the line is cleared first
    quiet = CliRunner().invoke(cli, ["--port", f"sim://p3dx-sh?{VIRTUAL}", "calibrate", "ticks",
                                     "--allow-motion", "--distance", "1000", "-o", "json"],
                               input="1000\n")
    assert quiet.exit_code == 0 and "so far" not in quiet.stderr
    json.loads(quiet.stdout)


def test_review_31_a_late_config_gives_calibrate_the_robots_serial(monkeypatch: pytest.MonkeyPatch) -> None:
    """A handshake without CONFIG: the CONFIG calibrate reads afterwards fills in the identity
    (the serial the --image identity check compares), as fleet and robot sessions do."""
    import dataclasses

    from p2cfg.link import Link

    connect = Link.connect

    def no_config(self: Link, *args: Any, **kwargs: Any) -> Any:
        return dataclasses.replace(connect(self, *args, **kwargs), config=None)

    monkeypatch.setattr(Link, "connect", no_config)
    _robot_, url = _robot()
    report = p2cfg.calibrate_robot(url, "ticks", measure=lambda request: request.commanded,
                                   allow_motion=True)
    assert report.identity.serial == "SIM0001"
