"""``p2cfg identify``: connect and report who the robot is."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import click

from p2cfg.cli._context import AppContext, echo_json, get_app, handle_errors, output_option

if TYPE_CHECKING:
    from p2cfg.api import Handshake, Identity


@click.command()
@output_option
@handle_errors
def identify(output: str) -> None:
    """Connect to the robot and print its name, class, subclass, serial and firmware.

    The robot is the one on --port (or $P2CFG_PORT); without either, p2cfg's
    embedded simulator answers.  The connection is closed (CLOSE sent) when
    done, also on errors and Ctrl-C.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 identify
      p2cfg --port /dev/ttyUSB0 --baud 38400 --trace identify
      p2cfg --port socket://127.0.0.1:8101 identify -o json
      p2cfg --port 'sim://p3dx-sh?name=Rover' identify

    Exit codes: 0 identified, 2 a port URL p2cfg cannot open as written, 3 no
    robot answered (the message says what was tried and what came back).
    """
    from p2cfg.api import connect

    app = get_app()
    with connect(app.port_url, timeout=app.timeout, baud=app.baud_rates(),
                 trace=app.trace_writer(), log=app.debug) as robot:
        ident, hs = robot.identity, robot.handshake
    if output == "json":
        echo_json(identity_dict(ident, hs))
        return
    _print_text(ident, hs, app)


def identity_dict(ident: Identity, hs: Handshake) -> dict[str, Any]:
    """What ``identify -o json`` prints: the identity, then how the handshake went."""
    return {
        "name": ident.name,
        "class": ident.robot_class,
        "subclass": ident.subclass,
        "serial": ident.serial,
        "firmware": ident.firmware,
        "port": ident.port,
        "baud": ident.baud,
        "simulator": ident.simulator,
        "simulator_reason": ident.simulator_reason,
        "config_received": hs.config_received,
        "handshake_seconds": round(hs.seconds, 4),
        "tries": hs.tries,
        "corrupt_frames": hs.corrupt_frames,
        "garbage_bytes": hs.garbage_bytes,
        "notes": list(hs.notes),
    }


def _print_text(ident: Identity, hs: Handshake, app: AppContext) -> None:
    from p2cfg.text import safe

    port = safe(ident.port) + (f" at {ident.baud} baud" if ident.baud else "")
    no_config = "(no CONFIG reply)"
    rows = [
        ("name", safe(ident.name)),
        ("class", safe(ident.robot_class)),
        ("subclass", safe(ident.subclass)),
        ("serial", safe(ident.serial) if ident.serial is not None else no_config),
        ("firmware", safe(ident.firmware) if ident.firmware is not None else no_config),
        ("port", port),
        ("simulator", f"yes ({ident.simulator_reason})" if ident.simulator else "no"),
    ]
    for key, value in rows:
        click.echo(f"{key + ':':<11}{value}")
    if app.verbosity >= 1:
        click.echo(f"{'handshake:':<11}{hs.seconds * 1000:.0f} ms, {hs.tries} tries")
    for note in hs.notes:
        app.info(f"note: {safe(note)}")
    if hs.corrupt_frames or hs.garbage_bytes:
        app.info(
            f"note: {hs.corrupt_frames} packets with bad checksums and {hs.garbage_bytes} "
            "bytes of line garbage were skipped (a noisy line or USB adapter?)"
        )
