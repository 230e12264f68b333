"""p2cfg.calibrate_robot: calibration from a script, measurements from a callable.

The simulated P3-DX has wheels 3 % large, the left one 1 % larger and a track 3 %
narrower than its FLASH values assume; ``measure`` reads the simulator's true pose
(as motion capture would), on virtual time.  The session, its safety and its
arithmetic are the CLI's (tests/calibrate); these tests pin what the API adds.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
from click.testing import CliRunner

import p2cfg
from p2cfg.cli import cli
from p2cfg.sim.kinematics import Physics
from p2cfg.sim.protocol_sim import VirtualClock, share
from p2cfg.sim.robot import SimRobot
from tests.calibrate.helpers import last_pose, measure

E_STOP, STOP, TICKSMM = 55, 29, 93
ERRORS = Physics(wheel_scale=1.03, wheel_diff=0.01, track_scale=0.97)


class Tracker:
    """``measure`` from the truth file: each run from where the last one ended."""

    def __init__(self, truth: Path) -> None:
        self.truth = truth
        self.start = last_pose(truth) if truth.exists() else (0.0, 0.0, 0.0)
        self.requests: list[p2cfg.MeasurementRequest] = []
        #: the truth of each run: distance, forward, lateral, turn
        self.seen: list[dict[str, float]] = []

    def __call__(self, request: p2cfg.MeasurementRequest) -> float:
        end = last_pose(self.truth)
        got = measure(self.start, end)
        self.start = end
        self.requests.append(request)
        self.seen.append(got)
        key = {"distance": "distance", "lateral offset": "lateral", "turn": "turn"}[request.quantity]
        return round(abs(got[key]) if key == "turn" else got[key], 1)


def _robot(tmp_path: Path, physics: Physics = ERRORS, **overrides: Any) -> tuple[SimRobot, str, Path]:
    truth = tmp_path / "truth.jsonl"
    robot = SimRobot("p3dx-sh", physics=physics, truth=str(truth), keep_working=True,
                     overrides=overrides or None)
    return robot, share(robot, clock=VirtualClock()), truth


def test_values_improve_against_the_simulator_truth(tmp_path: Path) -> None:
    robot, url, truth = _robot(tmp_path)
    tracker = Tracker(truth)
    said: list[str] = []
    report = p2cfg.calibrate_robot(url, ["check", "drift", "ticks", "revcount", "check"],
                                   measure=tracker, allow_motion=True, distance=2000,
                                   say=said.append)
    assert [(r.step, r.quantity, r.unit, r.run, r.runs, r.reported, r.commanded, r.direction)
            for r in tracker.requests] == [
        ("check", "distance", "mm", 1, 1, 2000.0, 2000, "forward"),
        ("drift", "lateral offset", "mm", 1, 1, 0.0, 2000, "forward"),
        ("ticks", "distance", "mm", 1, 1, 2000.0, 2000, "forward"),
        ("revcount", "turn", "degrees", 1, 1, 360.0, 360, "counter-clockwise"),
        ("check", "distance", "mm", 1, 1, 2000.0, 2000, "forward"),
    ]
    assert tracker.requests[1].prompt == "lateral offset at the end, in mm, left positive, measured: "
    assert [s.step for s in report.steps] == ["check", "drift", "ticks", "revcount", "check"]
    assert report.flash_values == {"DriftFactor": 89, "TicksMM": 125, "RevCount": 15690}
    assert {k: robot.working[k] for k in report.flash_values} == report.flash_values
    assert report.steps[2].values == {"TicksMM": (128, 125)}
    # a run's reported is the odometry of what was measured: a drift run's lateral offset
    assert report.steps[1].runs == (p2cfg.CalibrationRun("lateral offset", "mm", 0.0, -60.9, 0.0),)
    assert report.steps[3].runs == (p2cfg.CalibrationRun("turn", "degrees", 360.0, 380.2, 0.0),)
    before, after = tracker.seen[0], tracker.seen[-1]
    assert report.steps[0].runs[0].measured == 2059.7  # 3 % too far
    assert before["lateral"] == pytest.approx(-60.9, abs=0.1)
    assert report.steps[-1].runs[0].measured == 2000.9  # 0.04 %
    assert abs(after["lateral"]) < 5 and abs(after["turn"]) < 0.3
    # and a turn with the calibrated values, on the same robot (it keeps its working values)
    turn = Tracker(truth)
    check = p2cfg.calibrate_robot(url, "check", measure=turn, allow_motion=True, check_turn=True)
    assert check.steps[0].runs[0].measured == pytest.approx(360, abs=0.3)  # 382 before
    assert turn.requests[0].quantity == "turn" and check.steps[0].values == {}
    assert report.simulator and report.identity.name == "p2cfg-sim" and report.identity.simulator
    assert "the robot reports 2000.0 mm, lateral 0.0 mm" in said


def test_the_gyro_step_asks_each_direction(tmp_path: Path) -> None:
    robot, url, truth = _robot(tmp_path, Physics(gyro_scale=0.98), GyroType=2, GyroCW=940,
                               GyroCCW=950)
    tracker = Tracker(truth)
    report = p2cfg.calibrate_robot(url, ["gyro"], measure=tracker, allow_motion=True, runs=2)
    assert [(r.direction, r.run, r.runs, r.commanded) for r in tracker.requests] == [
        ("counter-clockwise", 1, 2, 360), ("counter-clockwise", 2, 2, 360),
        ("clockwise", 1, 2, -360), ("clockwise", 2, 2, -360)]
    assert report.flash_values == {"GyroCCW": 969, "GyroCW": 959}  # 950 / 0.98, 940 / 0.98
    assert len(report.steps[0].runs) == 4


def test_nothing_moves_without_allow_motion(tmp_path: Path) -> None:
    robot, url, truth = _robot(tmp_path)
    tracker = Tracker(truth)
    with pytest.raises(p2cfg.RefusedCommand, match="nothing moves without allow_motion=True") as info:
        p2cfg.calibrate_robot(url, ["ticks"], measure=tracker)
    assert "allow_motion=True" in info.value.hint and "--" not in str(info.value)
    assert robot.received == [] and tracker.requests == []  # not even connected


@pytest.mark.parametrize(("kwargs", "message"), [
    ({"distance": 50}, r"distance=50: give 100\.\.32767 mm"),
    ({"turns": 0}, r"turns=0: give 1\.\.10"),
    ({"runs": True}, r"runs=True: give 1\.\.20"),
    ({"drift_sign": 2}, r"drift_sign=2: give \+1 or -1"),
    ({"steps": ["ticks", "spin"]}, r"unknown calibration step\(s\): spin"),
    ({"steps": []}, r"unknown calibration step\(s\): \(none\)"),
    ({"measure": 2043}, "measure must be a callable"),
])
def test_bad_arguments_are_refused_before_anything_connects(tmp_path: Path, kwargs: dict[str, Any],
                                                            message: str) -> None:
    robot, url, truth = _robot(tmp_path)
    args: dict[str, Any] = {"steps": ["ticks"], "measure": Tracker(truth), "allow_motion": True,
                            **kwargs}
    with pytest.raises(p2cfg.SettingError, match=message):
        p2cfg.calibrate_robot(url, **args)
    assert robot.received == []


class TrackerLost(Exception):
    pass


def _commands_after_motion(robot: SimRobot) -> list[int]:
    """The commands from the first motion command (MOVE 8, DHEAD 13) on."""
    commands = [c for c, _ in robot.commands()]
    return commands[min(i for i, c in enumerate(commands) if c in (8, 13)):]


def test_a_measure_that_raises_stops_the_robot_and_restores_the_values(tmp_path: Path) -> None:
    robot, url, _ = _robot(tmp_path)
    robot.working["TicksMM"] = 130  # a working value that differs from FLASH
    lost = TrackerLost("the tracker lost the robot")
    said: list[str] = []

    def measure(request: p2cfg.MeasurementRequest) -> float:
        raise lost

    with pytest.raises(TrackerLost) as info:
        p2cfg.calibrate_robot(url, ["ticks"], measure=measure, allow_motion=True, distance=2000,
                              say=said.append)
    assert info.value is lost  # the caller's own exception, unchanged
    assert info.value.__notes__ == ["p2cfg calibrate ticks: stopped (E_STOP, STOP) and restored "
                                    "the working values from before the step"]
    assert said[-1] == ("ticks: TrackerLost from a callback: stopped (E_STOP, STOP) and restored "
                        "the working values from before the step")
    after = _commands_after_motion(robot)
    assert after[after.index(E_STOP) + 1] == STOP
    assert TICKSMM not in after  # no new value sent
    assert robot.working["TicksMM"] == 130 and robot.working["TransVelMax"] == 750  # cap undone


@pytest.mark.parametrize(("answer", "message"), [
    ("2043", "measure returned str '2043' for the distance, not a number"),
    (None, "measure returned NoneType 'None' for the distance, not a number"),
    (True, "measure returned bool 'True' for the distance, not a number"),
    (float("nan"), "nan is not a measurement of the distance"),
    (900.0, "measured 900 is too far from the 2000.0 the robot reports"),
])
def test_a_measurement_that_is_not_one_is_refused_and_restored(tmp_path: Path, answer: object,
                                                               message: str) -> None:
    robot, url, _ = _robot(tmp_path)
    robot.working["TicksMM"] = 130
    with pytest.raises(p2cfg.SettingError, match=message) as info:
        p2cfg.calibrate_robot(url, ["ticks"], measure=lambda request: answer,  # type: ignore[arg-type,return-value]
                              allow_motion=True, distance=2000)
    assert str(info.value).startswith("ticks: ")
    assert str(info.value).endswith("stopped (E_STOP, STOP) and restored the working values from "
                                    "before the step")
    assert E_STOP in _commands_after_motion(robot)
    assert robot.working["TicksMM"] == 130 and robot.working["TransVelMax"] == 750


def test_a_measure_that_exits_still_stops_and_restores(tmp_path: Path) -> None:
    """sys.exit() in a callback is not an Exception; the robot is stopped and restored all the same."""
    robot, url, _ = _robot(tmp_path)
    robot.working["TicksMM"] = 130

    def measure(request: p2cfg.MeasurementRequest) -> float:
        raise SystemExit(4)

    with pytest.raises(SystemExit):
        p2cfg.calibrate_robot(url, ["ticks"], measure=measure, allow_motion=True, distance=2000)
    after = _commands_after_motion(robot)
    assert after[after.index(E_STOP) + 1] == STOP
    assert robot.working["TicksMM"] == 130 and robot.working["TransVelMax"] == 750


def test_ctrl_c_in_measure_stops_and_restores(tmp_path: Path) -> None:
    robot, url, _ = _robot(tmp_path)

    def measure(request: p2cfg.MeasurementRequest) -> float:
        raise KeyboardInterrupt

    said: list[str] = []
    with pytest.raises(KeyboardInterrupt):
        p2cfg.calibrate_robot(url, "revcount", measure=measure, allow_motion=True, say=said.append)
    assert said[-1] == ("interrupted: stopped (E_STOP, STOP) and restored the working values from "
                        "before the step")
    after = _commands_after_motion(robot)
    assert after[after.index(E_STOP) + 1] == STOP
    assert robot.working["RotVelMax"] == 100 and robot.working["RevCount"] == 16570


def test_a_stall_is_motion_stopped_and_measure_is_not_asked(tmp_path: Path) -> None:
    robot, url, truth = _robot(tmp_path)
    from p2cfg.sim.faults import parse_faults

    parse_faults("stall:300", into=robot.faults)
    tracker = Tracker(truth)
    with pytest.raises(p2cfg.MotionStopped, match="wheel stalled") as info:
        p2cfg.calibrate_robot(url, "ticks", measure=tracker, allow_motion=True, distance=2000)
    assert info.value.exit_code == 3 and "restored the working values" in str(info.value)
    assert tracker.requests == [] and robot.working["TransVelMax"] == 750


def test_as_dict_is_json_and_the_cli_document(tmp_path: Path) -> None:
    url = "sim://p3dx-sh?clock=virtual&pace=0"
    report = p2cfg.calibrate_robot(url, ["ticks"], measure=lambda request: 1010.0,
                                   allow_motion=True, distance=1000)
    data = report.as_dict()
    assert json.loads(json.dumps(data)) == data
    assert data["steps"] == [{
        "step": "ticks", "what": "1000 mm straight",
        "runs": [{"quantity": "distance", "unit": "mm", "reported": 1000.0, "measured": 1010.0,
                  "reported_lateral": 0.0}],
        "values": {"TicksMM": {"old": 128, "new": 127}},
        "formula": "TicksMM x reported / measured distance", "pushed": True, "image_diff": [],
    }]
    assert data["robot"]["name"] == "p2cfg-sim" and data["robot"]["robot_class"] == "Pioneer"
    # the same session from the CLI, with 1010 typed: the same document but for the robot
    # (the CLI's has the handshake too) and the run's quantity and unit
    result = CliRunner().invoke(cli, ["--port", url, "calibrate", "ticks", "--allow-motion",
                                      "--distance", "1000", "-o", "json"], input="1010\n")
    assert result.exit_code == 0, result.output
    cli_data = json.loads(result.stdout)
    assert cli_data.pop("ok") is True
    cli_robot, api_robot = cli_data.pop("robot"), data.pop("robot")
    assert {k: cli_robot[k] for k in ("name", "subclass", "serial", "firmware", "simulator")} == \
        {k: api_robot[k] for k in ("name", "subclass", "serial", "firmware", "simulator")}
    for step in data["steps"]:
        for run in step["runs"]:
            del run["quantity"], run["unit"]
    assert data == cli_data


def test_an_image_is_pushed_first_and_written(tmp_path: Path) -> None:
    robot, url, truth = _robot(tmp_path, Physics(wheel_scale=1.03))
    image = tmp_path / "Rover.flash.yaml"
    with p2cfg.connect(url) as connected:
        connected.pull(image)
    image.write_text(image.read_text().replace("RevCount: 16570", "RevCount: 16000"))
    report = p2cfg.calibrate_robot(url, "ticks", measure=Tracker(truth), allow_motion=True,
                                   distance=2000, image=image)
    assert report.image == str(image) and report.image_start == ("RevCount 16570 -> 16000",)
    assert report.steps[0].image_diff == (f"{image}: flash.TicksMM 128 -> 124",)
    assert robot.working["RevCount"] == 16000 and robot.working["TicksMM"] == 124
    assert "TicksMM: 124" in image.read_text()
