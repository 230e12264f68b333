"""A measurement of 0 is refused as implausible, never divided by."""

from __future__ import annotations

import pytest

import p2cfg


def test_a_measured_distance_of_zero_is_a_setting_error_not_a_division_by_zero() -> None:
    with pytest.raises(p2cfg.SettingError) as info:
        p2cfg.calibrate_robot("sim://p3dx-sh?clock=virtual", ["ticks"], measure=lambda request: 0,
                              allow_motion=True)
    assert str(info.value).startswith("ticks: measured 0 is too far from the 3000.0 the robot reports")
