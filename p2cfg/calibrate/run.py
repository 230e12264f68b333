"""``calibrate()``: connect to the robot, run the steps in order, summarise what they did."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from p2cfg.calibrate.images import check_image_robot, image_values, rop_vendor_step
from p2cfg.calibrate.measure import Measure, ask_person
from p2cfg.calibrate.report import Report, client_factors, factor_notes
from p2cfg.calibrate.session import Session
from p2cfg.calibrate.settings import Ask, Say, Settings, check_request
from p2cfg.errors import P2cfgError, SettingError


def calibrate(url: str, steps: list[str], settings: Settings, *, ask: Ask | None = None,
              measure: Measure | None = None, say: Say,
              baud_rates: list[int] | None = None, timeout: float = 5.0,
              trace: Callable[[str], None] | None = None,
              on_sip: Callable[[Any], None] | None = None,
              ready: Say | None = None, progress: Say | None = None,
              api: bool = False) -> Report:
    """Connect to the robot at ``url`` and run ``steps`` in order; the report.

    The measurements come from ``measure(request)`` (a number), or from a person:
    ``ask(prompt)`` returns the line typed ("" at end of input); one of the two.
    ``say(text)`` narrates (stderr in the CLI); ``ready(what)``, if given, is called
    before each drive and returns when it may start; ``progress(line)`` gets the
    distance and heading so far while driving ("" when a drive ends).  ``api``:
    refusals name the Python API's arguments (``distance=``) instead of the CLI's
    options (``--distance``).

    When a step fails after others finished, the exception (a P2cfgError, Ctrl-C or
    a callback's own) carries the report of the finished steps, whose values stay
    pushed and written, as ``partial_report`` (its message names them too).
    """
    from p2cfg.flash.push import connect_with_config
    from p2cfg.text import unset_or

    if (ask is None) == (measure is None):
        raise SettingError("calibrate takes one of ask= (a person) or measure= (a callable)")
    check_request(steps, settings, api=api)
    if measure is None and ask is not None:
        measure = ask_person(ask)
    assert measure is not None

    def connect() -> tuple[Any, Any, dict[str, Any]]:
        return connect_with_config(url, baud_rates=baud_rates, timeout=timeout, trace=trace)

    start_values = image_values(settings.image) if settings.image else {}
    link, info, live = connect()
    session = Session(link, info, live, settings, measure=measure, say=say, reconnect=connect,
                      on_sip=on_sip, ready=ready, progress=progress, api=api)
    try:
        if settings.image:  # review #9: before its values are pushed or anything moves
            check_image_robot(settings.image, info)
        session.check_robot(steps, start_values)
        report = Report(robot=info.as_dict(), image=settings.image)
        if start_values:
            differ = {k: v for k, v in start_values.items() if live.get(k) != v}
            report.image_start = [f"{k} {unset_or(live.get(k))} -> {v}" for k, v in differ.items()]
            session.push(differ, f"pushing the values of {settings.image}")
        try:
            for step in steps:
                report.steps.append(session.run_step(step))
        except BaseException as exc:
            if report.steps:
                _summarise(report, session)
                _attach_partial(exc, report)
            raise
        return _summarise(report, session)
    finally:
        session.link.close()


def _summarise(report: Report, session: Session) -> Report:
    """Fill in the summary of the steps that finished: new values, vendor step, factors."""
    from p2cfg.flash import cf_tool

    info = session.info
    sim, _ = info.simulator
    report.simulator = sim
    report.flash_values = {k: n for r in report.steps for k, (_, n) in r.values.items()}
    report.vendor_step = cf_tool(info.identity.subclass, info.firmware, simulator=sim)
    if report.flash_values and report.image:
        report.image_vendor_step = rop_vendor_step(report.image, info.port)
    report.client_factors = client_factors(info)
    report.factor_notes = factor_notes(report.client_factors, report.steps)
    return report


def _attach_partial(exc: BaseException, report: Report) -> None:
    """Give ``exc`` the report of the steps that finished before it (and name them)."""
    done = "; ".join(
        f"{r.step} ({', '.join(f'{k} {o} -> {n}' for k, (o, n) in r.values.items()) or 'no change'}"
        f"{', written to ' + report.image if r.image_diff and report.image else ''})"
        for r in report.steps)
    exc.partial_report = report  # type: ignore[attr-defined]
    if isinstance(exc, P2cfgError) and exc.args:
        exc.args = (f"{exc.args[0]}; finished before it, and kept: {done}",)
    elif hasattr(exc, "add_note"):  # Python 3.11+
        exc.add_note(f"p2cfg calibrate finished before it, and kept: {done}")
