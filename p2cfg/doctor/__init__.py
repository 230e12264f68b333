"""``p2cfg doctor``: is this robot healthy, and does its configuration match its hardware?

Answered from the robot's own data without moving it: the CONFIG packet, the
SIPs watched for a few seconds, one IOpac, the link's statistics, the
robot's parameter files (found as ARIA would) and, with ``image``, its FLASH
image.  Each check (:data:`CHECKS`) says ``ok``, ``warn``, ``fail`` or ``not
reported`` (a field the firmware does not send is never ``ok``) with its
evidence and a hint.

* :func:`run` connects to a port URL, collects, diagnoses and closes;
* :func:`examine` does the same on a link already connected (``Robot.doctor()``,
  ``fleet doctor``);
* :func:`diagnose` is the pure core: an :class:`Observation` in, checks out.

Layers: this package uses :mod:`p2cfg.link`, :mod:`p2cfg.protocol`,
:mod:`p2cfg.params` and :mod:`p2cfg.flash`; the CLI and :mod:`p2cfg.api`
import it, never the reverse.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from p2cfg.doctor.checks import diagnose
from p2cfg.doctor.model import (
    CHECKS,
    FAIL,
    MOTION_CHECKS,
    NOT_REPORTED,
    OK,
    WARN,
    Check,
    Evidence,
    IoSample,
    LinkStats,
    Observation,
    Report,
    SipSample,
)

__all__ = [
    "CHECKS", "FAIL", "MOTION_CHECKS", "NOT_REPORTED", "OK", "WARN", "Check", "Evidence",
    "IoSample", "LinkStats", "Observation", "Report", "SipSample", "diagnose", "examine",
    "observe", "run",
]

Say = Callable[[str], None]


def _check_seconds(seconds: object) -> float | None:
    import math

    from p2cfg.errors import ArgumentError

    if seconds is None:
        return None
    if (isinstance(seconds, bool) or not isinstance(seconds, (int, float))
            or not math.isfinite(seconds) or not 0.1 <= seconds <= 600):
        raise ArgumentError(f"seconds={seconds!r}: give 0.1..600 seconds (or None for the default)")
    return float(seconds)


def observe(link: Any, info: Any, *, seconds: float | None = None,
            image: dict[str, Any] | None = None, image_path: str | None = None,
            params_dir: str | None = None, stale: bool | str = False) -> Observation:
    """Collect an Observation on a connected link (nothing moves)."""
    from p2cfg.doctor import collect
    from p2cfg.errors import LinkTimeout
    from p2cfg.flash.push import with_config

    values: dict[str, Any] | None
    try:
        info, config = with_config(link, info, min(link.timeout, 2.0))
        values = dict(config.values)
    except LinkTimeout:  # old PSOS firmware has no CONFIG packet: its checks say not reported
        values = None
    start = link.clock()  # the SIPs since the handshake (or a late CONFIG) wait in the port
    ident = info.identity
    obs = Observation(name=ident.name, robot_class=ident.robot_class, subclass=ident.subclass,
                      port=info.port, config=values, image=image, image_path=image_path)
    watch = seconds if seconds is not None else collect.default_seconds(obs.config, None)
    with collect.in_background(collect.params_for, obs, params_dir):  # YAML parsing meanwhile
        collect.watch(link, watch, obs, start=start)
    obs.link = collect.link_stats(link, info, obs, stale)
    return obs


def report_for(obs: Observation, *, motion: bool = False, notes: list[str] | None = None) -> Report:
    robot = {"name": obs.name, "class": obs.robot_class, "subclass": obs.subclass,
             "port": obs.port, "image": obs.image_path, "params_files": list(obs.params_files)}
    return Report(robot=robot, checks=diagnose(obs, motion=motion), seconds=obs.seconds,
                  sips=len(obs.sips), motion=motion, notes=list(notes or []))


def examine(link: Any, info: Any, *, seconds: float | None = None, image: str | None = None,
            params_dir: str | None = None, stale: bool | str = False) -> Report:
    """The doctor's report for a robot on a connected ``link`` (``info``: its RobotInfo)."""
    values = _image(image)
    obs = observe(link, info, seconds=_check_seconds(seconds), image=values, image_path=image,
                  params_dir=params_dir, stale=stale)
    notes = ["stale session: sent CLOSE, waited, connected again"] if stale else []
    return report_for(obs, notes=notes)


def _image(path: str | None) -> dict[str, Any] | None:
    if path is None:
        return None
    from p2cfg.doctor.collect import read_image_values

    return read_image_values(str(path))


def run(url: str, *, seconds: float | None = None, image: str | None = None,
        params_dir: str | None = None, allow_motion: bool = False,
        baud_rates: list[int] | None = None, timeout: float = 5.0,
        trace: Callable[[str], None] | None = None, log: Say | None = None,
        say: Say | None = None) -> Report:
    """Connect to ``url``, watch the robot for ``seconds`` (default: every sonar disc twice),
    diagnose, close.  Nothing moves unless ``allow_motion`` is True (then :mod:`p2cfg.doctor.motion`
    says what will move before it moves).  Raises a :class:`~p2cfg.errors.LinkError` when
    the robot cannot be reached (the CLI's exit 3); a bad ``image`` raises before connecting."""
    from p2cfg import argcheck
    from p2cfg.doctor.collect import open_link

    url = argcheck.url(url)
    timeout = argcheck.timeout(timeout)
    baud_rates = argcheck.baud_rates(baud_rates, "baud_rates")
    argcheck.flag(allow_motion, "allow_motion")
    watch = _check_seconds(seconds)
    image = argcheck.optional_path(image, "image")
    params_dir = argcheck.optional_path(params_dir, "params_dir")
    values = _image(image)
    link, info, stale = open_link(url, baud_rates=baud_rates, timeout=timeout, trace=trace,
                                  log=log, say=say)
    with link:
        obs = observe(link, info, seconds=watch, image=values, image_path=image,
                      params_dir=params_dir, stale=stale)
        if allow_motion:
            from p2cfg.doctor.motion import drive_checks
            from p2cfg.flash.push import connect_with_config

            drive_checks(link, obs, say=say,
                         reconnect=lambda: connect_with_config(url, baud_rates=baud_rates,
                                                               timeout=timeout, trace=trace, log=log))
    notes = [f"stale session: the first handshake failed ({stale}); sent CLOSE, waited, "
             "connected again"] if stale else []
    return report_for(obs, motion=allow_motion, notes=notes)
