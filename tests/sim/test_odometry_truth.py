"""Odometry against the true pose under perfect physics while driving AND turning at once,
through the ramps: the standard runs (straight, then turn in place) never move and turn in
the same step, so an odometry that integrates at the start heading of each step would pass
them.  Perfect physics: the controller's belief is the truth, to 0.05 mm (it is within 0.001 mm; a start-heading
integration is off by more than 0.1 mm here)."""

from __future__ import annotations

import pytest

from .test_physics import ENABLE, _robot, _run

VEL, RVEL = 11, 21


@pytest.mark.parametrize(("vel", "rvel"), [(400, 40), (300, -60), (-250, 30)])
def test_odometry_follows_the_truth_on_ramped_arcs(vel: int, rvel: int) -> None:
    robot, host = _robot()
    host.send(ENABLE, 1)
    host.send(VEL, vel)
    host.send(RVEL, rvel)  # both ramp up together: curved, accelerating motion
    _run(host, 3)
    host.send(RVEL, -rvel)  # the turn reverses while still moving
    _run(host, 2)
    host.send(VEL, 0)
    host.send(RVEL, 0)  # and both ramp down
    _run(host, 4)
    x, y, th = robot.truth
    assert abs(robot.drive.x) + abs(robot.drive.y) > 500  # it really went somewhere
    assert (robot.drive.x, robot.drive.y, robot.drive.th) == (
        pytest.approx(x, abs=0.05), pytest.approx(y, abs=0.05), pytest.approx(th, abs=1e-6))
