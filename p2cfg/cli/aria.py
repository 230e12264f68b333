"""``p2cfg aria import|export``: convert between ARIA ``.p`` files and p2cfg YAML."""

from __future__ import annotations

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, outcome, output_option


@click.group()
def aria() -> None:
    """Import and export ARIA .p robot parameter files.

    \b
    Examples:
      p2cfg aria import /usr/local/Aria/params/p3dx-sh.p --to params/
      p2cfg aria export params/p3dx-sh.yaml --to /usr/local/Aria/params/
    """


def _run(convert, files: tuple[str, ...], to: str, output: str, **kwargs) -> None:
    from p2cfg.errors import P2cfgError
    from p2cfg.text import safe

    app = get_app()
    done = []
    failures = 0
    last_error: P2cfgError | None = None
    for f in files:
        try:
            result = convert(f, to, **kwargs)
        except P2cfgError as exc:
            failures += 1
            last_error = exc
            if output == "json":
                done.append({"source": f, "error": str(exc)})
            else:
                click.echo(f"p2cfg: error: {safe(str(exc))}", err=True)
                if exc.hint:
                    click.echo(f"  hint: {safe(exc.hint)}", err=True)
            continue
        if output == "json":
            done.append(
                {
                    "source": result.source,
                    "target": result.target,
                    "status": result.status,
                    "kind": result.kind,
                    "warnings": result.warnings,
                }
            )
        else:
            for w in result.warnings:
                app.info(f"warning: {safe(w)}")
            click.echo(f"{result.status}: {safe(result.target)} ({result.kind})")
    if output == "json":
        echo_json({"files": done, "failed": failures,
                   **outcome(not failures, last_error.code if last_error else "",
                             f"{failures} of {len(files)} files failed",
                             last_error.exit_code if last_error else 1)})
    if failures:
        raise SystemExit(last_error.exit_code if last_error else 1)


@aria.command("import")
@click.argument("files", nargs=-1, required=True, metavar="FILE.p...")
@click.option("--to", "to", required=True, metavar="DIR", help="Directory to write FILE.yaml into.")
@click.option(
    "--kind",
    type=click.Choice(["auto", "robot-type", "robot-name"]),
    default="auto",
    show_default=True,
    help="File kind to write: auto = robot-type for a complete file, robot-name for a partial one.",
)
@click.option("--force", is_flag=True, help="Replace an existing YAML file that differs, even a read-only one.")
@output_option
@handle_errors
def import_cmd(files: tuple[str, ...], to: str, kind: str, force: bool, output: str) -> None:
    """Convert ARIA .p files into p2cfg YAML parameter files (DIR/<stem>.yaml).

    Reads every ARIA layout (including 2.9.x files and hand-edited ones).
    Lines ARIA would ignore are reported as warnings on stderr; lines ARIA
    would reject stop that file with an error naming the line.  Files are
    written atomically; an existing file with other content is left alone
    unless --force is given, and an identical one is reported "unchanged".

    \b
    Examples:
      p2cfg aria import /usr/local/Aria/params/p3dx-sh.p --to params/
      p2cfg aria import old/*.p --to params/ --force
      p2cfg aria import Rover.p --to params/ --kind robot-name -o json

    Exit codes: 0 all converted, 1 a file could not be read or written.
    """
    from p2cfg.params.aria import import_file

    _run(import_file, files, to, output, kind=None if kind == "auto" else kind, force=force)


@aria.command("export")
@click.argument("files", nargs=-1, required=True, metavar="FILE.yaml...")
@click.option("--to", "to", required=True, metavar="DIR", help="Directory to write FILE.p into.")
@click.option("--force", is_flag=True, help="Replace an existing .p file that differs, even a read-only one.")
@output_option
@handle_errors
def export_cmd(files: tuple[str, ...], to: str, force: bool, output: str) -> None:
    """Convert p2cfg YAML parameter files into ARIA .p files (DIR/<stem>.p).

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

    _run(export_file, files, to, output, force=force)
