"""``p2cfg calibrate``: guided odometry calibration (TicksMM, DriftFactor, RevCount, gyro)."""

from __future__ import annotations

import sys
from typing import Any

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, output_option


def _ask(prompt: str) -> str:
    """One line from stdin after the prompt (on stderr); '' at end of input."""
    click.echo(prompt, err=True, nl=False)
    line = sys.stdin.readline()
    if not line or not sys.stdin.isatty():  # a pipe: show what was read, so the log reads right
        click.echo(line.strip(), err=True)
    return line.strip()


@click.command("calibrate")
@click.argument("steps", nargs=-1, required=True, metavar="STEP...",
                type=click.Choice(["ticks", "drift", "revcount", "gyro", "check"]))
@click.option("--allow-motion", is_flag=True,
              help="Let the robot drive.  Nothing moves without it.")
@click.option("--distance", type=int, default=None, metavar="MM",
              help="Length of a straight run (ticks, drift, check); default 3000.")
@click.option("--turns", type=int, default=None, metavar="N",
              help="Whole turns in place (revcount, gyro; check turns instead of driving); default 1.")
@click.option("--runs", type=int, default=1, show_default=True, metavar="N",
              help="Repeat each run N times and average the measurements.")
@click.option("--max-speed", type=int, default=250, show_default=True, metavar="MM/S",
              help="Cap the translational speed (TransVelMax) during runs.")
@click.option("--max-turn-speed", type=int, default=40, show_default=True, metavar="DEG/S",
              help="Cap the rotational speed (RotVelMax) during turns.")
@click.option("--image", "image", default=None, metavar="FILE", type=click.Path(dir_okay=False),
              help="FLASH image (YAML, or a vendor .rop file) holding the values calibrated "
                   "so far: they are pushed before the first run, and each new value is written "
                   "there (one-line diff; a .rop also gets the vendor step).")
@click.option("--track", type=float, default=None, metavar="MM",
              help="Wheel track for the drift formula; default 2 / DiffConvFactor of the "
                   "robot's parameter file.")
@click.option("--drift-sign", type=click.Choice(["+1", "-1"]), default="+1", show_default=True,
              help="Sign convention of DriftFactor: +1 when a larger value makes the left wheel "
                   "count more.  Not documented for real firmware: see docs/calibration.md.")
@output_option
@handle_errors
def calibrate(steps: tuple[str, ...], allow_motion: bool, distance: int | None, turns: int | None,
              runs: int, max_speed: int, max_turn_speed: int, image: str | None,
              track: float | None, drift_sign: str, output: str) -> None:
    """Calibrate odometry by driving the robot and asking for tape-measure results.

    Steps, in the manual's order: drift (DriftFactor), ticks (TicksMM) and
    revcount (RevCount) with the gyro off, then gyro (GyroCCW, GyroCW) where
    the robot has a firmware gyro (GyroType 2-4).  check drives one straight
    run (or, with --turns, one turn counter-clockwise) with the current
    values and reports what the robot believes it did.  Several steps run in
    one connection, in the order given.

    Each step says what it will do and the room it needs, drives slowly,
    stops, reports the robot's odometry and asks on one line (containing
    "measured", read from standard input, so a pipe works) for the distance
    travelled (mm), the lateral offset at the end (mm, left positive) or the
    angle turned (degrees).  The new value is a proportional update, an
    engineering choice and not a vendor rule: TicksMM, RevCount, GyroCCW and
    GyroCW become old x reported / measured; DriftFactor comes from the arc
    the wheel difference drives (docs/calibration.md).  It is pushed as a
    working value, verified by reading CONFIG back, and written to --image.

    Working values do not survive a reset: the summary lists the new FLASH
    values, the vendor tool that saves them, and the parameter file's
    client-side factors that must agree.  Ctrl-C, a lost link, a stall or a
    bumper hit stops the robot at once (E_STOP, STOP) and restores the working
    values from before the step.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 calibrate drift --allow-motion --distance 3000
      p2cfg --port /dev/ttyUSB0 calibrate ticks --allow-motion --image Rover.flash.yaml
      p2cfg --port /dev/ttyUSB0 calibrate gyro --allow-motion --image rover.rop
      p2cfg --port /dev/ttyUSB0 calibrate revcount --allow-motion --turns 2 --runs 3
      p2cfg --port /dev/ttyUSB0 calibrate check --allow-motion --turns 1
      echo 2043 | p2cfg --port /dev/ttyUSB0 calibrate ticks --allow-motion -o json

    Exit codes: 0 calibrated, 1 refused (range, measurement) or not verified,
    2 usage (no --allow-motion), 3 robot or link problem (no answer, lost
    link, stall, bumper), 130 Ctrl-C.
    """
    from p2cfg.calibrate import Settings, check_request

    app = get_app()
    settings = Settings(
        distance=distance or 3000, turns=turns or 1, runs=runs, max_speed=max_speed,
        max_turn_speed=max_turn_speed, drift_sign=int(drift_sign), track=track, image=image,
        allow_motion=allow_motion, check_turn=turns is not None and distance is None,
    )
    if not allow_motion:
        raise click.UsageError("calibration drives the robot: nothing moves without --allow-motion "
                               "(clear the room the step needs first)")
    check_request(list(steps), settings)
    report = _run(app, list(steps), settings)
    if output == "json":
        echo_json({"ok": True, **report.as_dict()})
    else:
        _render(report)


def _run(app: Any, steps: list[str], settings: Any) -> Any:
    from p2cfg.calibrate import calibrate as run
    from p2cfg.text import safe

    def say(text: str) -> None:
        click.echo(safe(text), err=True)

    return run(app.port_url, steps, settings, ask=_ask, say=say, baud_rates=app.baud_rates(),
               timeout=app.timeout, trace=app.trace_writer())


def _render(report: Any) -> None:
    from p2cfg.text import safe

    if report.image_start:
        click.echo(f"pushed first from {safe(report.image)}: {', '.join(report.image_start)}")
    for step in report.steps:
        for n, run in enumerate(step.runs, 1):
            measured = "" if run.measured is None else f", measured {run.measured:g}"
            lateral = f", lateral {run.lateral:.1f} mm" if "straight" in step.what else ""
            click.echo(f"{step.step}: run {n}: reported {run.reported:.1f}{lateral}{measured}")
        for name, (old, new) in step.values.items():
            click.echo(f"{step.step}: {name} {old} -> {new} (working value, verified; {step.formula})")
        for line in step.image_diff:
            click.echo(f"  {safe(line)}")
    if report.flash_values:
        values = ", ".join(f"{k} {v}" for k, v in report.flash_values.items())
        click.echo(f"new FLASH values: {values}")
        if report.simulator:
            image = safe(report.image) if report.image else "FILE (write them there with --image)"
            click.echo(f"this is p2cfg's simulator: boot it with them from sim://MODEL?flash={image}")
        else:
            click.echo(f"to make them permanent: enter them in FLASH with {safe(report.vendor_step)}")
        click.echo("until then they are working values: a reset (and on most firmware a "
                   "disconnect) brings back the FLASH values")
    if report.image_vendor_step:
        click.echo(report.image_vendor_step)
    if report.client_factors:
        factors = ", ".join(f"{k} {v:g}" for k, v in report.client_factors.items())
        click.echo(f"client side (parameter file): {factors}")
    for note in report.factor_notes:
        click.echo(f"  {safe(note)}")
