"""``p2cfg sim``: serve simulated robots on TCP or a pseudo-terminal."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import click

from p2cfg.cli._context import get_app, handle_errors


def _parse_listen(value: str) -> tuple[str, int]:
    host, sep, port = value.rpartition(":")
    if not sep:
        host, port = "127.0.0.1", value
    host = host.strip("[]") or "127.0.0.1"
    try:
        number = int(port)
    except ValueError:
        raise click.BadParameter(f"{value!r}: expected HOST:PORT, e.g. 127.0.0.1:8101",
                                 param_hint="--listen") from None
    if not 0 <= number <= 65535:
        raise click.BadParameter(f"port {number} is not 0..65535", param_hint="--listen")
    return host, number


def _health_options(func: Any) -> Any:
    """One option per health fault of :data:`p2cfg.sim.health.OPTIONS` (``sonar_dead`` ->
    ``--sonar-dead``; on/off faults are flags), the names the ``sim://`` URL takes."""
    from p2cfg.sim.health import FLAGS_OPTIONS, OPTIONS

    for name, (metavar, text) in reversed(OPTIONS.items()):
        flag = "--" + name.replace("_", "-")
        if name in FLAGS_OPTIONS:
            func = click.option(flag, name, is_flag=True, default=None, help=f"Health: {text}.")(func)
        else:
            func = click.option(flag, name, default=None, metavar=metavar.replace("|", "/") or None,
                                help=f"Health: {text}.")(func)
    return func


@click.command("sim")
@click.option("--listen", "listen", default="127.0.0.1:8101", show_default=True, metavar="HOST:PORT",
              help="TCP address to serve on (loopback unless you name another address; "
                   "port 0 picks a free port).")
@click.option("--pty", "use_pty", is_flag=True,
              help="Serve on a new pseudo-terminal instead of TCP (prints its device path).")
@click.option("--model", default=None, metavar="SUBCLASS",
              help="Robot subclass to simulate (p3dx-sh, p3at-sh, amigo-sh, powerbot-sh, seekur, ...). "
                   "Default: the --flash file's SubType, else p3dx-sh; a --flash file of another "
                   "model is refused.")
@click.option("--name", default=None, metavar="NAME",
              help="Robot name (default: the --flash file's Name, else p2cfg-sim); with --count N "
                   "the robots are NAME-1 ... NAME-N (19 characters at most, the -N included; a longer "
                   "name is refused).")
@click.option("--flash", "flash", default=None, metavar="FILE",
              type=click.Path(dir_okay=False),
              help="FLASH to start from: an image (YAML of CONFIG field names and values) or a "
                   "vendor .rop file (the keys CONFIG carries).")
@click.option("--fault", "faults", multiple=True, metavar="SPEC",
              help="Fault(s) to simulate, e.g. garbage:0.2,badchecksum:3,delay:0.45 (repeatable).")
@click.option("--count", default=1, show_default=True, type=click.IntRange(1, 1000),
              help="Number of robots, on consecutive TCP ports (one client at a time per port; "
                   "with port 0, a free block of consecutive ports).")
@click.option("--seed", default=0, show_default=True, type=int, help="Seed for random faults.")
@click.option("--trace", "trace_flag", is_flag=True,
              help="Print every packet, decoded and as hex, to stderr.")
@click.option("--keep-working-values", "keep_working", is_flag=True,
              help="Keep values clients set (SETV, ROTKP, ...) across CLOSE; by default CLOSE "
                   "restores the FLASH values, as AMRISim does.  Which real controllers do is "
                   "not documented.")
@click.option("--next-free", "next_free", is_flag=True,
              help="If the --listen port is busy, serve on the next free one (with --count, "
                   "on the next block of consecutive free ports) instead of failing.")
@click.option("--relisten-delay", "relisten_delay", type=click.FloatRange(0, 60), default=0.0,
              show_default=True, metavar="SECONDS",
              help="After a TCP client leaves, stop listening for this long, as AMRISim does "
                   "(about 0.08 s): clients connecting then are refused and must retry.")
@click.option("--wheel-scale", type=float, default=1.0, show_default=True, metavar="X",
              help="True tire circumference over the one the FLASH TicksMM assumes (both wheels).")
@click.option("--wheel-diff", type=float, default=0.0, show_default=True, metavar="X",
              help="Fraction by which the left tire circumference is larger than the right.")
@click.option("--track-scale", type=float, default=1.0, show_default=True, metavar="X",
              help="True wheel track over the one the FLASH RevCount assumes.")
@click.option("--gyro-scale", type=float, default=1.0, show_default=True, metavar="X",
              help="True turn rate over the rate the gyro reports (GyroType 2-4).")
@click.option("--truth", "truth", default=None, metavar="FILE", type=click.Path(dir_okay=False),
              help="Append the true pose to FILE at every SIP cycle, one JSON line "
                   '{"t": s, "x": mm, "y": mm, "th": deg} (with --count N: FILE.1 ... FILE.N).')
@_health_options
@handle_errors
def sim(listen: str, use_pty: bool, model: str | None, name: str | None, flash: str | None,
        faults: tuple[str, ...], count: int, seed: int, trace_flag: bool, keep_working: bool,
        wheel_scale: float, wheel_diff: float, track_scale: float, gyro_scale: float,
        truth: str | None, next_free: bool, relisten_delay: float, **health_options: Any) -> None:
    """Serve simulated P2OS robots on TCP or a pseudo-terminal until Ctrl-C or SIGTERM.

    The first line of standard output is the address the robot listens on
    (HOST:PORT), or with --pty the pseudo-terminal's device path; with
    --count N there is one line per robot, on consecutive ports.  A busy port
    is an error unless --next-free is given.  Connections are logged to
    stderr.

    \b
    Faults (combine with commas; R = rate 0.0-1.0, N = first N times):
      garbage:R|N  badchecksum:R|N  drop:R|N  delay:SECONDS  silent  connected
      baud:RATE  disconnect:handshake|config|command|motion  ignore:CMD
      stall:MM  bump:MM

    \b
    Health (what p2cfg doctor reads; the sim:// URL takes the same names,
    battery=10.4&estop=1): --battery VOLTS --estop --stall left|right|both
    --bumpers HEX --invert-bumps --sonar-dead N,N --sonar-stuck N --open-space
    --gyro-fault --temperature C --encoder-dead left|right --faultflags HEX
    --big-packets 0 --stale-close

    \b
    Physics: with --wheel-scale/--wheel-diff/--track-scale/--gyro-scale the
    robot's odometry (the SIP pose) and where it really is (--truth) differ as
    TicksMM, DriftFactor, RevCount and GyroCW/GyroCCW should correct
    (p2cfg calibrate).

    \b
    Examples:
      p2cfg sim                                   # a P3-DX on 127.0.0.1:8101
      p2cfg --port socket://127.0.0.1:8101 identify
      p2cfg sim --listen 127.0.0.1:0 --model amigo-sh --name Rover
      p2cfg sim --pty --fault baud:38400          # then: p2cfg --port /dev/pts/N identify
      p2cfg sim --count 4 --fault delay:0.3 --trace
      p2cfg sim --wheel-scale 1.03 --wheel-diff 0.01 --track-scale 0.97 --truth truth.jsonl
      p2cfg sim --listen 127.0.0.1:8101 --next-free --relisten-delay 0.08
      p2cfg sim --model powerbot-sh --battery 21.5 --estop --bumpers 1000
    """
    from p2cfg.sim.faults import parse_faults
    from p2cfg.sim.health import parse_health
    from p2cfg.sim.server import SimServer

    app = get_app()
    host, port = _parse_listen(listen)
    _check_port_block(port, count, use_pty)
    log, trace = _stderr_printers(app)
    fault_set_specs = list(faults)
    parse_faults(fault_set_specs)  # report a bad spec before anything opens
    physics = _physics(wheel_scale, wheel_diff, track_scale, gyro_scale)
    health = parse_health((k, "1" if v is True else str(v)) for k, v in health_options.items()
                          if v is not None)
    robots = _make_robots(model, count, name=name, flash=flash, faults=fault_set_specs, seed=seed,
                          trace=trace if trace_flag or app.trace else None,
                          keep_working=keep_working, physics=physics, truth=truth, log=log,
                          health=health)
    server = SimServer(log=log, relisten_delay=relisten_delay)
    if _serve(server, robots, log, use_pty=use_pty, host=host, port=port, next_free=next_free):
        log("stopped")


def _check_port_block(port: int, count: int, use_pty: bool) -> None:
    """Refuse a --count of robots whose consecutive TCP ports would pass 65535."""
    if port and not use_pty and port + count - 1 > 65535:
        raise click.BadParameter(
            f"{count} robots from port {port} need ports up to {port + count - 1}; the highest "
            "TCP port is 65535", param_hint="--count")


def _check_name_length(base: str, count: int, *, given: bool, log: Callable[[str], None]) -> None:
    """Names the controller holds whole (attack #4): NAME-N past its 19 characters is a usage
    error (the cut would leave robots of one name); one robot's long name is cut, and said."""
    from p2cfg.flash.rename import MAX_NAME

    if count == 1:
        if len(base) > MAX_NAME:
            log(f"the name {base!r} is {len(base)} characters; the controller holds {MAX_NAME}: "
                f"the robot is named {base[:MAX_NAME]!r}")
        return
    suffix = f"-{count}"
    if len(base) + len(suffix) > MAX_NAME:
        raise click.BadParameter(
            f"with --count {count} the robots are named {base}-1 ... {base}{suffix}, but a robot name "
            f"has at most {MAX_NAME} characters: give a name of at most {MAX_NAME - len(suffix)}",
            param_hint="--name" if given else "--count")


def _stderr_printers(app: Any) -> tuple[Callable[[str], None], Callable[[str], None]]:
    """The server's log (``p2cfg sim: ...``, silent with -q) and the packet trace, on stderr."""
    from p2cfg.text import safe

    def log(text: str) -> None:
        if app.verbosity >= 0:
            click.echo(f"p2cfg sim: {safe(text)}", err=True)

    def trace(text: str) -> None:
        click.echo(safe(text), err=True)

    return log, trace


def _physics(wheel_scale: float, wheel_diff: float, track_scale: float, gyro_scale: float) -> Any:
    """The simulated tires, track and gyro; a bad value is a usage error."""
    from p2cfg.sim.kinematics import Physics

    try:
        return Physics(wheel_scale, wheel_diff, track_scale, gyro_scale)
    except ValueError as exc:
        raise click.UsageError(f"physics: {exc}") from exc


def _make_robots(model: str | None, count: int, *, name: str | None, flash: str | None,
                 faults: list[str], seed: int, trace: Callable[[str], None] | None,
                 keep_working: bool, physics: Any, truth: str | None,
                 log: Callable[[str], None] | None = None, health: Any = None) -> list[Any]:
    """``count`` simulated robots; with several, numbered names (NAME-1 ..., NAME the --name,
    else the --flash file's Name, else p2cfg-sim), seeds, serials and truth files."""
    import dataclasses

    from p2cfg.sim.models import DEFAULT_NAME, load_flash_image
    from p2cfg.sim.robot import SimRobot

    image = load_flash_image(flash) if flash is not None else None
    base = name or (image and str(image.values.get("Name") or image.name or "")) or DEFAULT_NAME
    _check_name_length(base, count, given=name is not None, log=log or (lambda _text: None))
    robots: list[Any] = []
    for i in range(count):
        robots.append(SimRobot(
            model, name=f"{base}-{i + 1}" if count > 1 else name, flash=image, faults=faults, seed=seed + i,
            serial=f"SIM{i + 1:04d}", trace=trace, keep_working=keep_working,
            physics=physics, truth=(f"{truth}.{i + 1}" if count > 1 else truth) if truth else None,
            health=dataclasses.replace(health) if health is not None else None,
        ))
    return robots


def _serve(server: Any, robots: list[Any], log: Callable[[str], None], *, use_pty: bool,
           host: str, port: int, next_free: bool) -> bool:
    """Open the robots' ports, print them, serve until Ctrl-C or SIGTERM; whether a signal came."""
    import signal

    stopping: list[int] = []

    def on_signal(signum: int, frame: Any) -> None:
        stopping.append(signum)
        server.stop()

    old = {s: signal.signal(s, on_signal) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        if use_pty:
            lines = [server.add_pty(robot) for robot in robots]
        else:
            bound = server.add_tcp_block(robots, host, port, next_free=next_free)
            lines = [(f"[{h}]" if ":" in h else h) + f":{p}" for h, p in bound]
        _announce(lines, robots, log)
        server.serve_forever()
    finally:
        server.close()
        for s, handler in old.items():
            signal.signal(s, handler)
    return bool(stopping)


def _announce(lines: list[str], robots: list[Any], log: Callable[[str], None]) -> None:
    """Each robot's address on stdout (one line each, first), and what it simulates in the log."""
    sys.stdout.write("\n".join(lines) + "\n")
    sys.stdout.flush()
    for line, robot in zip(lines, robots, strict=False):
        ident = robot.identity
        health = robot.health.describe()
        log(f"{line}: {ident.robot_class} {ident.subclass} {ident.name!r}"
            + (f" faults {robot.faults.describe()}" if robot.faults.active else "")
            + (f" health {health}" if health else ""))
