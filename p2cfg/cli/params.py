"""``p2cfg params``: show, get, set and diff robot parameter files."""

from __future__ import annotations

import os
import sys
from typing import Any

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, output_option


def _value_text(value: Any) -> str:
    from p2cfg.reading import show_text

    if isinstance(value, (dict, list)):
        import json

        return json.dumps(value, ensure_ascii=True)
    return show_text({"v": value})[3:].rstrip("\n")


def _jsonable(value: Any) -> Any:
    """``value`` with .nan/.inf/-.inf (which JSON cannot hold) as their YAML spelling, so
    that ``-o json`` output is JSON that every parser reads."""
    import math

    if isinstance(value, float) and not math.isfinite(value):
        return ".nan" if math.isnan(value) else (".inf" if value > 0 else "-.inf")
    if isinstance(value, dict):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_jsonable(v) for v in value]
    return value


@click.group("params")
def params() -> None:
    """Show, get, set and diff robot parameter files (YAML).

    Keys are written as ARIA users know them: RobotRadius, or Section.Key
    where a key name is in several sections ('Laser 2 parameters.LaserX'),
    in any case; list records by their index: SonarUnit[3].x.

    \b
    Examples:
      p2cfg params show params/p3dx-sh.yaml
      p2cfg params show --effective params/p3dx-sh.yaml my/Rover.yaml
      p2cfg params get params/p3dx-sh.yaml RobotRadius SonarUnit[3].x
      p2cfg params set my/Rover.yaml RobotRadius=260 --dry-run
      p2cfg params diff params/p3dx-sh.yaml params/p3at-sh.yaml
    """


@params.command("show")
@click.argument("files", nargs=-1, type=click.Path(dir_okay=False), metavar="FILE...")
@click.option("--robot", "from_robot", is_flag=True,
              help="Show the effective parameters of the connected robot (--port): the files "
                   "'p2cfg lookup' finds for it, merged.")
@click.option("--params-dir", type=click.Path(file_okay=False), default=None,
              help="With --robot: the params directory (default $P2CFG_PARAMS, else the shipped one).")
@click.option("--effective", is_flag=True,
              help="Merge the files in order (a type file, then name files) as ARIA applies them.")
@output_option
@handle_errors
def show(files: tuple[str, ...], from_robot: bool, params_dir: str | None, effective: bool,
         output: str) -> None:
    """Print the settings of a parameter file (without comments).

    With --effective, FILE... are layered in order, each later file
    replacing the keys it contains (list records merge by index), which is
    what ARIA does with params/<subclass>.p and params/<name>.p.  A warning
    says when the order is one ARIA never uses (a name file before its type
    file, two type files, two name files).

    \b
    Examples:
      p2cfg params show params/p3dx-sh.yaml
      p2cfg params show params/p3dx-sh.yaml -o json
      p2cfg params show --effective params/p3dx-sh.yaml my/Rover.yaml
      p2cfg --port /dev/ttyUSB0 params show --robot
      p2cfg params show rover.rop            # grouped, with units and meanings
    """
    from p2cfg.errors import ArgumentError

    if from_robot:
        if files:
            raise ArgumentError("give FILE... or --robot, not both")
        _show_robot(params_dir, output)
        return
    if not files:
        raise ArgumentError("give a FILE (or several with --effective), or --robot")

    if len(files) > 1 and not effective:
        raise ArgumentError("give one FILE, or several with --effective to merge them")
    if files[0].lower().endswith(".rop"):
        if len(files) > 1:
            raise ArgumentError(".rop files are not layered: give one")
        _show_rop(files[0], output)
        return
    _show_layered(files, output)


def _show_layered(files: tuple[str, ...], output: str) -> None:
    """One parameter file, or several layered as :func:`p2cfg.load_params` layers them."""
    from p2cfg import layering, reading
    from p2cfg.text import safe

    docs = [_read(f, params_only=len(files) > 1).data for f in files]
    data, notes = layering.layer(docs)
    app = get_app()
    for warning in layering.layering_warnings([(f, d.get("kind")) for f, d in zip(files, docs, strict=True)]):
        app.info(f"warning: {safe(warning)}")
    for note in notes:
        app.info(f"note: {safe(note)}")
    if output == "json":
        echo_json(_jsonable(data))
    else:
        click.echo(safe(reading.show_text(data), keep_newlines=True), nl=False)


def _read_rop(path: str) -> dict[str, Any]:
    """A .rop file's values for show/diff, warning (stderr) about its errors."""
    from p2cfg.flash.rop import read_rop
    from p2cfg.text import safe

    rop = read_rop(path)
    app = get_app()
    for problem in rop.errors[:5]:
        where = f"{safe(problem.dotted)}: " if problem.path else ""
        app.info(f"warning: {safe(path)}:{problem.line}:{problem.column}: {where}{safe(problem.message)}")
    if rop.errors:
        app.info("warning: the file does not validate; run p2cfg validate for the full report")
    return rop.as_written


def _show_rop(path: str, output: str) -> None:
    """A .rop file grouped, with units and meanings."""
    from p2cfg.flash.keys import grouped
    from p2cfg.text import safe

    groups = grouped(_read_rop(path))
    if output == "json":
        echo_json([{"group": title, "keys": [
            {"key": s.key, "value": v, "unit": s.unit, "meaning": s.description, "config": s.config}
            for s, v in rows]} for title, rows in groups])
        return
    for title, rows in groups:
        click.echo(title)
        for s, v in rows:
            click.echo(f"  {s.key:<17} {safe(_value_text(v)):<10} {s.unit or '':<9} {s.description}".rstrip())


def _data(path: str) -> Any:
    """What show and diff compare: a parameter file's mapping, or a .rop file's values."""
    return _read_rop(path) if path.lower().endswith(".rop") else _read(path).data


def _shipped_or(path: str) -> str:
    """``path``, or, for a bare subclass name that is no file here (``p3dx-sh``), the shipped
    robot-type file, said on stderr: read-only commands take a shipped type by its name."""
    if os.path.lexists(path):
        return path
    from p2cfg.resources import shipped_type_file
    from p2cfg.text import safe

    shipped = shipped_type_file(path)
    if shipped is None:
        return path
    get_app().info(f"{safe(path)}: the shipped robot-type file {safe(str(shipped))}")
    return str(shipped)


def _not_a_shipped_name(path: str) -> None:
    """``params set p3dx-sh ...`` (no such file here): the shipped type is only read, never
    edited, and a new file named so would be no parameter file ARIA reads."""
    from p2cfg.errors import ArgumentError
    from p2cfg.resources import shipped_type_file

    if os.path.lexists(path) or shipped_type_file(path) is None:
        return
    raise ArgumentError(
        f"{path!r} names a shipped robot type, whose file p2cfg reads but never edits",
        hint=f"for one robot: p2cfg params set my-robots/NAME.yaml ...; for the type: copy "
             f"it first (p2cfg params show {path} > my-robots/{path.lower()}.yaml)")


def _read(path: str, *, params_only: bool = False) -> Any:
    """Read a file for show/get/diff/plot, warning (stderr) about problems it has.

    Reading goes on as long as the file is a mapping, so a broken file can be
    inspected; the warnings say what ``p2cfg validate`` would reject (the same check:
    YAML, schema and kind problems).  ``params_only`` refuses files that are not
    parameter files (layering and drawing need ARIA's keys).
    """
    from p2cfg import reading
    from p2cfg.kinds import check_doc
    from p2cfg.text import safe

    path = _shipped_or(path)
    doc = reading.read_param_set(path) if params_only else reading.read_checked(path)
    problems = [p for p in check_doc(doc) if p.severity == "error"]
    app = get_app()
    for problem in problems[:5]:
        where = f"{safe(problem.dotted)}: " if problem.path else ""
        app.info(f"warning: {safe(path)}:{problem.line}:{problem.column}: {where}{safe(problem.message)}")
    if len(problems) > 5:
        app.info(f"warning: ... and {len(problems) - 5} more problems")
    if problems:
        app.info("warning: the file does not validate; run p2cfg validate for the full report")
    return doc


def _show_robot(params_dir: str | None, output: str) -> None:
    """The effective parameters for the robot on --port, as ``lookup`` resolves them."""
    from p2cfg import reading
    from p2cfg.link import identify_robot
    from p2cfg.params.lookup import lookup
    from p2cfg.text import safe

    app = get_app()
    info = identify_robot(app.port_url, **app.link_options())
    ident = info.identity
    result = lookup(ident.robot_class, ident.subclass, ident.name, params_dir)
    for entry in result.files:
        state = "found" if entry.exists else "missing"
        app.info(f"{entry.role:<8} {state:<7} {safe(entry.path)}")
    for warning in result.warnings:
        app.info(f"warning: {safe(warning)}")
    if output == "json":
        echo_json(_jsonable({"robot": result.to_dict()["robot"], "files": [f.to_dict() for f in result.files],
                             "effective": result.to_dict()["effective"]}))
    else:
        click.echo(safe(reading.show_text(result.effective), keep_newlines=True), nl=False)


@params.command("get")
@click.argument("file", type=click.Path(dir_okay=False))
@click.argument("keys", nargs=-1, required=True, metavar="KEY...")
@output_option
@handle_errors
def get(file: str, keys: tuple[str, ...], output: str) -> None:
    """Print the value of one or more keys.

    \b
    Examples:
      p2cfg params get p3dx-sh RobotRadius            # a shipped type, by its subclass
      p2cfg params get params/p3dx-sh.yaml 'Laser 2 parameters.LaserX' SonarUnit[0].th
      p2cfg params get params/p3dx-sh.yaml robotradius -o json
      p2cfg params get rover.rop Ticks/mm transVelMax
    """
    from p2cfg import reading
    from p2cfg.addressing import schema_of
    from p2cfg.text import safe

    values = reading.read_values(file, list(keys)) if file.lower().endswith(".rop") else None
    if values is None:
        doc = _read(file)
        values = reading.get_values(doc.data, schema_of(doc), list(keys))
    if output == "json":
        echo_json(_jsonable({k: v for k, v in values}))
    elif len(values) == 1:
        click.echo(safe(_value_text(values[0][1])))
    else:
        for k, v in values:
            click.echo(f"{safe(k)}: {safe(_value_text(v))}")


@params.command("set")
@click.argument("file", type=click.Path(dir_okay=False))
@click.argument("assignments", nargs=-1, required=True, metavar="KEY=VALUE...")
@click.option("--dry-run", "-n", is_flag=True, help="Print the diff that would be written; write nothing.")
@click.option("--force", is_flag=True, help="Replace FILE even if it is read-only.")
@handle_errors
def set_(file: str, assignments: tuple[str, ...], dry_run: bool, force: bool) -> None:
    """Set one or more keys, in place, keeping comments and formatting.

    Values are checked against the schema (type and range) and the whole
    result is validated before anything is written; the write is atomic and
    locked, so runs at the same time on one file all apply (each on top of
    the others' changes).  A read-only FILE is refused unless --force.  In
    a name (override) file a missing section or key is added; a missing
    FILE is created as a robot-name file named after it, and its directory
    too if there is none (said on stderr).  A key in several sections (LaserPort) needs its section.  A
    list field (SonarUnit[3].x) is set in an entry the file has: a name
    file holds no SonarUnit entries until you add a whole one.  In a vendor .rop
    file only the value's bytes change (the ';' keeps its column); keys
    match in any case, and CONFIG names (TicksMM) are accepted.

    \b
    Examples:
      p2cfg params set my/Rover.yaml RobotRadius=260
      p2cfg params set my/Rover.yaml 'Laser parameters.LaserX=20' 'Laser parameters.LaserPort=/dev/ttyUSB1'
      p2cfg params set my/Rover.yaml 'Laser 2 parameters.LaserPort=/dev/ttyUSB2' --dry-run
      p2cfg params set params/p3dx-sh.yaml SonarUnit[3].x=170   # a list entry the file has
      p2cfg params set rover.rop Ticks/mm=150 gyroCW=935   # a vendor .rop file
    """
    from p2cfg import editing
    from p2cfg.text import safe

    _not_a_shipped_name(file)
    result = editing.set_values(file, list(assignments), dry_run=dry_run, force=force)
    app = get_app()
    if result.created_dir is not None:
        made = "would create" if dry_run else "created"
        app.info(f"{safe(file)}: {made} directory {safe(result.created_dir)}")
    if dry_run:
        click.echo(safe(result.diff(), keep_newlines=True), nl=False)
        return
    if not result.changed:
        app.info(f"{safe(file)}: unchanged")
        return
    for key, old, new in result.changes:
        before = "(unset)" if old is None else _value_text(old)
        app.info(f"{safe(file)}: {safe(key)}: {safe(before)} -> {safe(_value_text(new))}")


@params.command("diff")
@click.argument("a", type=click.Path(dir_okay=False))
@click.argument("b", type=click.Path(dir_okay=False))
@click.option("--exit-code", is_flag=True, help="Exit with 1 when the files differ (like git diff --exit-code).")
@output_option
@handle_errors
def diff(a: str, b: str, exit_code: bool, output: str) -> None:
    """Compare two parameter files by section and key (not as text).

    Lines are '- KEY: OLD' (only in A), '+ KEY: NEW' (only in B) and
    '~ KEY: OLD -> NEW'.  List records are compared by their index.

    \b
    Examples:
      p2cfg params diff params/p3dx-sh.yaml params/p3at-sh.yaml
      p2cfg params diff old/Rover.yaml new/Rover.yaml -o json
      p2cfg params diff factory.rop tuned.rop
    """
    from p2cfg import layering
    from p2cfg.text import safe

    da = _data(a)
    db = _data(b)
    _note_kinds(a, da, b, db)
    changes = layering.semantic_diff(da, db)
    if output == "json":
        echo_json(_jsonable([{"op": {"-": "removed", "+": "added", "~": "changed"}[op], "key": k, "a": x, "b": y}
                             for op, k, x, y in changes]))
    else:
        for op, k, x, y in changes:
            if op == "-":
                click.echo(f"- {safe(k)}: {safe(_value_text(x))}")
            elif op == "+":
                click.echo(f"+ {safe(k)}: {safe(_value_text(y))}")
            else:
                click.echo(f"~ {safe(k)}: {safe(_value_text(x))} -> {safe(_value_text(y))}")
    if exit_code and changes:
        sys.exit(1)


def _note_kinds(a: str, da: Any, b: str, db: Any) -> None:
    """A note (stderr) when A and B are different kinds of file: their keys differ, so the
    diff is all removals and additions."""
    from p2cfg.text import safe

    def kind(path: str, data: Any) -> str:
        if path.lower().endswith(".rop"):
            return ".rop"
        found = data.get("kind") if isinstance(data, dict) else None
        return safe(found) if isinstance(found, str) else "(no kind)"

    ka, kb = kind(a, da), kind(b, db)
    if ka == kb:
        return
    hint = ""
    if {ka, kb} == {".rop", "flash-image"}:
        rop, image = (a, b) if ka == ".rop" else (b, a)
        hint = (f"; to compare the values, convert one first (p2cfg robot convert {safe(rop)} "
                "OUT.flash.yaml) and compare the two images")
    get_app().info(f"note: {safe(a)} is a {ka} file and {safe(b)} a {kb} file: their keys differ, "
                   f"so keys show as removed or added{hint}")


@params.command("plot")
@click.argument("files", nargs=-1, required=True, type=click.Path(dir_okay=False), metavar="FILE...")
@click.option("--compare", multiple=True, type=click.Path(dir_okay=False), metavar="FILE",
              help="A second robot to overlay in another colour; repeat it to layer several files.")
@click.option("--svg", "svg_path", type=click.Path(dir_okay=False), default=None, metavar="PATH",
              help="Write the drawing to PATH (atomically; '-' is stdout, as without --svg).")
@click.option("--check", is_flag=True,
              help="Report geometric oddities with file:line (hints: the exit code stays 0).")
@click.option("--force", is_flag=True, help="Replace PATH even when it is read-only.")
@output_option
@handle_errors
def plot(files: tuple[str, ...], compare: tuple[str, ...], svg_path: str | None, check: bool,
         force: bool, output: str) -> None:
    """Draw the robot the files describe: a top view, to scale, front up (SVG).

    FILE... are layered as ARIA layers them (a type file, then name files):
    the footprint (RobotWidth, RobotLength front/rear, RobotRadius dashed),
    each SonarUnit as a numbered beam, bumpers, IRUnits and each laser with
    its field of view (dashed when LaserAutoConnect is false).  Hover an
    element in a browser to see its values and the file:line they came from.

    With --check, print oddities instead of the drawing: a sonar inside the
    footprint facing inward, two sonars at one position and heading, a laser
    outside the footprint by more than its own size, SonarNum or IRNum not
    matching the entries, a value that cannot be drawn (not a finite number,
    beyond 100 m, a size not above 0: it is drawn as an earlier file's value
    or a default).  Only parameter files (robot-type, robot-name) are read.

    \b
    Examples:
      p2cfg params plot params/p3dx-sh.yaml --svg p3dx-sh.svg
      p2cfg params plot params/p3dx-sh.yaml my/Rover.yaml > rover.svg
      p2cfg params plot params/p3dx-sh.yaml --compare params/p3at-sh.yaml --svg cmp.svg
      p2cfg params plot --check params/powerbot.yaml
      p2cfg params plot --check params/*.yaml -o json
    """
    from p2cfg.params.plot import plot as draw
    from p2cfg.text import safe

    if svg_path == "-" and (output == "json" or check):
        raise click.UsageError("--svg - writes the drawing to stdout, as do -o json and --check; "
                               "give --svg a file name")

    def read(f: str) -> Any:
        return _read(f, params_only=True)

    result = draw([read(f) for f in files], [read(f) for f in compare], svg_path=svg_path, force=force,
                  with_checks=check)
    app = get_app()
    for note in result.notes:
        app.info(f"note: {safe(note)}")
    if svg_path not in (None, "-"):
        app.info(f"wrote {safe(svg_path)}")
    if output == "json":
        echo_json(_jsonable({"ok": True, "robots": result.summary(), "written": result.written,
                             "warnings": [f.to_dict() for f in result.findings] if check else None,
                             "svg": result.svg if svg_path is None and not check else None}))
    elif check:
        for finding in result.findings:
            click.echo(safe(str(finding)))
        if not result.findings:
            click.echo("no geometric oddities found")
    elif svg_path is None:
        click.echo(result.svg, nl=False)
