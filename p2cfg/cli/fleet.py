"""``p2cfg fleet init|status|pull|audit|push``: every robot of a lab at once."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any, TypeVar

import click

from p2cfg.cli._context import (
    AppContext,
    echo_json,
    get_app,
    handle_errors,
    outcome,
    usage_errors,
)

F = TypeVar("F", bound=Callable[..., Any])

INTERRUPTED_NOTE = "interrupted: every open link was closed (CLOSE sent where connected)"


def interrupted_note(robots: list[Any]) -> str:
    """What a Ctrl-C left undone: the robots not reached are named (not-started), if any."""
    from p2cfg.fleet.ops import NOT_STARTED

    left = [r for r in robots if r.state == NOT_STARTED]
    if not left:
        return f"{INTERRUPTED_NOTE}; every robot had been reached"
    n = len(left)
    return (f"{INTERRUPTED_NOTE}; {n} robot{'s' if n != 1 else ''} not reached "
            f"({'listed as ' if n > 1 else 'is '}not-started)")


def jobs_option(func: F) -> F:
    from p2cfg.fleet.model import DEFAULT_JOBS

    return click.option("-j", "--jobs", type=click.IntRange(1, 256), default=DEFAULT_JOBS,
                        show_default=True, metavar="N",
                        help="Robots handled at once, each on its own link (more robots wait "
                        "for a free slot).")(func)


def output_option(func: F) -> F:
    return click.option("-o", "--output", type=click.Choice(["text", "json"]), default="text",
                        show_default=True, help="Output format: text for people, json for scripts.")(func)


class Progress:
    """``fleet audit: 12/32 robots done`` on stderr, on a terminal only, rewritten in place."""

    def __init__(self, app: AppContext, what: str) -> None:
        self.what = what
        self.on = app.verbosity >= 0 and sys.stderr.isatty()
        self.width = 0

    def __call__(self, done: int, total: int) -> None:
        if not self.on:
            return
        line = f"p2cfg fleet {self.what}: {done}/{total} robots done"
        self.width = max(self.width, len(line))
        sys.stderr.write("\r" + line.ljust(self.width))
        sys.stderr.flush()

    def clear(self) -> None:
        if self.on and self.width:
            sys.stderr.write("\r" + " " * self.width + "\r")
            sys.stderr.flush()


def _settings(app: AppContext, jobs: int, progress: Progress) -> Any:
    from p2cfg.fleet.ops import Settings

    return Settings(timeout=app.timeout, baud_rates=app.baud_rates(), jobs=jobs, progress=progress,
                    typed=app.typed)


def _init_target(fleet_file: str | None, out: str | None, output: str | None,
                 fmt: str | None) -> tuple[str, str]:
    """FLEET and the output format of ``fleet init``; ``-o FILE`` (and ``--out FILE``), the old
    way to name FLEET, still work, with a warning."""
    from p2cfg.text import safe

    if output is not None and output not in ("text", "json"):
        if fleet_file is not None or out is not None:
            raise click.BadParameter(f"{output!r}: -o is the output format, text or json",
                                     param_hint="'-o'")
        out, output = output, None
        get_app().info(f"p2cfg: warning: -o FILE is deprecated for the fleet file; give it as the "
                       f"argument: p2cfg fleet init {safe(out)} --port ...")
    elif out is not None:
        get_app().info("p2cfg: warning: --out FILE is deprecated; give the fleet file as the "
                       "argument: p2cfg fleet init FLEET --port ...")
    if fleet_file is not None and out is not None:
        raise click.UsageError("give the fleet file once: p2cfg fleet init FLEET --port ...")
    target = fleet_file or out
    if target is None:
        raise click.UsageError("give the fleet file to write: p2cfg fleet init FLEET --port URL")
    return target, output or fmt or "text"


def _run(what: str, jobs: int, call: Callable[[Any], Any]) -> Any:
    """Run one fleet operation with a progress line; the result."""
    app = get_app()
    progress = Progress(app, what)
    try:
        return call(_settings(app, jobs, progress))
    finally:
        progress.clear()


def _load(path: str) -> Any:
    from p2cfg.fleet.model import load_fleet
    from p2cfg.text import safe

    fleet = load_fleet(path)
    for warning in fleet.warnings:
        get_app().info(f"p2cfg: warning: {safe(warning)}")
    return fleet


def json_document(result: Any) -> dict[str, Any]:
    """The result as the one JSON document: ``ok`` and, when not ok, the error object first."""
    doc = result.as_dict()
    code = result.exit_code()
    if code == 130:
        head = outcome(False, "interrupted", interrupted_note(result.robots), code)
    elif code:
        bad = [r for r in result.robots if r.state not in result.ok_states]
        what = "unreachable" if code == 3 else "not-as-expected"
        head = outcome(False, what, f"{len(bad)} of {len(result.robots)} robots: " + ", ".join(
            f"{r.robot.name} {r.state}" for r in bad[:10]) + (" ..." if len(bad) > 10 else ""), code)
    else:
        head = outcome(True)
    return {**head, **{k: v for k, v in doc.items() if k != "ok"}}


def _finish(result: Any, output: str, render: Callable[[Any], None]) -> None:
    """Print the result (one JSON document, or text), then exit with its code."""
    if output == "json":
        echo_json(json_document(result))
    else:
        render(result)
        if result.interrupted:
            click.echo(f"p2cfg: {interrupted_note(result.robots)}", err=True)
    code = result.exit_code()
    if code:
        sys.exit(code)


# ---------------------------------------------------------------- text rendering


def _cell(value: Any) -> str:
    from p2cfg.text import safe

    return "-" if value in (None, "") else safe(str(value))


def _table(rows: list[list[str]]) -> list[str]:
    widths = [max(len(r[i]) for r in rows) for i in range(len(rows[0]))]
    return ["  ".join(c.ljust(w) for c, w in zip(r, widths, strict=True)).rstrip() for r in rows]


def _summary(result: Any) -> str:
    counts = result.counts()
    parts = ", ".join(f"{n} {state}" for state, n in counts.items())
    total = len(result.robots)
    return f"{total} robot{'s' if total != 1 else ''}: {parts}"


def _notes(res: Any) -> list[str]:
    from p2cfg.text import safe

    out = [f"  {safe(p)}" for p in res.problems]
    if res.error:
        out.append(f"  {safe(res.error)}")
        if res.hint:
            out.append(f"  hint: {safe(res.hint)}")
    return out


def _status_rows(result: Any) -> list[list[str]]:
    rows = [["robot", "answered as", "subclass", "serial", "firmware", "port", "state"]]
    for res in result.robots:
        r, info = res.robot, res.info
        sub = info.identity.subclass if info is not None else None
        if r.subclass and sub is not None and sub.lower() != r.subclass.lower():
            sub = f"{sub} (expected {r.subclass})"
        rows.append([_cell(r.name), _cell(info.identity.name if info else None),
                     _cell(sub if sub is not None else r.subclass),
                     _cell(info.serial if info else r.serial), _cell(info.firmware if info else None),
                     _cell(r.port), res.state])
    return rows


def _render_table(result: Any, rows: list[list[str]], notes_of: Callable[[Any], list[str]]) -> None:
    """A fleet run's table, then each robot's notes under its name and state, then the summary."""
    from p2cfg.text import safe

    for line in _table(rows):
        click.echo(line)
    for res in result.robots:
        notes = notes_of(res)
        if notes:
            click.echo(f"{safe(res.robot.name)}: {res.state}")
            for line in notes:
                click.echo(line)
    click.echo(_summary(result))


def _render_status(result: Any) -> None:
    _render_table(result, _status_rows(result), _notes)


# ---------------------------------------------------------------- commands


@click.group()
def fleet() -> None:
    """Inventory, back up, audit and push every robot of a lab at once.

    A fleet file (kind: fleet; schemas/fleet.schema.json, checked by p2cfg
    validate) lists each robot's name and port URL and, optionally, its FLASH
    image and parameter directory.  Robots are handled concurrently (--jobs),
    each on its own link with its own --timeout, so one silent robot never
    holds up the others.  A progress line is shown on stderr on a terminal;
    Ctrl-C closes every open link (CLOSE sent) and prints what was done.

    \b
    Examples:
      p2cfg fleet init fleet.yaml --port-range socket://10.0.0.5:8101-8132
      p2cfg fleet status fleet.yaml
      p2cfg fleet pull fleet.yaml                   # back up every robot's FLASH values
      p2cfg fleet audit fleet.yaml --format github  # in a scheduled CI job
      p2cfg fleet push fleet.yaml --only Rover --dry-run
      p2cfg fleet doctor fleet.yaml                 # every robot's health, one table

    Exit codes: 0 every robot as expected, 1 a robot differs, drifted or a
    file (or a robot's port URL) is invalid, 2 usage, 3 a robot could not be
    reached (the others are still handled and reported), 130 interrupted.
    An option typed on the command line (--timeout, --baud) beats the fleet
    file's timeout: and baud:.
    """


@fleet.command("init")
@click.argument("fleet_file", metavar="FLEET", required=False, type=click.Path(dir_okay=False))
@click.option("--port", "ports", multiple=True, metavar="URL",
              help="A port to look for a robot on (repeatable).")
@click.option("--port-range", "ranges", multiple=True, metavar="socket://HOST:P1-P2",
              help="TCP ports P1..P2 on HOST, one robot each (repeatable).")
@click.option("--images", metavar="DIR", type=click.Path(file_okay=False),
              help="Where the robots' images go (default: images/ beside FLEET).")
@click.option("--params", metavar="DIR", type=click.Path(file_okay=False),
              help="The parameter directory for every robot (defaults.params); it must exist.")
@click.option("--force", is_flag=True, help="Replace FLEET if it exists.")
@click.option("-o", "--output", "output", default=None, metavar="[text|json]",
              help="Output format: text for people, json for scripts.  [default: text]")
@click.option("--format", "fmt", type=click.Choice(["text", "json"]), default=None, hidden=True)
@click.option("--out", "out", default=None, hidden=True, type=click.Path(dir_okay=False))
@jobs_option
@handle_errors
def init_cmd(fleet_file: str | None, ports: tuple[str, ...], ranges: tuple[str, ...],
             images: str | None, params: str | None, force: bool, output: str | None,
             fmt: str | None, out: str | None, jobs: int) -> None:
    """Find the robots on the given ports and write the fleet file FLEET.

    Each robot's name, class and subclass come from its SYNC2 reply, its
    serial number from CONFIG; its image is images/<name>.flash.yaml beside
    FLEET (or in --images DIR).  Ports where no robot answers are reported and
    left out.  Nothing is written when two robots report the same name.
    (-o FILE, the old way to name FLEET, still works for now, with a warning.)

    \b
    Examples:
      p2cfg fleet init fleet.yaml --port /dev/ttyUSB0 --port /dev/ttyUSB1
      p2cfg fleet init lab/fleet.yaml --port-range socket://10.0.0.5:8101-8132
      p2cfg fleet init sim-fleet.yaml --port 127.0.0.1:8101 --images backups/ -o json

    Exit codes: 0 written, 1 not written (name clash, FLEET exists), 2 usage
    (no FLEET, no --port, a bad port URL or range, a --params DIR that does
    not exist), 3 a port did not answer (the file holds the robots that did).
    """
    out, output = _init_target(fleet_file, out, output, fmt)
    from p2cfg.fleet.ops import check_init_args, check_init_target, discover, init
    from p2cfg.text import safe

    check_init_target(out, force=force)
    with usage_errors():
        urls = check_init_args(ports, ranges, params)
    found = _run("init", jobs, lambda settings: discover(urls, settings))
    result = init(out, found, images=images, params=params, force=force)
    code = result.exit_code()
    if output == "json":
        why = "; ".join(result.problems) or (
            "a port did not answer" if code == 3 else interrupted_note(found.robots) if code == 130 else
            f"{out} not written")
        head = outcome(code == 0, {3: "unreachable", 130: "interrupted"}.get(code, "not-written"),
                       why, code)
        echo_json({**head, **{k: v for k, v in result.as_dict().items() if k != "ok"}})
    else:
        for res in found.robots:
            if res.info is None:
                click.echo(f"{safe(res.robot.port)}: {res.state}: {safe(res.error)}")
            else:
                ident = res.info.identity
                click.echo(f"{safe(res.robot.port)}: {safe(ident.name)} ({safe(ident.robot_class)} "
                           f"{safe(ident.subclass)})" + (" simulator" if res.info.simulator[0] else ""))
        for problem in result.problems:
            click.echo(f"p2cfg: error: {safe(problem)}", err=True)
        if result.written:
            click.echo(f"wrote {safe(out)}: {len(result.entries)} robot"
                       f"{'s' if len(result.entries) != 1 else ''}")
        else:
            click.echo(f"p2cfg: error: {safe(out)} not written", err=True)
        if found.interrupted:
            click.echo(f"p2cfg: {interrupted_note(found.robots)}", err=True)
    if code:
        sys.exit(code)


@fleet.command("status")
@click.argument("fleet_file", metavar="FLEET", type=click.Path(dir_okay=False))
@output_option
@jobs_option
@handle_errors
def status_cmd(fleet_file: str, output: str, jobs: int) -> None:
    """Identify every robot: expected and actual name, subclass, serial, firmware, port, state.

    States: ok; unreachable; different (another robot answered: name, class,
    subclass or serial not as the fleet file says); simulator (a simulator
    answered where a robot was expected; say simulator: true in the fleet
    file if that is intended); invalid (the fleet file gives a port URL that
    names no port, as p2cfg validate reports).

    \b
    Examples:
      p2cfg fleet status fleet.yaml
      p2cfg --timeout 2 fleet status fleet.yaml -o json

    Exit codes: 0 all ok, 1 a robot is different, a simulator or invalid, 3 a
    robot is unreachable, 130 interrupted.
    """
    from p2cfg.fleet.ops import status

    fleet_obj = _load(fleet_file)
    result = _run("status", jobs, lambda settings: status(fleet_obj, settings))
    _finish(result, output, _render_status)


def _render_pull(result: Any) -> None:
    from p2cfg.text import safe

    for res in result.robots:
        what = {"written": f"wrote {safe(res.image)}", "updated": f"updated {safe(res.image)}",
                "unchanged": f"{safe(res.image)} unchanged"}.get(res.state, "not written")
        fields = f" ({res.fields} fields)" if res.fields and res.state in ("written", "updated") else ""
        click.echo(f"{safe(res.robot.name)}: {res.state}: {what}{fields}")
        for line in _notes(res):
            click.echo(line)
    click.echo(_summary(result))


@fleet.command("pull")
@click.argument("fleet_file", metavar="FLEET", type=click.Path(dir_okay=False))
@click.option("--force", is_flag=True,
              help="Replace an image even if the robot sent fewer fields than it has, it has "
              "comments p2cfg did not write (they are dropped), or it is read-only.")
@output_option
@jobs_option
@handle_errors
def pull_cmd(fleet_file: str, force: bool, output: str, jobs: int) -> None:
    """Back up every robot's FLASH (CONFIG) values to its image.

    An image is written only from a whole CONFIG of the robot the fleet file
    names: a different robot or a simulator on the port, a failed link, or a
    CONFIG with fewer fields than the existing image leaves the image as it
    is.  An image whose values are unchanged is not rewritten (so only real
    changes show up in version control).  What the image there holds beyond
    the robot's values is kept (a .rop's other keys, comments and line ends;
    an image's rop: section and comment); an image there that does not read
    (a bad byte, a parse error) is left as it is.  Writes are atomic.

    \b
    Examples:
      p2cfg fleet pull fleet.yaml
      p2cfg fleet pull fleet.yaml -o json && git add images/ && git commit -m 'robot backups'

    Exit codes: 0 every image written or unchanged, 1 an image not written, 3
    a robot unreachable, 130 interrupted.
    """
    import datetime

    from p2cfg import __version__
    from p2cfg.fleet.ops import pull

    fleet_obj = _load(fleet_file)
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")
    result = _run("pull", jobs, lambda settings: pull(
        fleet_obj, settings, force=force, date=date, tool=f"p2cfg {__version__} fleet pull"))
    _finish(result, output, _render_pull)


def _render_audit(result: Any) -> None:
    from p2cfg.text import safe

    verbose = get_app().verbosity > 0
    for res in result.robots:
        head = f"{safe(res.robot.name)}: {res.state}"
        if res.drift:
            n = len(res.drift)
            head += f": {n} field{' differs' if n == 1 else 's differ'} from {safe(res.image)}"
        click.echo(head)
        for d in res.drift:
            live = "(absent)" if d.absent else _cell(d.live)
            unit = f" {d.unit}" if d.unit else ""
            click.echo(f"  {safe(res.image)}:{d.line}:{d.column}: {d.name}: robot {live}, image "
                       f"{_cell(d.image)}{unit}")
        for f in res.files:
            if f.severity == "info" and not verbose:
                continue  # information (no name file, as is normal in ARIA): -v and JSON
            sev = "" if f.severity == "error" else f"{f.severity}: "
            key = f"{safe(f.key)}: " if f.key else ""
            click.echo(f"  {safe(f.path)}:{f.line}:{f.column}: {sev}{key}{safe(f.message)}")
        for line in _notes(res):
            click.echo(line)
    click.echo(_summary(result))


def _gh(text: str, prop: bool = False) -> str:
    from p2cfg.text import safe

    out = safe(text).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    return out.replace(":", "%3A").replace(",", "%2C") if prop else out


def _github_audit(result: Any) -> None:
    """GitHub Actions annotations: drift on the image's lines, the rest on its file or the fleet's."""
    for res in result.robots:
        name = res.robot.name
        for d in res.drift:
            live = "absent" if d.absent else d.live
            click.echo(f"::error file={_gh(res.image, True)},line={d.line},col={d.column}::"
                       + _gh(f"{name}: {d.name} is {live} on the robot, {d.image} in the image"))
        for f in res.files:
            if f.severity == "info":
                continue  # not a finding: no annotation
            key = f"{f.key}: " if f.key else ""
            click.echo(f"::{f.severity} file={_gh(f.path, True)},line={f.line},col={f.column}::"
                       + _gh(f"{name}: {key}{f.message}"))
        level = "error" if res.state not in ("ok", "drift", "invalid") else "warning"
        messages = [(level, p) for p in res.problems] + ([("error", res.error)] if res.error else [])
        for severity, message in messages:
            click.echo(f"::{severity} file={_gh(result.fleet, True)},line={res.robot.line}::"
                       + _gh(f"{name}: {res.state}: {message}"))
    click.echo(_summary(result))


def _github_file_error(exc: Any, path: str) -> None:
    """An unreadable or invalid fleet file as one GitHub annotation on its line."""
    where = f"file={_gh(getattr(exc, 'path', None) or path, True)}"
    if getattr(exc, "line", None):
        where += f",line={exc.line}" + (f",col={exc.column}" if exc.column else "")
    message = getattr(exc, "bare_message", None) or str(exc)
    click.echo(f"::error {where}::" + _gh(message + (f" (hint: {exc.hint})" if exc.hint else "")))


@fleet.command("audit")
@click.argument("fleet_file", metavar="FLEET", type=click.Path(dir_okay=False))
@click.option("--format", "-f", "fmt", type=click.Choice(["text", "json", "github"]), default="text",
              show_default=True, help="text for people, json for scripts, github for annotations.")
@click.option("-o", "--output", type=click.Choice(["text", "json"]), default=None,
              help="Same as --format text|json.")
@jobs_option
@handle_errors
def audit_cmd(fleet_file: str, fmt: str, output: str | None, jobs: int) -> None:
    """Check every robot against what was committed.

    For each robot: it is the robot the fleet file names; its CONFIG values
    equal its image's, key by key; its image and its parameter files (found
    as ARIA would: <subclass> then <name> in its params directory) are valid,
    as p2cfg validate judges them; its name file and image name the robot.
    A robot that does not answer is reported, and its files are still checked.

    \b
    Examples:
      p2cfg fleet audit fleet.yaml
      p2cfg fleet audit fleet.yaml -o json | jq '.robots[] | select(.state != "ok")'
      p2cfg fleet audit fleet.yaml --format github   # annotations on the drifted image lines

    Exit codes: 0 every robot agrees, 1 drift, a different robot or an invalid
    file, 3 a robot unreachable (the others still audited), 130 interrupted.
    """
    from p2cfg.errors import P2cfgError
    from p2cfg.fleet.ops import audit

    if output is not None:
        fmt = output
    try:
        fleet_obj = _load(fleet_file)
    except P2cfgError as exc:
        if fmt == "github":  # the CI job shows the annotation, not stderr
            _github_file_error(exc, fleet_file)
        raise
    result = _run("audit", jobs, lambda settings: audit(fleet_obj, settings))
    _finish(result, "json" if fmt == "json" else "text",
            _github_audit if fmt == "github" else _render_audit)


def _render_push(result: Any) -> None:
    from p2cfg.flash import STATUS_ORDER
    from p2cfg.text import safe

    for res in result.robots:
        line = f"{safe(res.robot.name)}: {res.state}"
        rep = res.report
        if rep is not None:
            counts = rep.counts()
            line += " (" + ", ".join(f"{counts[k]} {k}" for k in STATUS_ORDER if k in counts) + ")"
        click.echo(line)
        if rep is not None:
            for s in rep.steps:
                if s.status not in ("unchanged",):
                    back = f", read back {_cell(s.readback)}" if s.status == "refused" else ""
                    click.echo(f"  {s.name}: {_cell(s.old)} -> {_cell(s.wanted)} {s.status}{back}")
        for note in _notes(res):
            click.echo(note)
    click.echo(_summary(result))
    if any(r.report is not None and r.report.sent for r in result.robots):
        from p2cfg.flash import WORKING_NOTE

        click.echo(WORKING_NOTE)


@fleet.command("push")
@click.argument("fleet_file", metavar="FLEET", type=click.Path(dir_okay=False))
@click.option("--only", "only", multiple=True, metavar="NAME", help="Push to this robot only (repeatable).")
@click.option("--dry-run", is_flag=True, help="Connect and plan, send nothing.")
@click.option("--force", is_flag=True, help="Push an image made for another subclass.")
@output_option
@jobs_option
@handle_errors
def push_cmd(fleet_file: str, only: tuple[str, ...], dry_run: bool, force: bool, output: str,
             jobs: int) -> None:
    """Push each robot's image as working values, verified per robot, with one summary.

    As p2cfg robot push does for one robot: only values that differ are
    sent, every value is range-checked before anything is sent, and CONFIG
    is read back.  A robot that is not the one the fleet file names (or a
    simulator where a robot is expected) gets nothing.  Working values last
    until the controller is reset; FLASH is written only by the vendor's
    tool.  Images are never modified.

    \b
    Examples:
      p2cfg fleet push fleet.yaml --dry-run
      p2cfg fleet push fleet.yaml --only Rover --only Scout
      p2cfg fleet push fleet.yaml -o json

    States: verified, unchanged, would-send (--dry-run); refused (nothing
    sent: another robot, subclass or a value out of range; or the robot
    refused a value: its read-back differs); read-only, flash-only, absent (a
    field that differs and that no push can set); lost (the link, mid-push);
    invalid (the image, or the robot's port URL).

    Exit codes: 0 every robot verified, unchanged or would-send, 1 any other
    state, 3 a robot unreachable, 130 interrupted.
    """
    from p2cfg.fleet.ops import push

    fleet_obj = _load(fleet_file)
    result = _run("push", jobs, lambda settings: push(fleet_obj, settings, only=only,
                                                      dry_run=dry_run, force=force))
    _finish(result, output, _render_push)


def _render_doctor(result: Any) -> None:
    from p2cfg.doctor.fleet import notes, table_rows

    _render_table(result, table_rows(result), notes)


@fleet.command("doctor")
@click.argument("fleet_file", metavar="FLEET", type=click.Path(dir_okay=False))
@click.option("--seconds", "-s", type=click.FloatRange(0.1, 600), default=None, metavar="S",
              help="How long to watch each robot's SIPs (default: every sonar disc twice).")
@output_option
@click.option("-j", "--jobs", type=click.IntRange(1, 256), default=64, show_default=True,  # DOCTOR_JOBS
              metavar="N", help="Robots checked at once, each on its own link (the watch is "
              "mostly waiting, so more than for the other fleet commands).")
@handle_errors
def doctor_cmd(fleet_file: str, seconds: float | None, output: str, jobs: int) -> None:
    """Run p2cfg doctor on every robot at once: one summary table.

    Each robot is checked as p2cfg doctor checks it (nothing moves), with its
    FLASH image (when the file exists) and parameter directory from the fleet
    file.  A robot's state is the worst of its checks (ok, warn, fail), or
    unreachable, different, simulator or invalid as for fleet status.  The
    table has one column per check (ok, warn, FAIL, - for not reported); the
    findings of each robot that is not ok follow it.

    \b
    Examples:
      p2cfg fleet doctor fleet.yaml
      p2cfg fleet doctor fleet.yaml --seconds 2 -o json | jq '.robots[].doctor.worst'

    Exit codes: 0 no check failed on any robot, 1 a check failed (or a robot
    is different, a simulator or invalid), 3 a robot is unreachable (the
    others are still checked), 130 interrupted.
    """
    from p2cfg.doctor.fleet import fleet_doctor

    fleet_obj = _load(fleet_file)
    result = _run("doctor", jobs, lambda settings: fleet_doctor(fleet_obj, settings, seconds=seconds))
    _finish(result, output, _render_doctor)
