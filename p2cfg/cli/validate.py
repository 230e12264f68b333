"""``p2cfg validate``: check parameter files and FLASH images, for people and CI."""

from __future__ import annotations

import os
import sys

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, outcome


@click.command("validate")
@click.argument("paths", nargs=-1, required=True, type=click.Path(), metavar="PATH...")
@click.option(
    "--schema",
    "schema_file",
    type=click.Path(dir_okay=False),
    metavar="FILE",
    help="Check every file against this JSON Schema instead of schemas/<kind>.schema.json.",
)
@click.option(
    "--format",
    "-f",
    "fmt",
    type=click.Choice(["text", "json", "github"]),
    default="text",
    show_default=True,
    help="text for people, json for scripts, github for GitHub Actions annotations.",
)
@click.option("-o", "--output", "output", type=click.Choice(["text", "json"]), default=None,
              help="Same as --format text|json.")
@click.option("-q", "--quiet", is_flag=True, help="Print only the problems (no summary line).")
@click.option("-j", "--jobs", type=click.IntRange(min=1, max=64), default=None, metavar="N",
              help="Processes to use for large batches (default: every core).")
@handle_errors
def validate(
    paths: tuple[str, ...],
    schema_file: str | None,
    fmt: str,
    output: str | None,
    quiet: bool,
    jobs: int | None,
) -> None:
    """Validate parameter files (and FLASH images) against their schemas.

    Each PATH is a file or a directory (searched recursively for *.yaml and
    *.yml).  The schema is picked per file by its `kind` key
    (schemas/<kind>.schema.json), unless --schema is given.  Besides the
    schema, it reports YAML syntax errors, duplicate keys, ambiguous unquoted
    scalars (yes/no/on/off, 017, 1_000 ...), empty, binary and non-UTF-8
    files, aliases, and two override files for the same robot.  Two FLASH
    images (.flash.yaml or .rop) for one robot are a warning: a dated backup
    is normal, and the fleet file says which image a robot uses.

    Every problem is printed once, as FILE:LINE:COL: KEY: message.

    \b
    Examples:
      p2cfg validate params/
      p2cfg validate my-robots/Rover.yaml my-robots/Scout.yaml
      p2cfg validate --format github params/        # annotations in GitHub Actions
      p2cfg validate -f json params/ | jq .problems
      p2cfg validate --schema my.schema.json data/

    Exit status: 0 when everything is valid, 1 when anything is not.
    """
    from p2cfg.api import validate as run_validate
    from p2cfg.validation import report as render

    if output is not None:
        fmt = output
    if "-" in paths:
        from p2cfg.errors import ArgumentError

        raise ArgumentError("'-': validate checks files and directories, not standard input",
                            hint="save the input to a file first (... > robot.yaml); a file named '-' is ./-")
    app = get_app()
    quiet = quiet or app.verbosity < 0
    problems = run_validate(paths, schema=schema_file, jobs=jobs)
    assert problems.report is not None
    result = problems.report
    if fmt == "json":
        n = sum(1 for r in result.results if any(p.severity == "error" for p in r.problems))
        echo_json({**render.as_json(result),
                   **outcome(result.ok, "invalid", f"{n} of {result.files_checked} files are invalid")})
    elif fmt == "github":
        for line in render.github_lines(result):
            click.echo(line)
    else:
        color = sys.stdout.isatty() and not os.environ.get("NO_COLOR")
        for line in render.text_lines(result, quiet=quiet, color=color):
            click.echo(line, color=color)
    if not result.ok:
        sys.exit(1)
