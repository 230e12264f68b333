"""``p2cfg ros check``: hand-written URDF, xacro and Nav2 files against the parameter files."""

from __future__ import annotations

import sys
from typing import Any

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, outcome


class _ParamsCommand(click.Command):
    """``--params A B C`` takes every argument after it up to the next option (click's
    options take one value each: each becomes ``--params A --params B ...``)."""

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        out: list[str] = []
        taking = False
        for arg in args:
            if arg == "--":
                taking = False
            elif arg == "--params":
                taking = True
                continue
            elif arg.startswith("-") and arg != "-":
                taking = False
            elif taking:
                out += ["--params", arg]
                continue
            out.append(arg)
        return super().parse_args(ctx, out)


@click.command("check", cls=_ParamsCommand)
@click.argument("descriptions", nargs=-1, required=True, metavar="DESCRIPTION...",
                type=click.Path(dir_okay=False))
@click.option("--params", "params", multiple=True, required=True, metavar="INPUT...",
              help="The parameter files (a type file, then name files, layered as ARIA does), or "
                   "first a subclass name looked up as 'p2cfg lookup' does.")
@click.option("--params-dir", metavar="DIR", type=click.Path(file_okay=False),
              help="Where a subclass name is looked up.  Default: $P2CFG_PARAMS, else the shipped one.")
@click.option("--tolerance-mm", type=click.FloatRange(min=0, max=10_000), default=10.0,
              show_default=True, metavar="N", help="How far a position may be off.")
@click.option("--tolerance-deg", type=click.FloatRange(min=0, max=180), default=2.0,
              show_default=True, metavar="N", help="How far an orientation may be off.")
@click.option("--frame", "frames", multiple=True, metavar="ARIANAME=FRAME",
              help="Check the description's FRAME as ARIA's laser, laser_2, ..., sonar_N "
                   "(repeatable): --frame laser=laser_frame.")
@click.option("--wheel-separation", type=click.FloatRange(min=0, min_open=True), metavar="M",
              help="The measured wheel separation (a difference is a mismatch).  Default: "
                   "2/DiffConvFactor mm, derived (a difference is a note).")
@click.option("--xacro-arg", "xacro_args", multiple=True, metavar="NAME:=VALUE",
              help="A value for the xacro files' $(arg NAME) (repeatable), as xacro takes it.")
@click.option("-o", "--output", "--format", "output", type=click.Choice(["text", "json", "github"]),
              default="text", show_default=True,
              help="text for people, json for scripts, github for annotations on the "
                   "description files' lines.")
@handle_errors
def check(descriptions: tuple[str, ...], params: tuple[str, ...], params_dir: str | None,
          tolerance_mm: float, tolerance_deg: float, frames: tuple[str, ...],
          wheel_separation: float | None, xacro_args: tuple[str, ...], output: str) -> None:
    """Check URDF, xacro and Nav2 YAML files against the parameter files.

    Each laser frame (laser, laser_2, ..., or the frame --frame names) is
    compared with LaserX/Y/Z, LaserTh and LaserFlipped (roll pi: a flipped
    laser turned by yaw pi is a mismatch); each sonar_N frame with SonarUnit N;
    the wheel joints with their sides (left at +y) and separation (with
    --wheel-separation M; without it, with the derived 2/DiffConvFactor, and
    then a difference is a note, not a mismatch: a derivation is not a
    measurement; give --wheel-separation to compare strictly; the
    description's own separations must still agree); each footprint and
    robot_radius with ARIA's rectangle and RobotRadius.  Poses are computed in
    base_link through the joint tree; heights from base_footprint when there
    is one.  What ARIA's files do not give (sonar
    height, laser height when LaserZ is 0, wheel radius) is not compared, and
    said so.  xacro files need the xacro package (pip install 'p2cfg[ros]').

    One line per mismatch: the description's file:line and value, the
    parameter file's line and value, in metres/radians and mm/degrees.
    Notes and what was not compared go to stderr (-o json: "notes" and
    "not_compared"; --format github: each note a ::notice).
    --params takes every argument after it up to the next option: give the
    DESCRIPTION files first.

    \b
    Examples:
      p2cfg ros urdf p3dx-sh --out p3dx.urdf
      p2cfg ros nav2 p3dx-sh --out nav2_p3dx.yaml
      p2cfg ros check p3dx.urdf nav2_p3dx.yaml --params params/p3dx-sh.yaml
      p2cfg ros check robot.urdf --params p3dx-sh-lms1xx -o json       # exit 1: a mismatch
      p2cfg ros check p3dx.urdf --params powerbot-sh --format github   # exit 1: in a CI job

    Exit codes: 0 they agree, 1 any mismatch, 2 usage (a bad option, a file
    that does not read, a broken URDF tree, xacro not installed).
    """
    from p2cfg.ros.compare import check as run_check

    result = run_check(list(descriptions), list(params), tolerance_mm=tolerance_mm,
                       tolerance_deg=tolerance_deg, frames=list(frames),
                       wheel_separation=wheel_separation, params_dir=params_dir,
                       xacro_args=list(xacro_args))
    {"json": _json, "github": _github}.get(output, _text)(result)
    if not result.ok:
        sys.exit(1)


def _summary(result: Any) -> str:
    n = len(result.mismatches)
    files = ", ".join(result.descriptions)
    if not n:
        return (f"ok: {files} agree with {result.robot} within {result.tolerance_mm:g} mm and "
                f"{result.tolerance_deg:g} deg ({len(result.compared)} compared)")
    return f"{n} mismatch{'es' if n != 1 else ''}: {files} against {result.robot}"


def _side_notes(result: Any) -> None:
    from p2cfg.text import safe

    app = get_app()
    for line in result.not_compared:
        app.info(f"not compared: {safe(line)}")
    for line in result.notes:
        app.info(f"note: {safe(line)}")


def _text(result: Any) -> None:
    from p2cfg.text import safe

    for mismatch in result.mismatches:
        click.echo(safe(str(mismatch)))
    _side_notes(result)
    click.echo(safe(_summary(result)))


def _json(result: Any) -> None:
    n = len(result.mismatches)
    echo_json({**result.to_dict(), **outcome(result.ok, "mismatch", f"{n} mismatches", 1)})


def _github(result: Any) -> None:
    from p2cfg.text import safe
    from p2cfg.validation.report import _gh_data, _gh_prop

    app = get_app()
    for line in result.not_compared:
        app.info(f"not compared: {safe(line)}")
    for line in result.notes:
        click.echo(f"::notice title=ros check::{_gh_data(safe(line))}")
    for m in result.mismatches:
        line = f",line={m.where.line}" if m.where.line else ""
        message = m.text if m.where.line else str(m)
        click.echo(f"::error file={_gh_prop(safe(m.where.file))}{line},title=ros check::"
                   f"{_gh_data(safe(message))}")
    click.echo(safe(_summary(result)))
