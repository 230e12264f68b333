"""``fleet pull``: back up every robot's CONFIG values to its image, never a partial one or
a wrong robot's, keeping what only the old image knew."""

from __future__ import annotations

from typing import Any

from p2cfg.errors import P2cfgError
from p2cfg.fleet.connect import ROBOT_FAILURES, _link_failed, _run, identity_state, session
from p2cfg.fleet.model import FleetLike, FleetRobot, as_fleet
from p2cfg.fleet.results import (
    INVALID,
    OK,
    PARTIAL,
    READ_ONLY,
    REFUSED,
    UNCHANGED,
    UPDATED,
    WRITTEN,
    FleetResult,
    PullResult,
    Settings,
    _settings,
)
from p2cfg.fleet.run import StopClock


def _keep_or_replace(res: PullResult, old: Any, image: Any, *, force: bool) -> bool:
    """Whether the pulled image replaces ``old`` (the image there; sets ``res.state`` if not)."""
    lost = [n for n in old.values if n not in image.values]
    if lost and not force:
        res.state = PARTIAL
        res.problems.append(
            f"the robot sent no {', '.join(lost[:5])}{' ...' if len(lost) > 5 else ''} "
            f"({len(lost)} fields the image has); the image was kept (--force replaces it)")
        return False
    if old.values == image.values and old.identity == image.identity:
        res.state = UNCHANGED
        return False
    return True


def _store_pull(res: PullResult, text: str, image: Any, *, force: bool) -> None:
    """Write a pulled image over the one there, keeping what it holds beyond the robot's values
    (:mod:`p2cfg.flash.merge`), unless it would lose fields or change nothing; an image that
    does not read is refused and left as it is."""
    from p2cfg.flash.merge import existing_image, image_onto

    def transform(old_text: str | None) -> str:
        if old_text is None:
            return text
        old = existing_image(old_text, res.image)
        if not _keep_or_replace(res, old, image, force=force):
            return old_text
        merged, notes = image_onto(image, old, old_text, force=force)
        res.problems += notes
        again = existing_image(merged, res.image)
        if again.values == old.values and again.identity == old.identity:
            res.state = UNCHANGED  # what it keeps (GyroCW 940 over the robot's 0) is there already
            return old_text
        return merged

    _update(res, transform, force=force)


def _store_rop_pull(res: PullResult, config: dict[str, Any], *, force: bool) -> None:
    """Write a pulled ``.rop``: the robot's values spliced onto the file there, which keeps
    everything else (:mod:`p2cfg.flash.merge`); a file that does not read is left as it is."""
    from p2cfg.flash.convert import rop_from_config
    from p2cfg.flash.merge import existing_rop, rop_notes

    def transform(old_text: str | None) -> str:
        base = existing_rop(old_text, res.image) if old_text is not None else None
        made = rop_from_config(config, base=base)
        res.fields = len(made.sources)
        res.problems += rop_notes(made, kept_from="the file there")
        if made.text == old_text:
            res.state = UNCHANGED
        return made.text

    _update(res, transform, force=force)


def _update(res: PullResult, transform: Any, *, force: bool) -> None:
    """Run ``transform`` on the image's latest content under its lock, write what it returns.

    (:func:`p2cfg.fileio.update_text`: two pulls at once cannot undo each other.)
    """
    from p2cfg.errors import ParamFileError
    from p2cfg.fileio import WriteRefused, update_text
    from p2cfg.flash.rop import is_rop
    from p2cfg.kinds import FLASH, ROP
    from p2cfg.text import safe
    from p2cfg.writeguard import robot_identity

    path = res.robot.image
    existed: list[bool] = []
    kind = ROP if is_rop(path) else FLASH

    def seen(old_text: str | None) -> str:
        existed.append(old_text is not None)
        result: str = transform(old_text)
        return result

    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        identity = robot_identity(res.info) if res.info is not None else None
        # --force: fewer fields, read-only, foreign comments; never another robot's image
        update_text(path, seen, kind=kind, identity=identity, force=force, force_robot=False)
    except OSError as exc:
        res.state, res.error = INVALID, safe(str(ParamFileError(
            f"cannot create the directory: {exc.strerror or exc}", path=str(path.parent))))
        return
    except WriteRefused as exc:  # what is there is not this robot's image, or read-only
        res.state = {"read-only": READ_ONLY, "unreadable": INVALID}.get(exc.reason, REFUSED)
        res.error, res.hint = safe(str(exc)), exc.hint
        return
    except P2cfgError as exc:
        res.state, res.error, res.hint = INVALID, safe(str(exc)), exc.hint
        return
    if res.state not in (PARTIAL, UNCHANGED):
        res.state = UPDATED if existed and existed[0] else WRITTEN


def pull(fleet: FleetLike, settings: Settings | None = None, *, force: bool = False,
         date: str = "", tool: str = "p2cfg fleet pull") -> FleetResult[PullResult]:
    """Back up every robot's CONFIG values to its image; never a partial or a wrong robot's."""
    from p2cfg import argcheck
    from p2cfg.flash import pull_text
    from p2cfg.flash.rop import is_rop
    from p2cfg.kinds import check_doc
    from p2cfg.writeguard import distinct_targets
    from p2cfg.yamlio import load_yaml

    settings = _settings(settings)
    argcheck.flag(force, "force")
    argcheck.text(date, "date")
    argcheck.text(tool, "tool")
    fleet = as_fleet(fleet)
    distinct_targets((f"{r.name}'s image", r.image) for r in fleet.robots)  # before any write

    def work(robot: FleetRobot, clock: StopClock) -> PullResult:
        res = PullResult(robot, image=str(robot.image))
        try:
            with session(robot, settings, clock) as (_link, info, config):
                res.info = info
        except ROBOT_FAILURES as exc:
            _link_failed(res, exc)
            return res
        res.state, res.problems = identity_state(robot, info)
        if res.state != OK:
            res.problems.append("not written: the image is for another robot")
            return res
        if is_rop(robot.image):
            _store_rop_pull(res, dict(config.values), force=force)
            return res
        text, image = pull_text(info, config, date=date, tool=tool)
        res.fields, res.absent = len(image.values), image.absent
        bad = [p for p in check_doc(load_yaml(text, str(robot.image))) if p.severity == "error"]
        if bad:
            res.state = INVALID
            res.problems = [f"the robot's values do not validate ({bad[0].dotted}: {bad[0].message}); "
                            "not written"]
            return res
        _store_pull(res, text, image, force=force)
        return res

    return _run("pull", fleet, fleet.robots, PullResult, work, settings)
