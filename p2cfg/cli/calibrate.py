"""``p2cfg calibrate``: guided odometry calibration (TicksMM, DriftFactor, RevCount, gyro)."""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Iterator
from typing import Any

import click

from p2cfg.cli._context import (
    echo_json,
    emit_error_json,
    error_document,
    get_app,
    handle_errors,
    output_option,
)


def _stdin_is_terminal() -> bool:
    return sys.stdin.isatty()


def _stderr_is_terminal() -> bool:
    return sys.stderr.isatty()


def _prompt_stream() -> Any:
    """Where a person at the terminal sees a prompt: stderr if it is the terminal, else the
    terminal itself (/dev/tty), else stdout if that is one; None when there is none."""
    if _stderr_is_terminal():
        return sys.stderr
    try:
        return open("/dev/tty", "w", encoding="utf-8")  # noqa: SIM115 - kept for the session
    except OSError:
        return sys.stdout if sys.stdout.isatty() else None


def _flush_typed_ahead() -> None:
    """Drop what was typed before the prompt (a stray Enter must not start the next drive)."""
    try:
        import termios

        termios.tcflush(sys.stdin.fileno(), termios.TCIFLUSH)
    except (ImportError, OSError, ValueError, AttributeError):
        pass  # not a terminal (or no termios): nothing typed ahead to drop


class Signalled(KeyboardInterrupt):
    """SIGTERM or SIGHUP during a calibration: stopped like Ctrl-C, exit 128 + the signal."""

    def __init__(self, name: str, number: int) -> None:
        super().__init__(name)
        self.number = number


@contextlib.contextmanager
def _signals_stop() -> Iterator[None]:
    """SIGTERM and SIGHUP take Ctrl-C's way out (stop, restore, CLOSE) while calibrating."""
    import signal

    fired: list[int] = []

    def handler(number: int, _frame: Any) -> None:
        if not fired:  # once: a second signal must not cut the stop, the restore or CLOSE
            fired.append(number)
            raise Signalled(signal.Signals(number).name, number)

    old = {}
    for name in ("SIGTERM", "SIGHUP"):
        if hasattr(signal, name):
            old[getattr(signal, name)] = signal.signal(getattr(signal, name), handler)
    try:
        yield
    finally:
        for number, previous in old.items():
            signal.signal(number, previous)


class _Ascii(click.ParamType):
    """A number option written in ASCII digits (int() also takes Arabic-Indic ones: refused)."""

    def __init__(self, base: click.ParamType) -> None:
        self.base = base
        self.name = base.name

    def convert(self, value: Any, param: Any, ctx: Any) -> Any:
        if isinstance(value, str) and not value.isascii():
            self.fail(f"{value!r} is not a number in ASCII digits (0-9)", param, ctx)
        return self.base.convert(value, param, ctx)


INT, FLOAT = _Ascii(click.INT), _Ascii(click.FLOAT)


@click.command("calibrate")
@click.argument("steps", nargs=-1, required=True, metavar="STEP...",
                type=click.Choice(["ticks", "drift", "revcount", "gyro", "check"]))
@click.option("--allow-motion", is_flag=True,
              help="Let the robot drive.  Nothing moves without it.")
@click.option("--distance", type=INT, default=None, metavar="MM",
              help="Length of a straight run (ticks, drift, check), 100..32767; default 3000.")
@click.option("--turns", type=INT, default=None, metavar="N",
              help="Whole turns in place (revcount, gyro; check turns instead of driving), "
                   "1..10; default 1.")
@click.option("--runs", type=INT, default=1, show_default=True, metavar="N",
              help="Repeat each run N times (1..20) and average the measurements.")
@click.option("--max-speed", type=INT, default=250, show_default=True, metavar="MM/S",
              help="Cap the translational speed (TransVelMax) during runs; above the robot's "
                   "TransVelMax, that stays the limit.")
@click.option("--max-turn-speed", type=INT, default=40, show_default=True, metavar="DEG/S",
              help="Cap the rotational speed (RotVelMax) during turns; above the robot's "
                   "RotVelMax, that stays the limit.")
@click.option("--image", "image", default=None, metavar="FILE", type=click.Path(dir_okay=False),
              help="FLASH image (YAML, or a vendor .rop file) holding the values calibrated "
                   "so far: they are pushed before the first run, and each new value is written "
                   "there (one-line diff; a .rop also gets the vendor step).")
@click.option("--track", type=FLOAT, default=None, metavar="MM",
              help="Wheel track for the drift formula, 100..2000; default 2 / DiffConvFactor "
                   "of the robot's parameter file.")
@click.option("--yes", is_flag=True,
              help="Do not wait for Enter before each drive (only a terminal waits; a pipe "
                   "never does).")
@click.option("--drift-sign", type=click.Choice(["+1", "-1"]), default="+1", show_default=True,
              help="Sign convention of DriftFactor: +1 when a larger value makes the left wheel "
                   "count more.  Not documented for real firmware: see docs/calibration.md.")
@output_option
@handle_errors
def calibrate(steps: tuple[str, ...], allow_motion: bool, distance: int | None, turns: int | None,
              runs: int, max_speed: int, max_turn_speed: int, image: str | None,
              track: float | None, drift_sign: str, yes: bool, output: str) -> None:
    """Calibrate odometry by driving the robot and asking for tape-measure results.

    Steps, in the manual's order: drift (DriftFactor), ticks (TicksMM) and
    revcount (RevCount) with the gyro off, then gyro (GyroCCW, GyroCW) where
    the robot has a firmware gyro (GyroType 2-4).  check drives one straight
    run (or, with --turns, one turn counter-clockwise) with the current
    values and reports what the robot believes it did.  Several steps run in
    one connection, in the order given.

    Each step says what it will do and the room it needs, waits for Enter
    before each drive when standard input is a terminal (not with --yes;
    only an empty line starts it, anything else stops with nothing moved),
    drives slowly showing the distance and heading so far, stops, reports the robot's odometry and asks on one line (containing
    "measured", read from standard input, so a pipe works) for the distance
    travelled (mm), the lateral offset at the end (mm, left positive) or the
    angle turned (degrees).  The new value is a proportional update, an
    engineering choice and not a vendor rule: TicksMM, RevCount, GyroCCW and
    GyroCW become old x reported / measured; DriftFactor comes from the arc
    the wheel difference drives (docs/calibration.md).  It is pushed as a
    working value, verified by reading CONFIG back, and written to --image.

    --distance, --turns, --runs, --max-speed, --max-turn-speed and --track are
    checked before anything connects; a speed cap above the robot's own
    TransVelMax or RotVelMax is said, and the robot's limit applies.  A
    measurement is a number in the unit asked for (a unit typed after it must
    be that one); a comma is read only as a thousands separator (2,043), so a
    decimal comma (6,1) is refused: write 6.1.  On a terminal, an answer
    that cannot be read is asked for again (3 tries).  Each run's measurement
    and the average must lie within a factor 1.5 of what the robot reports.

    Working values do not survive a reset: the summary lists the new FLASH
    values, the vendor tool that saves them, and the parameter file's
    client-side factors that must agree.  Ctrl-C, a lost link, a stall or a
    bumper hit stops the robot at once (E_STOP, STOP) and restores the working
    values from before the step; so do SIGTERM and SIGHUP.  When a later step fails, the steps that
    finished are reported (text and JSON): their values stay pushed and written.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 calibrate drift ticks --allow-motion   # asks for each measurement (not run in the doc tests: asks for a measurement)
      echo -12 | p2cfg --port /dev/ttyUSB0 calibrate drift --allow-motion --distance 3000
      p2cfg --port /dev/ttyUSB0 robot pull Rover.flash.yaml
      echo 2043 | p2cfg --port /dev/ttyUSB0 calibrate ticks --allow-motion --image Rover.flash.yaml
      p2cfg --port /dev/ttyUSB0 calibrate gyro --allow-motion --image rover.rop   # not run in the doc tests: needs a robot with a firmware gyro
      printf '720\\n720\\n720\\n' | p2cfg --port /dev/ttyUSB0 calibrate revcount --allow-motion --turns 2 --runs 3
      echo 360 | p2cfg --port /dev/ttyUSB0 calibrate check --allow-motion --turns 1
      echo 2043 | p2cfg --port /dev/ttyUSB0 calibrate ticks --allow-motion -o json

    Exit codes: 0 calibrated, 1 refused (the new value's range, a measurement)
    or not verified, 2 usage (no --allow-motion; --distance, --turns, --runs,
    --max-speed, --max-turn-speed or --track out of range, before anything
    moves; also a missing --image, check with both --turns and --distance),
    3 robot or link problem (no answer, lost link, stall, bumper), 130
    Ctrl-C, 143 SIGTERM, 129 SIGHUP.
    """
    from p2cfg.calibrate import MotionSettingError, Settings

    app = get_app()
    if not allow_motion:
        raise click.UsageError("calibration drives the robot: nothing moves without --allow-motion "
                               "(clear the room the step needs first)")
    if "check" in steps and turns is not None and distance is not None:
        raise MotionSettingError("check: --turns and --distance both given; check makes one run: "
                                 "give --turns N for a turn in place or --distance MM for a "
                                 "straight run", hint="run check apart from the other steps; "
                                 "nothing was sent to the robot")
    settings = Settings.checked(
        list(steps), distance=3000 if distance is None else distance,
        turns=1 if turns is None else turns, runs=runs, max_speed=max_speed,
        max_turn_speed=max_turn_speed, drift_sign=int(drift_sign), track=track, image=image,
        allow_motion=allow_motion, check_turn=turns is not None and distance is None,
    )
    try:
        report = _run(app, list(steps), settings, wait=not yes and _stdin_is_terminal(),
                      show_progress=output != "json" and _stderr_is_terminal())
    except Signalled as exc:
        _partial(getattr(exc, "partial_report", None), exc, output)
        click.echo(f"p2cfg: terminated ({exc})", err=True)
        emit_error_json("terminated", f"terminated ({exc})", 128 + exc.number)
        sys.exit(128 + exc.number)
    except BaseException as exc:
        _partial(getattr(exc, "partial_report", None), exc, output)
        raise
    if output == "json":
        echo_json({"ok": True, **report.as_dict()})
    else:
        _render(report)


class _Terminal:
    """stderr on a terminal: the narration, a progress line redrawn in place, Enter to go on.

    The prompts (Enter, a measurement on a terminal) go where the person sees them
    (:func:`_prompt_stream`), also with ``2>log``.
    """

    def __init__(self, prompts: Any = None) -> None:
        self.drawn = ""
        self.prompts = prompts

    def say(self, text: str) -> None:
        from p2cfg.text import safe

        self.progress("")
        click.echo(safe(text), err=True)

    def progress(self, line: str) -> None:
        from p2cfg.text import safe

        if line != self.drawn:  # redrawn only when it changes; "" ends the line
            click.echo(f"\r{safe(line)}\x1b[K", err=True, nl=not line, color=True)
        self.drawn = line

    def prompt(self, text: str) -> None:
        if self.prompts is None:
            click.echo(text, err=True, nl=False)
        else:
            click.echo(text, file=self.prompts, nl=False)

    def ask(self, prompt: str) -> str:
        """One line from stdin after the prompt; '' at end of input (an empty line is "\n")."""
        self.progress("")
        self.prompt(prompt)
        line = sys.stdin.readline()
        if not line or not sys.stdin.isatty():  # a pipe: show what was read, so the log reads right
            click.echo(line.strip(), err=True)
        return line

    def ready(self, what: str) -> None:
        from p2cfg.errors import SettingError
        from p2cfg.text import safe

        self.progress("")
        _flush_typed_ahead()
        self.prompt(f"press Enter to {what} (Ctrl-C stops): ")
        line = sys.stdin.readline()
        if not line:
            click.echo("", err=True)
            raise SettingError(f"not started: standard input ended before Enter ({what}); "
                               "nothing moved", hint="press Enter when the room is clear, or give --yes")
        if line.strip():
            raise SettingError(f"not started: {safe(line.strip()[:20])!r} typed instead of Enter "
                               f"({what}); nothing moved",
                               hint="only an empty line (Enter) starts a drive")


def _run(app: Any, steps: list[str], settings: Any, *, wait: bool, show_progress: bool) -> Any:
    from p2cfg.calibrate import ask_person
    from p2cfg.calibrate import calibrate as run

    terminal = _stdin_is_terminal()
    prompts = _prompt_stream() if terminal else None
    term = _Terminal(prompts)
    if wait and prompts is None:
        term.say("no terminal to show \"press Enter\" on: the drives start without waiting")
    measure = ask_person(term.ask, tries=3 if terminal else 1, say=term.say)
    try:
        with _signals_stop():
            return run(app.port_url, steps, settings, measure=measure, say=term.say,
                       baud_rates=app.baud_rates(), timeout=app.timeout, trace=app.trace_writer(),
                       ready=term.ready if wait and prompts is not None else None,
                       progress=term.progress if show_progress else None)
    finally:
        if prompts not in (None, sys.stderr, sys.stdout):
            prompts.close()


def _partial(report: Any, exc: BaseException, output: str) -> None:
    """The steps that finished before ``exc``: rendered, or in the one JSON error document."""
    from p2cfg.errors import P2cfgError
    from p2cfg.text import safe

    if report is None:
        return
    if output != "json":
        _render(report)
        return
    if isinstance(exc, P2cfgError):
        error = error_document(exc.code, safe(str(exc), keep_newlines=True), exc.exit_code,
                               safe(exc.hint, keep_newlines=True) if exc.hint else "")
    elif isinstance(exc, Signalled):
        error = error_document("terminated", f"terminated ({exc})", 128 + exc.number)
    elif isinstance(exc, KeyboardInterrupt):
        error = error_document("interrupted", "interrupted (Ctrl-C)", 130)
    else:
        return
    echo_json({**error, **report.as_dict()})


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
