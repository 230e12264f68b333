"""``p2cfg robot show|pull|push``: the controller's CONFIG (FLASH / working) values."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import click

from p2cfg.cli._context import AppContext, echo_json, get_app, handle_errors, outcome, output_option


@contextmanager
def robot_session(app: AppContext) -> Iterator[tuple[Any, Any, Any]]:
    """A connected link, its RobotInfo and the robot's CONFIG; CLOSE on the way out."""
    from p2cfg.errors import LinkTimeout
    from p2cfg.flash import read_config
    from p2cfg.link import Link

    with Link(app.port_url, baud_rates=app.baud_rates(), timeout=app.timeout,
              trace=app.trace_writer()) as link:
        info = link.connect()
        config = info.config
        if config is None:
            try:
                config = read_config(link, min(app.timeout, 2.0))
            except LinkTimeout as exc:
                raise LinkTimeout(
                    f"{exc}; the robot answered the handshake but sends no CONFIG packet",
                    hint="very old PSOS firmware has no CONFIG packet; p2cfg needs it to read "
                    "the robot's settings",
                ) from exc
        yield link, info, config


def _robot_line(info: Any) -> str:
    from p2cfg.text import safe

    ident = info.identity
    text = f"{safe(ident.name)} ({safe(ident.robot_class)} {safe(ident.subclass)})"
    if info.serial is not None:
        text += f", serial {safe(info.serial)}"
    if info.firmware is not None:
        text += f", firmware {safe(info.firmware)}"
    return text


def _val(value: Any) -> str:
    from p2cfg.text import safe

    if value is None:
        return "-"
    if isinstance(value, str):
        return repr(safe(value)) if value == "" or value != value.strip() else safe(value)
    return str(value)


@click.group()
def robot() -> None:
    """Show, pull and push the robot's FLASH and working values.

    The controller reports its FLASH parameters -- or the working values a
    client changed in this session -- in its CONFIG packet.  p2cfg reads them,
    saves them as a FLASH image (YAML) and sets working values with the
    documented client commands.  Working values last until the controller is
    reset (whether they survive a disconnect is not documented); FLASH itself
    is written only by the vendor's configuration tool (ARCOScf for ARCOS,
    uARCScf for uARCS; AROScf or p2oscf for older firmware).  p2cfg prints
    the values to enter there.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot show
      p2cfg --port /dev/ttyUSB0 robot pull            # writes <name>.flash.yaml
      p2cfg --port /dev/ttyUSB0 robot push Rover.flash.yaml --dry-run
      p2cfg --port 'sim://p3dx-sh?name=Rover' robot show --diff params/Rover.yaml
    """


# ---------------------------------------------------------------- show


@robot.command()
@click.option("--diff", "diff_file", metavar="FILE", type=click.Path(dir_okay=False),
              help="Compare the live values with a FLASH image or a params file "
              "(the movement values ARIA would send at connect).")
@output_option
@handle_errors
def show(diff_file: str | None, output: str) -> None:
    """Print the robot's CONFIG values, grouped as ARIA and the vendor tools show them.

    Groups: identity and versions, intrinsic (top) limits, current limits,
    PID gains, calibration, accessories, settings.  Fields the robot did not
    send (older firmware and simulators send shorter CONFIG packets) are
    listed as absent.

    With --diff FILE, print only what differs between the robot and FILE: a
    FLASH image, or a params file (robot-type / robot-name YAML), whose
    "Movement control parameters" ARIA sends at connect when |value| > 1.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot show
      p2cfg --port /dev/ttyUSB0 robot show -o json
      p2cfg --port /dev/ttyUSB0 robot show --diff Rover.flash.yaml

    Exit codes: 0 shown, 1 unreadable FILE, 3 no robot answered.
    """
    from p2cfg.flash import differences, field_specs, groups, read_wanted
    from p2cfg.text import safe

    app = get_app()
    wanted = read_wanted(diff_file) if diff_file else None
    with robot_session(app) as (_link, info, config):
        pass
    values = dict(config.values)
    specs = field_specs()
    if wanted is not None:
        diffs = differences(values, wanted.values)
        if output == "json":
            echo_json({"robot": info.as_dict(), "file": wanted.path, "kind": wanted.kind,
                       "differences": [d.as_dict() for d in diffs], "notes": wanted.notes})
            return
        click.echo(f"robot: {_robot_line(info)}")
        click.echo(f"file:  {safe(wanted.path)} ({wanted.kind}, {len(wanted.values)} values)")
        for note in wanted.notes:
            click.echo(f"note: {safe(note)}")
        if not diffs:
            click.echo("no differences: the robot has every value the file asks for")
            return
        click.echo(f"  {'field':<24} {'robot':<12} {'file':<12} {'unit':<9} how to set")
        for d in diffs:
            spec = specs[d.name]
            how = (f"push ({spec.command_name} {spec.command})" if spec.settable
                   else "read-only" if spec.read_only else "FLASH only (vendor cf tool)")
            live = "(absent)" if d.absent else _val(d.live)
            click.echo(f"  {d.name:<24} {live:<12} {_val(d.wanted):<12} {d.unit or '':<9} {how}")
        settable = sum(1 for d in diffs if d.settable and not d.absent)
        click.echo(f"{len(diffs)} difference{'s' if len(diffs) != 1 else ''}; {settable} can be set "
                   f"as working values with 'p2cfg robot push {safe(wanted.path)}'")
        return
    if output == "json":
        grouped = []
        for gid, title in groups():
            fields = [
                {"name": n, "value": values[n], "unit": s.unit, "settable": s.settable,
                 "command": s.command if s.settable else None}
                for n, s in specs.items() if s.group == gid and n in values
            ]
            grouped.append({"id": gid, "title": title, "fields": fields})
        echo_json({"robot": info.as_dict(), "config": values, "groups": grouped,
                   "absent": list(config.absent), "warnings": list(config.warnings)})
        return
    sim, why = info.simulator
    click.echo(f"robot:     {_robot_line(info)}")
    click.echo(f"port:      {safe(info.port)}" + (f" at {info.baud} baud" if info.baud else ""))
    click.echo(f"simulator: {'yes (' + why + ')' if sim else 'no'}")
    for gid, title in groups():
        names = [n for n, s in specs.items() if s.group == gid and n in values]
        if not names:
            continue
        click.echo("")
        click.echo(title)
        for n in names:
            s = specs[n]
            mark = f"push: {s.command_name} {s.command}" if s.settable else ""
            click.echo(f"  {n:<25} {_val(values[n]):<12} {s.unit or '':<9} {mark}".rstrip())
    if config.absent:
        click.echo("")
        click.echo(f"absent ({len(config.absent)}, not sent by this firmware): " + ", ".join(config.absent))
    for warning in config.warnings:
        app.info(f"note: {safe(warning)}")


# ---------------------------------------------------------------- pull


@robot.command()
@click.argument("file", required=False, metavar="[FILE]")
@click.option("--force", is_flag=True, help="Replace FILE if it exists, even a read-only one.")
@output_option
@handle_errors
def pull(file: str | None, force: bool, output: str) -> None:
    """Read the robot's CONFIG and identity into a FLASH image (YAML).

    FILE defaults to <name>.flash.yaml in the current directory, the name
    taken from the robot and made safe for a file name.  An existing file is
    not replaced without --force; '-' writes the image to stdout.  Fields the
    robot did not send are left out and listed under source.absent.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot pull
      p2cfg --port /dev/ttyUSB0 robot pull rover-2024.flash.yaml --force
      p2cfg --port socket://127.0.0.1:8101 robot pull - > amrisim.flash.yaml

    Exit codes: 0 written, 1 file exists or the values do not validate
    (the file is written anyway), 3 no robot answered.
    """
    import datetime
    import os

    from p2cfg import __version__
    from p2cfg.errors import ParamFileError
    from p2cfg.flash import _parse_text, default_image_name, image_problems, pull_text, write_new
    from p2cfg.text import safe

    app = get_app()
    if file == "-" and output == "json":
        raise click.UsageError("FILE '-' and -o json both write to stdout; give a FILE name "
                               "or leave out -o json")
    if file not in (None, "-") and os.path.lexists(file) and not force:
        raise ParamFileError("already exists; not overwriting it", path=file,
                             hint="give --force to replace it, or another file name")
    with robot_session(app) as (_link, info, config):
        pass
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    text, image = pull_text(info, config, date=date, tool=f"p2cfg {__version__} robot pull")
    problems = image_problems(_parse_text(text))
    target = file or default_image_name(info.identity.name)
    if target == "-":
        sys.stdout.write(text)
        sys.stdout.flush()
    else:
        write_new(target, text, force=force)
    if output == "json":
        echo_json({"file": target, "robot": info.as_dict(), "fields": len(image.values),
                   "absent": image.absent, "problems": problems,
                   **outcome(not problems, "invalid",
                             f"the robot's values do not validate ({len(problems)} problems); "
                             "the file is written anyway")})
    elif target != "-":
        click.echo(f"wrote {safe(target)}: {len(image.values)} CONFIG fields from {_robot_line(info)}")
        if image.absent:
            click.echo(f"absent ({len(image.absent)}, not sent by this firmware): " + ", ".join(image.absent))
    for problem in problems:
        click.echo(f"p2cfg: warning: the robot's values do not validate: {safe(problem)}", err=True)
    if problems:
        sys.exit(1)


# ---------------------------------------------------------------- push


def _push_line(step: Any) -> str:
    from p2cfg.flash import STATUS_NOT_SETTABLE, STATUS_REFUSED

    change = f"{_val(step.old)} -> {_val(step.wanted)}"
    text = f"  {step.name:<24} {change:<22} {step.status}"
    if step.command is not None:
        text += f" ({step.command_name} {step.command} {step.arg})"
    if step.status == STATUS_REFUSED:
        text += f": read back {_val(step.readback)}"
    elif step.status == STATUS_NOT_SETTABLE:
        text += f" ({step.note})" if step.note and len(step.note) < 60 else " (FLASH only; see the schema)"
    elif step.note and step.status not in ("changed", "would-send"):
        text += f" ({step.note})"
    return text


@robot.command()
@click.argument("file", metavar="FILE", type=click.Path(dir_okay=False))
@click.option("--dry-run", is_flag=True,
              help="Connect and show the commands a push would send (name, number, argument, "
              "frame), without sending them.")
@click.option("--force", is_flag=True,
              help="Push even if the image is from a robot of another subclass.")
@output_option
@handle_errors
def push(file: str, dry_run: bool, force: bool, output: str) -> None:
    """Set the robot's working values to those in FILE, then verify them.

    FILE is a FLASH image, or a params file (robot-type / robot-name YAML):
    then its "Movement control parameters" are pushed as ARIA applies them at
    connect (values with |value| <= 1 mean "use FLASH" and are left out).

    Only fields that differ are sent, with the documented change-working-value
    commands (SETV, SETRV, SETA/SETRA with + for accel and - for decel, the
    PID gains 82-87, REVCOUNT 88, DRIFTFACTOR 89, TICKSMM 93, ...).  Every value
    is checked against the schema and the robot's own Top limits BEFORE
    anything is sent: one out-of-range value refuses the whole push.  CONFIG
    is then read back and every field reported as changed, unchanged, refused
    (read back differs) or not-settable (no client command: FLASH only).

    Working values last until the controller is reset; whether they survive a
    disconnect is not documented (p2cfg's simulator restores FLASH on CLOSE
    unless run with --keep-working-values).  FLASH is written
    only by the vendor's cf tool; the values to enter there are printed.
    FILE is never modified.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot push Rover.flash.yaml --dry-run
      p2cfg --port /dev/ttyUSB0 robot push Rover.flash.yaml -o json
      p2cfg --port /dev/ttyUSB0 robot push params/Rover.yaml

    Exit codes: 0 every value verified, 1 refused before sending, not
    verified, not settable or link lost mid-push, 3 no robot answered.
    """
    import textwrap

    from p2cfg.errors import LinkError, RefusedCommand
    from p2cfg.flash import (
        STATUS_ORDER,
        WORKING_NOTE,
        PushReport,
        cf_tool,
        plan_push,
        read_wanted,
        run_push,
    )
    from p2cfg.text import safe

    app = get_app()
    wanted = read_wanted(file)
    report: PushReport | None = None
    session = robot_session(app)
    link, info, config = session.__enter__()
    try:
        live = dict(config.values)
        img_sub = wanted.values.get("SubType")
        if (wanted.kind == "flash-image" and img_sub is not None and "SubType" in live
                and str(img_sub).lower() != str(live["SubType"]).lower() and not force):
            raise RefusedCommand(
                f"the image is for a {safe(str(img_sub))!r} robot, this one is "
                f"{safe(str(live['SubType']))!r}; nothing was sent",
                hint="give --force to push it anyway",
            )
        plan = plan_push(wanted.values, live)
        try:
            report = run_push(link, plan, readback_timeout=min(app.timeout, 2.0), dry_run=dry_run)
        except LinkError as exc:  # pragma: no cover - run_push reports link errors itself
            report = PushReport(plan.steps, error=str(exc))
    finally:
        try:
            session.__exit__(None, None, None)
        except LinkError:
            pass
    sim, _why = info.simulator
    tool = cf_tool(info.identity.subclass, info.firmware, simulator=sim)
    cf = report.cf_values()
    bad = [s.name for s in report.steps if s.status not in ("changed", "unchanged", "would-send")]
    why = report.error or f"not verified: {', '.join(bad)}"
    if output == "json":
        echo_json({
            "robot": info.as_dict(), "file": wanted.path, "kind": wanted.kind, "dry_run": dry_run,
            **outcome(report.ok, "link-lost" if report.error else "not-verified",
                      f"push incomplete; {why}"),
            "fields": [s.as_dict() for s in report.steps],
            "sent": report.sent, "counts": report.counts(), "notes": wanted.notes,
            "warnings": report.warnings, "working_values_note": WORKING_NOTE,
            "flash_tool": tool,
            "flash_values": {s.name: s.wanted for s in cf},
        })
    else:
        click.echo(f"robot: {_robot_line(info)}")
        click.echo(f"file:  {safe(wanted.path)} ({wanted.kind}, {len(wanted.values)} values)")
        for note in wanted.notes:
            click.echo(f"note: {safe(note)}")
        for warning in report.warnings:
            click.echo(f"warning: {safe(warning)}")
        if dry_run:
            sends = [s for s in report.steps if s.command is not None]
            click.echo("dry run: nothing sent." + (" Would send:" if sends else " Nothing to send."))
            for s in sends:
                cmd = f"{s.command_name} ({s.command})"
                click.echo(f"  {s.name:<24} {cmd:<17} arg {s.arg:<7} frame {s.frame.hex(' ').upper()}")
        shown = [s for s in report.steps if s.status not in ("unchanged", "would-send")]
        if app.verbosity >= 1:
            shown = list(report.steps)
        for s in shown:
            click.echo(_push_line(s))
        counts = report.counts()
        click.echo(", ".join(f"{counts[k]} {k}" for k in STATUS_ORDER if k in counts) + ".")
        if report.error:
            sent = ", ".join(report.sent) or "nothing"
            click.echo(f"link lost: sent {sent}; none of the sent values could be verified.")
        if not dry_run and report.sent:
            click.echo(textwrap.fill(WORKING_NOTE, width=100))
        if cf and not dry_run:
            if sim:
                click.echo(textwrap.fill(
                    "This is a simulator: to make these its FLASH values, boot it from an image "
                    "that holds them (sim://MODEL?flash=FILE). The values:", width=100))
            else:
                click.echo(f"To keep these values after a reset, enter them in FLASH with {tool}:")
            for s in cf:
                click.echo(f"  {s.name:<24} {_val(s.wanted)}")
    if not report.ok:
        click.echo(f"p2cfg: error: push incomplete; {safe(why)}", err=True)
        sys.exit(1)
