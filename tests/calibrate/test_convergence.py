"""Calibration converges on a simulated robot whose wheels and track are off.

A P3-DX with wheel_scale 1.03, wheel_diff 0.01 and track_scale 0.97, calibrated
with one run each of drift, ticks and revcount (answers from its truth file, as
a person with a tape measure would give them), then driven 2000 mm straight and
turned 360 degrees: the truth is within 0.5 % / 20 mm / 1 degree.  Before, the
same runs are off by the errors put in.  Virtual time: no waiting.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from p2cfg.sim.kinematics import Physics

from .helpers import Bench

ERRORS = Physics(wheel_scale=1.03, wheel_diff=0.01, track_scale=0.97)
GYRO = {"GyroType": 2, "GyroCW": 940, "GyroCCW": 950}


def _assert_off_before(bench: Bench, *, gyro_scale: float | None = None) -> None:
    before = bench.check_straight()
    assert before["distance"] == pytest.approx(2060, abs=3)  # wheel_scale: +3 %
    assert before["lateral"] < -50  # the larger left wheel curves it right
    turn = bench.check_turn()
    if gyro_scale is None:
        assert turn == pytest.approx(360 * 1.03 / 0.97, abs=0.5)  # wheels and track
    else:
        assert turn == pytest.approx(360 * gyro_scale, abs=0.5)  # the gyro rules the heading


def _assert_calibrated(bench: Bench) -> None:
    after = bench.check_straight()
    assert after["distance"] == pytest.approx(2000, rel=0.005)
    assert abs(after["lateral"]) < 20
    assert bench.check_turn() == pytest.approx(360, abs=1.0)


def test_drift_ticks_revcount_converge(tmp_path: Path) -> None:
    bench = Bench.make(tmp_path, ERRORS)
    _assert_off_before(bench)
    report = bench.run(["drift", "ticks", "revcount"], distance=2000)
    values = report.flash_values  # type: ignore[attr-defined]
    assert set(values) == {"DriftFactor", "TicksMM", "RevCount"}
    assert bench.robot.working["TicksMM"] == values["TicksMM"] == 125
    assert bench.robot.working["RevCount"] == values["RevCount"]
    assert 70 <= values["DriftFactor"] <= 95  # 8192 x 0.01 = 82, give or take the track
    assert len(bench.tape.answers) == 3
    _assert_calibrated(bench)


def test_the_gyro_step_corrects_a_firmware_gyro(tmp_path: Path) -> None:
    bench = Bench.make(tmp_path, Physics(1.03, 0.01, 0.97, gyro_scale=0.98), **GYRO)
    _assert_off_before(bench, gyro_scale=0.98)
    report = bench.run(["drift", "ticks", "revcount", "gyro"], distance=2000)
    values = report.flash_values  # type: ignore[attr-defined]
    assert values["GyroCCW"] == pytest.approx(950 / 0.98, abs=2)
    assert values["GyroCW"] == pytest.approx(940 / 0.98, abs=2)
    commands = bench.robot.commands()
    assert (58, 0) in commands and commands.index((58, 0)) < commands.index((89, values["DriftFactor"]))
    assert bench.robot.gyro_on  # back on after the gyro-off steps
    _assert_calibrated(bench)
