"""The FLASH a simulated controller boots with (:func:`p2cfg.sim.robot._boot_values`)."""

from __future__ import annotations

import pytest

from p2cfg.errors import SettingError
from p2cfg.sim.models import DEFAULT_NAME, DEFAULT_SERIAL, baud_index, model_spec
from p2cfg.sim.robot import SimRobot, _boot_values

SPEC = model_spec("p3dx-sh")


def boot(**kwargs):
    args = {"serial": None, "overrides": None, "name": None, "baud": None, **kwargs}
    return _boot_values(SPEC, None, **args)


def test_defaults_name_and_serial() -> None:
    values = boot()
    assert values["Name"] == DEFAULT_NAME and values["SerialNumber"] == DEFAULT_SERIAL
    assert values == SimRobot("p3dx-sh").flash


def test_name_wins_over_overrides_and_identifiers_are_cut() -> None:
    values = boot(overrides={"Name": "Other", "TransVelMax": 500}, name="N" * 30, serial="S" * 30)
    assert values["Name"] == "N" * 19 and values["SerialNumber"] == "S" * 19
    assert values["TransVelMax"] == 500


def test_baud_is_the_host_baud_index_or_refused() -> None:
    assert boot(baud=38400)["HostBaud"] == baud_index(38400)
    with pytest.raises(SettingError, match="not a controller baud rate"):
        boot(baud=12345)
