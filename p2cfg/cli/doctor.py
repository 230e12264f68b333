"""``p2cfg doctor``: is this robot healthy, and does its configuration match its hardware?"""

from __future__ import annotations

import sys

import click

from p2cfg.cli._context import echo_json, emit_error_json, get_app, handle_errors


@click.command("doctor")
@click.option("--seconds", "-s", type=click.FloatRange(0.1, 600), default=None, metavar="S",
              help="How long to watch the SIPs (default: long enough for every sonar disc to "
              "fire twice at the robot's SonarCycle, at least 1 s).")
@click.option("--image", type=click.Path(dir_okay=False), default=None, metavar="FILE",
              help="The robot's FLASH image (YAML or .rop): BattConv, ping sequences, "
              "InvertBumps, and the values CONFIG should still have.")
@click.option("--params-dir", type=click.Path(file_okay=False), default=None, metavar="DIR",
              help="Where the robot's parameter files are (default: $P2CFG_PARAMS, else the "
              "shipped ones).")
@click.option("--allow-motion", is_flag=True,
              help="Also run the checks that drive the robot a short way (encoders, stall "
              "under motion); says what will move and how far first.")
@click.option("--format", "-f", "fmt", type=click.Choice(["text", "json", "github"]),
              default="text", show_default=True,
              help="text for people, json for scripts, github for GitHub Actions annotations.")
@click.option("-o", "--output", type=click.Choice(["text", "json"]), default=None,
              help="Same as --format text|json.")
@handle_errors
def doctor(seconds: float | None, image: str | None, params_dir: str | None,
           allow_motion: bool, fmt: str, output: str | None) -> None:
    """Check the robot's health and configuration from its own data, without moving it.

    Connects to --port, watches the SIPs for --seconds and prints one line per
    check: link, battery, motors, estop, stall, bumpers, sonar, gyro,
    temperature, faults, config (and, with --allow-motion, encoders and
    stall-motion).  Each is ok, warn, fail or "not reported" (a field this
    firmware does not send is never ok); a check that is not ok is followed
    by its evidence (field, value, threshold and where the threshold came
    from: CONFIG, FLASH image, parameter file, built-in) and a hint; -v shows
    the evidence of every check.  Without --allow-motion no motion command
    is sent.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 doctor
      p2cfg --port 'sim://p3dx-sh' doctor -o json
      p2cfg --port 'sim://p3dx-sh?name=Rover' doctor --seconds 2 --format github
      p2cfg -v --port /dev/ttyUSB0 doctor --image Rover.flash.yaml
      p2cfg --port /dev/ttyUSB0 doctor --allow-motion   # drives 200 mm forward

    Exit codes: 0 no check failed, 1 a check failed, 2 usage, 3 the robot
    could not be reached.
    """
    from p2cfg.cli.calibrate import Signalled, _signals_stop
    from p2cfg.doctor import render, run

    if output is not None:
        fmt = output
    app = get_app()
    try:
        with _signals_stop():  # SIGTERM/SIGHUP take Ctrl-C's way: stop, restore, CLOSE
            report = run(app.port_url, seconds=seconds, image=image, params_dir=params_dir,
                         allow_motion=allow_motion, baud_rates=app.baud_rates(),
                         timeout=app.timeout, trace=app.trace_writer(), log=app.debug,
                         say=app.info)
    except Signalled as exc:
        click.echo(f"p2cfg: terminated ({exc})", err=True)
        emit_error_json("terminated", f"terminated ({exc})", 128 + exc.number)
        sys.exit(128 + exc.number)
    if fmt == "json":
        echo_json(render.json_document(report))
    else:
        lines = (render.github_lines(report) if fmt == "github"
                 else render.text_lines(report, verbose=app.verbosity >= 1))
        for line in lines:
            click.echo(line)
    if not report.ok:
        sys.exit(report.exit_code())
