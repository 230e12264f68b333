"""Fleets: every robot of a lab at once (``p2cfg fleet``).

:mod:`.model` reads and writes the fleet file (``kind: fleet``), :mod:`.run`
runs one job per robot concurrently and stops them cleanly, :mod:`.ops` holds
the operations -- :func:`status`, :func:`pull`, :func:`audit`, :func:`push`,
:func:`discover` and :func:`init` -- each returning a typed
:class:`FleetResult`.

Typical use::

    from p2cfg.fleet import audit, load_fleet

    result = audit(load_fleet("fleet.yaml"))
    for robot in result.robots:
        print(robot.robot.name, robot.state, [d.name for d in robot.drift])
"""

from __future__ import annotations

from .model import Fleet, FleetRobot, load_fleet, render_fleet
from .ops import (
    AuditResult,
    FleetResult,
    PullResult,
    PushResult,
    RobotResult,
    Settings,
    audit,
    discover,
    init,
    pull,
    push,
    status,
)

__all__ = [
    "AuditResult", "Fleet", "FleetResult", "FleetRobot", "PullResult", "PushResult", "RobotResult",
    "Settings", "audit", "discover", "init", "load_fleet", "pull", "push", "render_fleet", "status",
]
