"""Fleet operations: status, pull, audit and push of every robot at once, and init.

Every operation runs the single-robot machinery (:mod:`p2cfg.link` for the
handshake, :mod:`p2cfg.flash` for images, differences and pushes,
:mod:`p2cfg.params.lookup` and the validation runner for parameter files) once
per robot, concurrently (:func:`p2cfg.fleet.run.run_all`), and returns a
:class:`FleetResult`: one typed result per robot, in the fleet file's order.
Per-robot failures are results, never exceptions; only a broken fleet file
raises.

The operations live one per module, and every public name is importable from
here: :mod:`.results` (states, :class:`Settings`, the result types),
:mod:`.connect` (each robot's session, :func:`status`), :mod:`.images` (the
files a robot depends on), :mod:`.pull`, :mod:`.push`, :mod:`.audit` and
:mod:`.discover` (:func:`discover`, :func:`init`).
"""

from __future__ import annotations

from p2cfg.fleet.audit import audit
from p2cfg.fleet.connect import ROBOT_FAILURES, identity_state, session, status
from p2cfg.fleet.discover import (
    InitResult,
    check_init_args,
    check_init_target,
    discover,
    expand_ports,
    init,
    write_file,
)
from p2cfg.fleet.images import load_image
from p2cfg.fleet.pull import pull
from p2cfg.fleet.push import push
from p2cfg.fleet.results import (
    DIFFERENT,
    DRIFT,
    INTERRUPTED,
    INVALID,
    LOST,
    NOT_STARTED,
    OK,
    OK_STATES,
    PARTIAL,
    READ_ONLY,
    REFUSED,
    RR,
    SIMULATOR,
    UNCHANGED,
    UNREACHABLE,
    UNREACHABLE_STATES,
    UPDATED,
    VERIFIED,
    WOULD_SEND,
    WRITTEN,
    AuditResult,
    Drift,
    FileProblem,
    FleetResult,
    PullResult,
    PushResult,
    RobotResult,
    Settings,
)

__all__ = [
    "AuditResult",
    "DIFFERENT",
    "DRIFT",
    "Drift",
    "FileProblem",
    "FleetResult",
    "INTERRUPTED",
    "INVALID",
    "LOST",
    "NOT_STARTED",
    "OK",
    "OK_STATES",
    "PARTIAL",
    "PullResult",
    "PushResult",
    "READ_ONLY",
    "REFUSED",
    "RR",
    "RobotResult",
    "SIMULATOR",
    "Settings",
    "UNCHANGED",
    "UNREACHABLE",
    "UNREACHABLE_STATES",
    "UPDATED",
    "VERIFIED",
    "WOULD_SEND",
    "WRITTEN",
    "ROBOT_FAILURES",
    "identity_state",
    "session",
    "status",
    "load_image",
    "pull",
    "push",
    "audit",
    "InitResult",
    "check_init_args",
    "check_init_target",
    "discover",
    "expand_ports",
    "init",
    "write_file",
]
