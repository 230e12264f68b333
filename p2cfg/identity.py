"""Who a connected robot is, as the Python API says it: :class:`Identity`.

:attr:`p2cfg.Robot.identity` and :attr:`p2cfg.CalibrationReport.identity` are one; it
lives here, below both :mod:`p2cfg.api` and :mod:`p2cfg.calibrate` (which may not import
the API), and is exported as ``p2cfg.Identity``.  Imports nothing heavy.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["Identity", "identity_of"]


@dataclass(frozen=True)
class Identity:
    """Who the robot is: its SYNC2 reply, and the CONFIG fields that identify it."""

    name: str
    robot_class: str
    subclass: str
    #: ``None`` when the robot sent no CONFIG packet (very old firmware)
    serial: str | None
    firmware: str | None
    #: the port URL as opened (``HOST:PORT`` becomes ``socket://HOST:PORT``)
    port: str
    #: whether the robot looks like a simulator rather than a real controller
    simulator: bool
    simulator_reason: str
    #: the baud rate the handshake succeeded at (``None`` over TCP)
    baud: int | None


def identity_of(robot: dict[str, Any]) -> Identity:
    """An :class:`Identity` from ``RobotInfo.as_dict()`` (which calibration reports carry)."""
    return Identity(
        name=robot["name"], robot_class=robot["class"], subclass=robot["subclass"],
        serial=robot["serial"], firmware=robot["firmware"], port=robot["port"],
        simulator=robot["simulator"], simulator_reason=robot["simulator_reason"],
        baud=robot["baud"],
    )
