"""Each robot's session and the per-robot run every operation shares: connect (CLOSE on
the way out), judge who answered, collect the results (:func:`status` is just that)."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

from p2cfg.errors import Interrupted, LinkError, LinkTimeout, PortURLError
from p2cfg.fleet.model import Fleet, FleetLike, FleetRobot, as_fleet
from p2cfg.fleet.results import (
    DIFFERENT,
    INTERRUPTED,
    INVALID,
    OK,
    SIMULATOR,
    UNREACHABLE,
    FleetResult,
    RobotResult,
    Settings,
    _settings,
)
from p2cfg.fleet.run import StopClock, run_all


@contextmanager
def session(robot: FleetRobot, settings: Settings, clock: StopClock) -> Iterator[tuple[Any, Any, Any]]:
    """A connected link to ``robot``, its RobotInfo and CONFIG; CLOSE on the way out."""
    from p2cfg.flash.push import with_config
    from p2cfg.fleet.model import check_blank
    from p2cfg.link import Link

    check_blank(robot.url)
    timeout = settings.timeout_for(robot)
    with Link(robot.url, baud_rates=settings.baud_rates_for(robot), timeout=timeout,
              clock=clock) as link:
        info = link.connect()
        try:
            # a late CONFIG goes into info too: identity_state compares its serial
            info, config = with_config(link, info, min(timeout, 2.0))
        except LinkTimeout as exc:
            raise LinkTimeout(f"{exc}; the robot answered the handshake but sends no CONFIG "
                              "packet") from exc
        yield link, info, config


def identity_state(robot: FleetRobot, info: Any) -> tuple[str, list[str]]:
    """OK, DIFFERENT or SIMULATOR for the robot that answered, and why."""
    from p2cfg.text import safe

    ident = info.identity
    problems = []
    if ident.name != robot.name:
        problems.append(f"the robot on this port is {safe(ident.name)!r}, not {safe(robot.name)!r}")
    if robot.robot_class is not None and ident.robot_class != robot.robot_class:
        problems.append(f"class {safe(ident.robot_class)!r}, expected {safe(robot.robot_class)!r}")
    if robot.subclass is not None and ident.subclass.lower() != robot.subclass.lower():
        problems.append(f"subclass {safe(ident.subclass)!r}, expected {safe(robot.subclass)!r}")
    if robot.serial is not None and info.serial != robot.serial:
        problems.append(f"serial {safe(str(info.serial))!r}, expected {safe(robot.serial)!r}")
    sim, why = info.simulator
    if problems:
        return DIFFERENT, problems
    if sim and not robot.simulator:
        return SIMULATOR, [f"a simulator answered where a robot was expected ({safe(why)}); "
                           "say 'simulator: true' in the fleet file if that is intended"]
    if robot.simulator and not sim:
        return DIFFERENT, ["a real controller answered where the fleet file says simulator: true"]
    return OK, []


#: what a robot's session can fail with: that robot's result, never the run's
ROBOT_FAILURES = (LinkError, PortURLError)


def _link_failed(res: RobotResult, exc: LinkError | PortURLError) -> None:
    """The robot's state when its session failed: interrupted, unreachable, or invalid (a port
    URL that names no port: the fleet file's own error, which p2cfg validate reports)."""
    res.state = (INTERRUPTED if isinstance(exc, Interrupted) else
                 INVALID if isinstance(exc, PortURLError) else UNREACHABLE)
    res.error = str(exc)
    res.hint = exc.hint


def _run(command: str, fleet: Fleet | str, robots: list[FleetRobot], make: Any, work: Any,
         settings: Settings) -> FleetResult[Any]:
    import time

    start = time.monotonic()
    outcomes, interrupted = run_all(robots, work, jobs=settings.jobs, progress=settings.progress)
    results = []
    for robot, out in zip(robots, outcomes, strict=True):
        res = out.result if out.result is not None else make(robot)
        res.seconds = out.seconds
        results.append(res)
    where = str(fleet.path) if isinstance(fleet, Fleet) else fleet
    return FleetResult(command, where, results, interrupted, time.monotonic() - start)


# ---------------------------------------------------------------- status


def _identify(settings: Settings, judge: Any) -> Any:
    """A job that connects, keeps the RobotInfo and judges it with ``judge(robot, info)``."""

    def work(robot: FleetRobot, clock: StopClock) -> RobotResult:
        res = RobotResult(robot)
        try:
            with session(robot, settings, clock) as (_link, info, _config):
                res.info = info
        except ROBOT_FAILURES as exc:
            _link_failed(res, exc)
            return res
        res.state, res.problems = judge(robot, res.info)
        return res

    return work


def status(fleet: FleetLike, settings: Settings | None = None) -> FleetResult[RobotResult]:
    """Identify every robot: is it there, and is it the one the fleet file names?"""
    settings = _settings(settings)
    fleet = as_fleet(fleet)
    return _run("status", fleet, fleet.robots, RobotResult, _identify(settings, identity_state),
                settings)
