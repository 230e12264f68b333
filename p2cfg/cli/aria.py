"""``p2cfg aria import|export``: convert between ARIA ``.p`` files and p2cfg YAML."""

from __future__ import annotations

import click

from p2cfg.cli._context import (
    echo_json,
    error_document,
    get_app,
    handle_errors,
    outcome,
    output_option,
)


@click.group()
def aria() -> None:
    """Import and export ARIA .p robot parameter files.

    \b
    Examples:
      p2cfg aria import /usr/local/Aria/params/p3dx-sh.p --to params/
      p2cfg aria import /usr/local/Aria/params --to params/
      p2cfg aria export params/p3dx-sh.yaml --to /usr/local/Aria/params/
    """


def _run(convert, files: tuple[str, ...], to: str, output: str, suffix: str, **kwargs) -> None:
    from p2cfg.params.aria import convert_all, expand_sources

    sources, is_batch = expand_sources(files, suffix)
    batch = convert_all(convert, sources, to, **kwargs)
    if batch.created and output != "json":
        from p2cfg.text import safe

        click.echo(f"created directory {safe(to)}")
    if output == "json":
        _render_json(batch)
    else:
        _render_text(batch, detail=not is_batch or get_app().verbosity >= 1, summary=is_batch)
    failed = batch.failed
    if failed:
        raise SystemExit(failed[-1][1].exit_code)


def _render_json(batch) -> None:
    from p2cfg.params.aria import Converted
    from p2cfg.text import safe

    files = []
    for source, item in batch.items:
        if isinstance(item, Converted):
            files.append(
                {
                    "source": item.source,
                    "target": item.target,
                    "status": item.status,
                    "kind": item.kind,
                    "warnings": item.warnings,
                }
            )
        else:
            files.append({"source": source, "error": error_document(
                item.code, safe(str(item)), item.exit_code, safe(item.hint))["error"]})
    failed = batch.failed
    last = failed[-1][1] if failed else None
    echo_json({"files": files, "failed": len(failed), "summary": batch.summary(), "created": batch.created,
               **outcome(not failed, last.code if last else "",
                         f"{len(failed)} of {len(batch.items)} files failed",
                         last.exit_code if last else 1)})


def _render_text(batch, *, detail: bool, summary: bool) -> None:
    """A line per file and its warnings (``detail``), errors always, then the summary."""
    from p2cfg.params.aria import Converted
    from p2cfg.text import safe

    app = get_app()
    for _, item in batch.items:
        if not isinstance(item, Converted):
            click.echo(f"p2cfg: error: {safe(str(item))}", err=True)
            if item.hint:
                click.echo(f"  hint: {safe(item.hint)}", err=True)
        elif detail:
            for w in item.warnings:
                app.info(f"warning: {safe(w)}")
            click.echo(f"{item.status}: {safe(item.target)} ({item.kind})")
    if summary:
        for line in batch.summary_lines():
            click.echo(safe(line))
        if not detail and any(c.warnings for c in batch.done):
            app.info("(p2cfg -v aria ... lists every file and its warnings)")


@aria.command("import")
@click.argument("files", nargs=-1, required=True, metavar="FILE.p|DIR...")
@click.option("--to", "to", required=True, metavar="DIR",
              help="Directory to write FILE.yaml into (created if missing; the output says so).")
@click.option(
    "--kind",
    type=click.Choice(["auto", "robot-type", "robot-name"]),
    default="auto",
    show_default=True,
    help="File kind to write: auto = robot-type for the file ARIA loads for a subclass (stem = a known subclass or the file's own Subclass), robot-name otherwise.",
)
@click.option("--force", is_flag=True, help="Replace an existing YAML file that differs, even a read-only one.")
@output_option
@handle_errors
def import_cmd(files: tuple[str, ...], to: str, kind: str, force: bool, output: str) -> None:
    """Convert ARIA .p files into p2cfg YAML parameter files (DIR/<stem>.yaml).

    A directory stands for all its .p files.  Reads every ARIA layout
    (including 2.9.x files and hand-edited ones).  Kind as ARIA loads the
    file: one whose stem is a subclass ARIA knows, or equals its own
    Subclass, is a robot-type file, and the keys it lacks (an older ARIA
    release's file) take ARIA's built-in defaults; any other file is a robot
    name's file.  Lines ARIA would ignore are reported as warnings on
    stderr; lines ARIA would reject stop that file with an error naming the
    line; a file with no parameter lines at all (empty, or only comments)
    is refused.  Several files (or a directory) print one summary; p2cfg -v shows
    every file and warning.  Files are written atomically; an existing file
    with other content is left alone unless --force is given, and an
    identical one is reported "unchanged".

    \b
    Examples:
      p2cfg aria import /usr/local/Aria/params/p3dx-sh.p --to params/
      p2cfg aria import /usr/local/Aria/params --to params/
      p2cfg -v aria import old/*.p --to params/ --force
      p2cfg aria import Rover.p --to params/ --kind robot-name -o json

    Exit codes: 0 all converted, 1 a file could not be read or written.
    """
    from p2cfg.params.aria import import_file

    _run(import_file, files, to, output, ".p", kind=None if kind == "auto" else kind, force=force)


@aria.command("export")
@click.argument("files", nargs=-1, required=True, metavar="FILE.yaml|DIR...")
@click.option("--to", "to", required=True, metavar="DIR",
              help="Directory to write FILE.p into (created if missing; the output says so).")
@click.option("--force", is_flag=True, help="Replace an existing .p file that differs, even a read-only one.")
@output_option
@handle_errors
def export_cmd(files: tuple[str, ...], to: str, force: bool, output: str) -> None:
    """Convert p2cfg YAML parameter files into ARIA .p files (DIR/<stem>.p).

    A directory stands for all its .yaml files; several files print one
    summary (p2cfg -v shows each).
    The output has the layout of ARIA's own writer, so exporting an imported
    ARIA file gives the same bytes back.  Each file is checked against its
    schema first.  Files are written atomically; an existing file with other
    content is left alone unless --force is given.

    \b
    Examples:
      p2cfg aria export params/p3dx-sh.yaml --to /usr/local/Aria/params/
      p2cfg aria export params/*.yaml --to out/ --force -o json

    Exit codes: 0 all converted, 1 a file was invalid or could not be written.
    """
    from p2cfg.params.aria import export_file

    _run(export_file, files, to, output, ".yaml", force=force)
