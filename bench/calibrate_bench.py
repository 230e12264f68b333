"""Calibration on the simulator: errors before and after ``p2cfg calibrate``.

A simulated P3-DX with ``wheel_scale=1.03, wheel_diff=0.01, track_scale=0.97``
(and, for the gyro rows, a firmware gyro with ``gyro_scale=0.98``) is driven a
2000 mm straight run and a 360 degree turn, calibrated with one run each of
drift, ticks and revcount (and gyro), answered from its truth file as a person
with a tape measure would, and driven the same runs again.  Errors are the
truth's: distance (% of 2000 mm), lateral offset (mm), turn (degrees).  The
robot runs on simulated time (``clock=virtual``); the wall time of the whole
session is reported too.

Targets (the issue's "done when"): distance within 0.5 %, lateral under 20 mm,
turn within 1 degree after calibration.
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path
from typing import Any

CASES = (
    ("P3-DX", {"wheel_scale": 1.03, "wheel_diff": 0.01, "track_scale": 0.97}, {}, ["drift", "ticks", "revcount"]),
    ("P3-DX + gyro", {"wheel_scale": 1.03, "wheel_diff": 0.01, "track_scale": 0.97, "gyro_scale": 0.98},
     {"GyroType": 2, "GyroCW": 940, "GyroCCW": 950}, ["drift", "ticks", "revcount", "gyro"]),
)


def _errors(bench: Any) -> tuple[float, float, float]:
    straight = bench.check_straight(2000)
    turn = bench.check_turn(1)
    return abs(straight["distance"] - 2000) / 20.0, abs(straight["lateral"]), abs(turn - 360)


def _case(label: str, physics: dict[str, float], overrides: dict[str, int],
          steps: list[str]) -> list[dict[str, Any]]:
    from p2cfg.sim.kinematics import Physics
    from tests.calibrate.helpers import Bench

    with tempfile.TemporaryDirectory() as tmp:
        started = time.perf_counter()
        bench = Bench.make(Path(tmp), Physics(**physics), **overrides)
        before = _errors(bench)
        bench.run(steps, distance=2000)
        after = _errors(bench)
        wall = time.perf_counter() - started
    rows = []
    for i, (what, unit, target) in enumerate((("distance error", "%", 0.5), ("lateral offset", "mm", 20.0),
                                               ("turn error", "deg", 1.0))):
        rows.append({"name": f"calibrate {label}: {what} after", "value": round(after[i], 3), "unit": unit,
                     "target": f"< {target:g} {unit}", "met": after[i] < target,
                     "note": f"before {before[i]:.3g} {unit}"})
    rows.append({"name": f"calibrate {label}: wall time of the session", "value": wall, "unit": "s",
                 "target": "-", "met": True,
                 "note": f"robot on simulated time; {' '.join(steps)} and 2 checks before and after"})
    return rows


def run(quick: bool = False) -> list[dict[str, Any]]:
    rows: list[dict[str, Any]] = []
    for case in CASES:
        rows += _case(*case)
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
