"""``p2cfg robot show|pull|push``: the controller's CONFIG (FLASH / working) values."""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import click

from p2cfg.cli._context import (
    AppContext,
    echo_json,
    get_app,
    handle_errors,
    outcome,
    output_option,
    usage_errors,
)


@contextmanager
def robot_session(app: AppContext) -> Iterator[tuple[Any, Any, Any]]:
    """A connected link, its RobotInfo and the robot's CONFIG; CLOSE on the way out."""
    from p2cfg.errors import LinkTimeout
    from p2cfg.flash.push import with_config
    from p2cfg.link import Link

    with Link(app.port_url, **app.link_options()) as link:
        info = link.connect()
        try:
            info, config = with_config(link, info, min(app.timeout, 2.0))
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
    """Show, pull, push and convert the robot's FLASH and working values.

    The controller reports its FLASH parameters -- or the working values a
    client changed in this session -- in its CONFIG packet.  p2cfg reads them,
    saves them as a FLASH image (YAML) and sets working values with the
    documented client commands.  Working values last until the controller is
    reset (whether they survive a disconnect is not documented); FLASH itself
    is written only by the vendor's configuration tool (ARCOScf for ARCOS,
    uARCScf for uARCS; AROScf for AROS; no public source confirms the name
    of the P2OS-era tool).  p2cfg prints
    the values to enter there.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot show
      p2cfg --port /dev/ttyUSB0 robot pull            # writes <name>.flash.yaml
      p2cfg --port /dev/ttyUSB0 robot pull rover.rop --base factory.rop
      p2cfg robot convert rover.rop rover.flash.yaml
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
    FLASH image, a vendor .rop file (the keys CONFIG carries; the others are
    listed as FLASH only), or a params file (robot-type / robot-name YAML),
    whose "Movement control parameters" ARIA sends at connect when |value| > 1.
    After applying a .rop with the vendor tool, 0 differences is the proof
    that it took.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot show
      p2cfg --port /dev/ttyUSB0 robot show -o json
      p2cfg --port /dev/ttyUSB0 robot show --diff Rover.flash.yaml
      p2cfg --port /dev/ttyUSB0 robot show --diff rover.rop

    Exit codes: 0 shown, 1 unreadable FILE, 3 no robot answered.
    """
    from p2cfg.flash import read_wanted

    app = get_app()
    wanted = read_wanted(diff_file) if diff_file else None
    with robot_session(app) as (_link, info, config):
        pass
    if wanted is not None:
        _show_differences(info, config, wanted, output)
    elif output == "json":
        _show_config_json(info, config)
    else:
        _show_config_text(app, info, config)


def _how_to_set(spec: Any, kind: str) -> str:
    """How a field that differs from the file can be set: push, the vendor tool, or not at all."""
    if spec.settable:
        return f"push ({spec.command_name} {spec.command})"
    if kind == "rop":
        return "FLASH only: apply the file with the vendor tool"
    return "read-only" if spec.read_only else "FLASH only (vendor cf tool)"


def _show_differences(info: Any, config: Any, wanted: Any, output: str) -> None:
    """``robot show --diff``: what differs between the robot and the file, as text or JSON."""
    from p2cfg.flash import differences, field_specs
    from p2cfg.text import safe

    diffs = differences(dict(config.values), wanted.values)
    warnings = [f"{wanted.path} is for a {d.wanted}, this robot is a {d.live}: its values may not "
                "suit this robot (robot push refuses it without --force)"
                for d in diffs if d.name == "SubType" and not d.absent]
    for warning in warnings:
        get_app().info(f"warning: {safe(warning)}")
    if output == "json":
        echo_json({"robot": info.as_dict(), "file": wanted.path, "kind": wanted.kind,
                   "differences": [d.as_dict() for d in diffs], "notes": wanted.notes,
                   "flash_only": wanted.flash_only, "warnings": warnings})
        return
    click.echo(f"robot: {_robot_line(info)}")
    _file_lines(wanted)
    if not diffs:
        click.echo("no differences: the robot has every value the file asks for")
        return
    specs = field_specs()
    click.echo(f"  {'field':<24} {'robot':<12} {'file':<12} {'unit':<9} how to set")
    for d in diffs:
        how = _how_to_set(specs[d.name], wanted.kind)
        live = "(absent)" if d.absent else _val(d.live)
        click.echo(f"  {d.name:<24} {live:<12} {_val(d.wanted):<12} {d.unit or '':<9} {how}")
    settable = sum(1 for d in diffs if d.settable and not d.absent)
    click.echo(f"{len(diffs)} difference{'s' if len(diffs) != 1 else ''}; {settable} can be set "
               f"as working values with 'p2cfg robot push {safe(wanted.path)}'")


def _show_config_json(info: Any, config: Any) -> None:
    """``robot show -o json``: every CONFIG value, flat and by group."""
    from p2cfg.flash import field_specs, grouped_names

    values = dict(config.values)
    specs = field_specs()
    grouped = []
    for gid, title, names in grouped_names(values):
        fields = [
            {"name": n, "value": values[n], "unit": specs[n].unit, "settable": specs[n].settable,
             "command": specs[n].command if specs[n].settable else None}
            for n in names
        ]
        grouped.append({"id": gid, "title": title, "fields": fields})
    echo_json({"robot": info.as_dict(), "config": values, "groups": grouped,
               "absent": list(config.absent), "warnings": list(config.warnings)})


def _show_config_text(app: AppContext, info: Any, config: Any) -> None:
    """``robot show``: the robot, then its CONFIG values group by group, absent fields, notes."""
    from p2cfg.flash import field_specs, grouped_names
    from p2cfg.text import safe

    values = dict(config.values)
    specs = field_specs()
    sim, why = info.simulator
    click.echo(f"robot:     {_robot_line(info)}")
    click.echo(f"port:      {safe(info.port)}" + (f" at {info.baud} baud" if info.baud else ""))
    click.echo(f"simulator: {'yes (' + why + ')' if sim else 'no'}")
    for _gid, title, names in grouped_names(values):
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
@click.option("--base", "base", default=None, metavar="BASE.rop", type=click.Path(dir_okay=False),
              help="With FILE.rop: take the keys CONFIG does not carry from this .rop (a backup "
              "saved with ARCOScf -s).")
@click.option("--force", is_flag=True, help="Replace FILE if it exists, even a read-only one or "
              "another robot's; take a BASE.rop of another robot.")
@output_option
@handle_errors
def pull(file: str | None, base: str | None, force: bool, output: str) -> None:
    """Read the robot's CONFIG and identity into a FLASH image (YAML) or a .rop file.

    FILE defaults to <name>.flash.yaml in the current directory, the name
    taken from the robot and made safe for a file name.  An existing file is
    not replaced without --force; with it, this robot's file there keeps what
    the new one would drop (a .rop's other keys and comments; an image's rop:
    section and comment), and the report says so.  '-' writes the image to
    stdout.  Fields the robot did not send are left out and listed under
    source.absent.

    FILE.rop writes the vendor tool's file (ARCOScf's layout).  CONFIG carries
    only some of its keys: with --base, the others are kept from BASE.rop
    (its comments and line ends too; so is BASE's value where the robot's
    cannot go in a .rop, e.g. GyroCW 0, and the report says so); without it,
    only what the robot reported is written and the missing keys are listed
    with the reason (p2cfg never invents a value).  The report
    says, key by key, where each value came from, and ends with the vendor
    step that applies the file.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot pull
      p2cfg --port /dev/ttyUSB0 robot pull rover-2024.flash.yaml --force
      p2cfg --port /dev/ttyUSB0 robot pull rover.rop --base factory.rop
      p2cfg --port socket://127.0.0.1:8101 robot pull - > amrisim.flash.yaml

    A fleet file or a robot-type file is never replaced, and a BASE.rop of another robot (SubType, or SerNum, or Name where a SerNum is missing, differ) is
    refused without --force.

    Exit codes: 0 written, 1 file exists, the base is another robot's or the
    values do not validate (the file is written anyway), 2 bad --base file
    or a FILE p2cfg will not replace, 3 no robot answered.
    """
    from p2cfg.fileio import check_target
    from p2cfg.flash.rop import is_rop
    from p2cfg.kinds import FLASH, ROP

    if file == "-" and output == "json":
        raise click.UsageError("FILE '-' and -o json both write to stdout; give a FILE name "
                               "or leave out -o json")
    if file not in (None, "-"):  # before connecting; the write checks again (and the robot)
        check_target(file, kind=ROP if is_rop(file) else FLASH, force=force, new_only=not force)
    if file is not None and is_rop(file):
        _pull_rop(get_app(), file, base, force, output)
        return
    if base is not None:
        raise click.UsageError("--base goes with a .rop FILE (robot pull FILE.rop --base BASE.rop)")
    _pull_image(get_app(), file, force, output)


def _pull_image(app: AppContext, file: str | None, force: bool, output: str) -> None:
    """``robot pull [FILE]``: the image :meth:`p2cfg.Robot.pull` writes, or it on stdout for '-'."""
    from p2cfg import __version__
    from p2cfg.flash.pull import image_pull
    from p2cfg.text import safe

    with robot_session(app) as (_link, info, config):
        pass
    pulled = image_pull(info, config, file or None, tool=f"p2cfg {__version__} robot pull")
    target, image, problems = pulled.path, pulled.image, pulled.problems
    kept: list[str] = []
    if target == "-":
        sys.stdout.write(pulled.text)
        sys.stdout.flush()
    else:
        kept = pulled.write(force=force)
    if output == "json":
        echo_json({"file": target, "robot": info.as_dict(), "fields": len(image.values),
                   "absent": image.absent, "problems": problems, "notes": kept,
                   **outcome(not problems, "invalid",
                             f"the robot's values do not validate ({len(problems)} problems); "
                             "the file is written anyway")})
    elif target != "-":
        click.echo(f"wrote {safe(target)}: {len(image.values)} CONFIG fields from {_robot_line(info)}")
        if image.absent:
            click.echo(f"absent ({len(image.absent)}, not sent by this firmware): " + ", ".join(image.absent))
        for note in kept:
            click.echo(f"  {safe(note)}")
    _exit_if(problems)


def _pull_rop(app: AppContext, file: str, base: str | None, force: bool, output: str) -> None:
    """``robot pull FILE.rop [--base BASE.rop]``: the keys CONFIG carries, the rest from BASE."""
    from p2cfg.flash.pull import rop_pull
    from p2cfg.flash.rop import is_rop, parse, read_valid
    from p2cfg.text import safe
    from p2cfg.writeguard import robot_identity

    if base is not None and not is_rop(base):
        raise click.UsageError(f"--base must be a .rop file (the vendor tool's, whose keys CONFIG does "
                               f"not carry are kept); {safe(base)!r} is not one")
    with usage_errors():  # a bad base is refused before connecting
        base_rop = read_valid(base) if base else None
    with robot_session(app) as (_link, info, config):
        pass
    saved = rop_pull(config, file, base=base_rop, port=info.port, force=force,
                     p2cfg_sim=info.identity.subclass if info.p2cfg_simulator else None,
                     identity=robot_identity(info))
    pull, step = saved.pull, saved.vendor_step
    values = parse(pull.text).values
    problems = _robot_problems(info, config)
    if output == "json":
        echo_json({**outcome(not problems, "invalid",
                             f"the robot's values do not validate ({len(problems)} problems); "
                             "the file is written anyway"),
                   "file": file, "robot": info.as_dict(), "base": base,
                   "keys": len(pull.sources),
                   "partial": pull.partial, "sources": pull.sources, "values": values,
                   "missing": pull.missing, "not_written": pull.not_written, "vendor_step": step,
                   "replaced": saved.replaced, "problems": problems})
        _exit_if(problems)
        return
    counts = {src: sum(1 for s in pull.sources.values() if s == src) for src in ("robot", "base")}
    text = f"wrote {safe(file)}: {counts['robot']} keys from {_robot_line(info)}"
    if base:
        text += f", {counts['base']} from {safe(base)}"
    elif saved.kept_from and counts["base"]:
        text += f", {counts['base']} kept from the file there (this robot's; nothing dropped)"
    click.echo(text)
    if saved.replaced:
        click.echo(safe(saved.replaced))
    for key, src in pull.sources.items():
        note = ": the robot's value cannot be written" if key in pull.not_written else ""
        click.echo(f"  {key:<17} {_val(values[key]):<12} {src}{note}")
    if pull.not_written:
        _echo_by_reason(f"not the robot's values ({len(pull.not_written)} keys: a .rop cannot hold "
                        "what the robot reported, so the file keeps the base's; robot show --diff "
                        "shows them):", pull.not_written)
    if pull.missing:
        _echo_by_reason(f"missing ({len(pull.missing)} keys, not written; p2cfg never invents a value):",
                        pull.missing)
    click.echo(step)
    _exit_if(problems)


def _robot_problems(info: Any, config: Any) -> list[str]:
    """What does not validate in the robot's values, whichever file a pull writes (the same
    check as for a FLASH image, so the exit code does not depend on the format)."""
    from p2cfg.flash.pull import image_pull

    return image_pull(info, config, "-", tool="p2cfg").problems


def _exit_if(problems: list[str]) -> None:
    from p2cfg.text import safe

    for problem in problems:
        click.echo(f"p2cfg: warning: the robot's values do not validate: {safe(problem)}", err=True)
    if problems:
        sys.exit(1)


def _echo_by_reason(title: str, reasons: dict[str, str]) -> None:
    """``title``, then the keys grouped by their reason, wrapped."""
    import textwrap

    from p2cfg.text import safe

    click.echo(title)
    by_reason: dict[str, list[str]] = {}
    for key, why in reasons.items():
        by_reason.setdefault(why, []).append(key)
    for why, keys in by_reason.items():
        click.echo(textwrap.fill(f"{', '.join(keys)}: {safe(why)}", width=100,
                                 initial_indent="  ", subsequent_indent="    "))


@robot.command()
@click.argument("source", metavar="IN", type=click.Path(dir_okay=False))
@click.argument("target", metavar="OUT", type=click.Path(dir_okay=False))
@click.option("--force", is_flag=True, help="Replace OUT if it exists.")
@output_option
@handle_errors
def convert(source: str, target: str, force: bool, output: str) -> None:
    """Convert a vendor .rop file to a FLASH image (YAML), or an image to a .rop file.

    The direction follows the extensions (IN.rop -> OUT.flash.yaml, or
    IN.flash.yaml -> OUT.rop).  Nothing is lost: the keys CONFIG does not
    carry and the file's own comments go to the image's rop: section, so a
    .rop in the vendor layout converted to YAML and back is byte-identical.
    A value a .rop cannot hold (GyroCW 0 from a robot without a gyro) is
    left out of OUT.rop, with the reason.  No robot is needed.  An OUT that
    exists is replaced only with --force, and the keys it held that IN does
    not have are listed as dropped.

    \b
    Examples:
      p2cfg robot convert factory.rop factory.flash.yaml
      p2cfg robot convert tuned.flash.yaml tuned.rop

    Exit codes: 0 written, 1 OUT exists, 2 IN is not valid or the extensions
    do not say a direction.
    """
    from p2cfg.flash import vendor_step
    from p2cfg.flash.convert import converted
    from p2cfg.flash.image import write_onto
    from p2cfg.flash.merge import dropped_keys
    from p2cfg.flash.rop import is_rop
    from p2cfg.text import safe

    with usage_errors():
        done = converted(source, target)
    dropped: list[str] = []

    def make(old_text: str | None) -> str:
        dropped[:] = dropped_keys(old_text, done.text, target)
        return str(done.text)

    write_onto(target, make, force=force, identity=done.identity)
    keys, left_out = done.count, done.left_out
    step = vendor_step(target, port=get_app().port, have=keys) if is_rop(target) else None
    if output == "json":
        echo_json({**outcome(True), "in": source, "out": target, "keys": keys, "left_out": left_out,
                   "vendor_step": step, "dropped": dropped})
        return
    click.echo(f"wrote {safe(target)} ({keys} {'keys' if is_rop(target) else 'values'} from {safe(source)})")
    if dropped:
        click.echo(f"dropped from the file that was there (--force; {len(dropped)} keys IN does not "
                   f"have): {safe(', '.join(dropped))}")
    if left_out:
        _echo_by_reason(f"left out ({len(left_out)} keys, not written; p2cfg never invents a value):",
                        left_out)
    if step:
        click.echo(step)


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


def _check_subtype(wanted: Any, live: dict[str, Any], force: bool) -> None:
    """Refuse a FLASH image or .rop file made for another subclass (unless --force)."""
    from p2cfg.errors import RefusedCommand
    from p2cfg.text import safe

    sub = wanted.values.get("SubType")
    if (wanted.kind in ("flash-image", "rop") and sub is not None and "SubType" in live
            and str(sub).lower() != str(live["SubType"]).lower() and not force):
        what = "image" if wanted.kind == "flash-image" else ".rop file"
        raise RefusedCommand(
            f"the {what} is for a {safe(str(sub))!r} robot, this one is "
            f"{safe(str(live['SubType']))!r}; nothing was sent",
            hint="give --force to push it anyway",
        )


def _run_push(app: AppContext, wanted: Any, *, dry_run: bool, force: bool) -> tuple[Any, Any]:
    """Connect, check, plan, send and verify: the robot's info and the push report."""
    from p2cfg.errors import LinkError
    from p2cfg.flash import PushReport, plan_push, run_push

    session = robot_session(app)
    link, info, config = session.__enter__()
    try:
        live = dict(config.values)
        _check_subtype(wanted, live, force)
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
    return info, report


def _push_json(info: Any, wanted: Any, report: Any, tool: str, dry_run: bool) -> None:
    from p2cfg.flash import WORKING_NOTE

    state, why = report.verdict()
    echo_json({
        "robot": info.as_dict(), "file": wanted.path, "kind": wanted.kind, "dry_run": dry_run,
        **outcome(report.ok, state, why),
        "fields": [s.as_dict() for s in report.steps],
        "sent": report.sent, "counts": report.counts(), "notes": wanted.notes,
        "flash_only": wanted.flash_only,
        "warnings": report.warnings, "working_values_note": WORKING_NOTE,
        "flash_tool": tool,
        "flash_values": {s.name: s.wanted for s in report.cf_values()},
    })


def _file_lines(wanted: Any) -> None:
    """The file line, its notes and the keys only the vendor tool can set."""
    import textwrap

    from p2cfg.text import safe

    click.echo(f"file:  {safe(wanted.path)} ({wanted.kind}, {len(wanted.values)} values)")
    for note in wanted.notes:
        click.echo(f"note: {safe(note)}")
    if wanted.flash_only:
        click.echo(textwrap.fill(f"FLASH only: apply the file with the vendor tool ({len(wanted.flash_only)} "
                                 f"keys without a client command): {', '.join(wanted.flash_only)}",
                                 width=100, subsequent_indent="  "))


def _dry_run_lines(report: Any) -> None:
    sends = [s for s in report.steps if s.command is not None]
    click.echo("dry run: nothing sent." + (" Would send:" if sends else " Nothing to send."))
    for s in sends:
        cmd = f"{s.command_name} ({s.command})"
        click.echo(f"  {s.name:<24} {cmd:<17} arg {s.arg:<7} frame {s.frame.hex(' ').upper()}")


def _flash_hint(app: AppContext, info: Any, wanted: Any, report: Any, tool: str) -> None:
    """How the values become FLASH values: the vendor tool (or, on a simulator, an image)."""
    import textwrap

    from p2cfg.flash import vendor_step

    cf = report.cf_values()
    if not cf and not wanted.flash_only:
        return
    sim, _why = info.simulator
    if sim and info.p2cfg_simulator:
        click.echo(textwrap.fill(
            "This is a simulator: to make these its FLASH values, boot it from a file "
            "that holds them (sim://MODEL?flash=FILE). The values:", width=100))
    elif sim:
        click.echo(textwrap.fill(
            "This is a simulator, not p2cfg's: it has no FLASH that p2cfg or a vendor cf "
            "tool writes; to keep these values, change its robot's defaults the way its "
            "own documentation says. The values:", width=100))
    elif wanted.kind == "rop":
        click.echo(vendor_step(wanted.path, port=info.port, have=wanted.rop_keys))
        return
    else:
        click.echo(f"To keep these values after a reset, enter them in FLASH with {tool}:")
    for s in cf:
        click.echo(f"  {s.name:<24} {_val(s.wanted)}")


def _push_text(app: AppContext, info: Any, wanted: Any, report: Any, tool: str, dry_run: bool) -> None:
    import textwrap

    from p2cfg.flash import STATUS_ORDER, WORKING_NOTE
    from p2cfg.text import safe

    click.echo(f"robot: {_robot_line(info)}")
    _file_lines(wanted)
    for warning in report.warnings:
        click.echo(f"warning: {safe(warning)}")
    if dry_run:
        _dry_run_lines(report)
    shown = [s for s in report.steps if s.status not in ("unchanged", "would-send")]
    if app.verbosity >= 1:
        shown = list(report.steps)
    for s in shown:
        click.echo(_push_line(s))
    counts = report.counts()
    summary = ", ".join(f"{counts[k]} {k}" for k in STATUS_ORDER if k in counts)
    click.echo(summary + "." if summary else
               "nothing to push: the file sets none of the CONFIG values this robot reports.")
    if report.error:
        sent = ", ".join(report.sent) or "nothing"
        click.echo(f"link lost: sent {sent}; none of the sent values could be verified.")
    if not dry_run and report.sent:
        click.echo(textwrap.fill(WORKING_NOTE, width=100))
    if not dry_run:
        _flash_hint(app, info, wanted, report, tool)


@robot.command()
@click.argument("file", metavar="FILE", type=click.Path(dir_okay=False))
@click.option("--dry-run", is_flag=True,
              help="Connect and show the commands a push would send (name, number, argument, "
              "frame), without sending them.")
@click.option("--force", is_flag=True,
              help="Push even if the file is for a robot of another subclass.")
@output_option
@handle_errors
def push(file: str, dry_run: bool, force: bool, output: str) -> None:
    """Set the robot's working values to those in FILE, then verify them.

    FILE is a FLASH image, a vendor .rop file, or a params file (robot-type /
    robot-name YAML): then its "Movement control parameters" are pushed as
    ARIA applies them at connect (values with |value| <= 1 mean "use FLASH"
    and are left out).  Of a .rop file, the keys CONFIG carries are pushed;
    the others are listed as FLASH only (apply the file with the vendor tool).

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
    only by the vendor's cf tool; the values to enter there (or, for a .rop
    file, the vendor step) are printed.  FILE is never modified.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 robot push Rover.flash.yaml --dry-run
      p2cfg --port /dev/ttyUSB0 robot push Rover.flash.yaml -o json
      p2cfg --port /dev/ttyUSB0 robot push rover.rop
      p2cfg --port /dev/ttyUSB0 robot push params/Rover.yaml

    Exit codes: 0 every value verified, 1 refused before sending, refused by
    the robot, a read-only, flash-only or absent field that differs, or the
    link lost mid-push (a --dry-run exits as the push would), 2 a port URL
    p2cfg cannot open as written, 3 no robot answered.
    """
    from p2cfg.flash import cf_tool, read_wanted
    from p2cfg.text import safe

    app = get_app()
    wanted = read_wanted(file)
    info, report = _run_push(app, wanted, dry_run=dry_run, force=force)
    sim, _why = info.simulator
    own_sim = sim and info.p2cfg_simulator
    tool = cf_tool(info.identity.subclass, info.firmware, simulator=sim, p2cfg_sim=own_sim)
    if output == "json":
        _push_json(info, wanted, report, tool, dry_run)
    else:
        _push_text(app, info, wanted, report, tool, dry_run)
    if not report.ok:
        click.echo(f"p2cfg: error: {safe(report.verdict()[1])}", err=True)
        sys.exit(1)
