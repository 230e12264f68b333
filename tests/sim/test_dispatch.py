"""The simulator's command dispatch tables: one handler per command, none lost."""

from __future__ import annotations

from p2cfg.sim import robot as sim_robot
from p2cfg.sim.robot import SimRobot


def test_each_command_has_one_handler() -> None:
    session = set(SimRobot._SESSION_COMMANDS)
    value = set(SimRobot._VALUE_COMMANDS)
    assert not session & value
    groups = (sim_robot._MOTION, sim_robot._WORKING, sim_robot._CLAMPED, sim_robot._ACCEL,
              sim_robot._AUX_BAUD)
    grouped = [c for g in groups for c in g]
    assert len(grouped) == len(set(grouped)), "a command is in two handler groups"
    # ENABLE, SONAR, DIGOUT, ENCODER, IOREQUEST, HOSTBAUD, the low battery override,
    # BUMPSTALL, GYRORANGE, GYRO: a handler each
    single = {4, 28, 30, 19, 40, 50, 54, 44, 24, 58}
    assert not set(grouped) & single
    assert value == set(grouped) | single


def test_the_session_commands_are_the_ones_acted_on_without_an_argument() -> None:
    # PULSE, OPEN, CLOSE, SETO, CONFIG, STOP, E_STOP, RESET
    assert set(SimRobot._SESSION_COMMANDS) == {0, 1, 2, 7, 18, 29, 55, 253}
