"""``fleet push``: push each robot's image as working values, verified per robot."""

from __future__ import annotations

from typing import Any

from p2cfg.errors import P2cfgError
from p2cfg.fleet.connect import ROBOT_FAILURES, _link_failed, _run, identity_state, session
from p2cfg.fleet.images import load_image
from p2cfg.fleet.model import FleetLike, FleetRobot, as_fleet
from p2cfg.fleet.results import (
    INTERRUPTED,
    INVALID,
    LOST,
    OK,
    REFUSED,
    UNCHANGED,
    VERIFIED,
    WOULD_SEND,
    FleetResult,
    PushResult,
    Settings,
    _settings,
)
from p2cfg.fleet.run import StopClock


def push(fleet: FleetLike, settings: Settings | None = None, *, only: tuple[str, ...] | list[str] | str = (),
         dry_run: bool = False, force: bool = False) -> FleetResult[PushResult]:
    """Push each robot's image as working values, verified per robot (see ``robot push``)."""
    from p2cfg import argcheck

    settings = _settings(settings)
    names = argcheck.names(only, "only")
    argcheck.flag(dry_run, "dry_run")
    argcheck.flag(force, "force")
    fleet = as_fleet(fleet)
    robots = fleet.select(names)

    def work(robot: FleetRobot, clock: StopClock) -> PushResult:
        from p2cfg.flash import IMAGE_KIND, Wanted

        res = PushResult(robot, image=str(robot.image))
        image, _doc, problems = load_image(robot.image)
        if image is None:
            first = next(p for p in problems if p.severity == "error")
            where = f"{first.path}:{first.line}:{first.column}: " + (f"{first.key}: " if first.key else "")
            res.state, res.error = INVALID, where + first.message + "; nothing was sent"
            return res
        wanted = Wanted(str(robot.image), IMAGE_KIND, dict(image.values), image=image)
        try:
            with session(robot, settings, clock) as (link, info, config):
                res.info = info
                _push_session(res, link, dict(config.values), wanted, settings, dry_run, force)
        except ROBOT_FAILURES as exc:
            _link_failed(res, exc)
        if clock.stop.is_set() and res.state not in (VERIFIED, UNCHANGED, WOULD_SEND):
            res.state = INTERRUPTED
        return res

    return _run("push", fleet, robots, PushResult, work, settings)


def _push_session(res: PushResult, link: Any, live: dict[str, Any], wanted: Any,
                  settings: Settings, dry_run: bool, force: bool) -> None:
    from p2cfg.flash import plan_push, run_push
    from p2cfg.text import safe

    state, problems = identity_state(res.robot, res.info)
    if state != OK:
        res.state, res.problems = REFUSED, problems + ["nothing was sent"]
        return
    img_sub, live_sub = wanted.values.get("SubType"), live.get("SubType")
    if (img_sub is not None and live_sub is not None and not force
            and str(img_sub).lower() != str(live_sub).lower()):
        res.state = REFUSED
        res.problems = [f"the image is for a {safe(str(img_sub))!r} robot, this one is "
                        f"{safe(str(live_sub))!r}; nothing was sent (--force pushes it anyway)"]
        return
    try:
        plan = plan_push(wanted.values, live)
    except P2cfgError as exc:
        res.state, res.error, res.hint = REFUSED, str(exc), exc.hint
        return
    timeout = settings.timeout_for(res.robot)
    res.report = report = run_push(link, plan, readback_timeout=min(timeout, 2.0), dry_run=dry_run)
    if report.error:
        res.state, res.error = LOST, report.error
    elif not report.ok:
        res.state, why = report.verdict()
        res.problems.append(why)
    elif dry_run:
        res.state = WOULD_SEND if plan.to_send else UNCHANGED
    else:
        res.state = VERIFIED if report.sent else UNCHANGED
