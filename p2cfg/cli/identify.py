"""``p2cfg identify``: connect and report who the robot is."""

from __future__ import annotations

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, output_option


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

    Exit codes: 0 identified, 3 no robot answered (the message says what was
    tried and what came back).
    """
    from p2cfg.link import identify_robot
    from p2cfg.text import safe

    app = get_app()
    info = identify_robot(app.port_url, **app.link_options())
    if output == "json":
        echo_json(info.as_dict())
        return
    data = info.as_dict()
    sim, why = info.simulator
    port = safe(info.port) + (f" at {info.baud} baud" if info.baud else "")
    rows = [
        ("name", safe(data["name"])),
        ("class", safe(data["class"])),
        ("subclass", safe(data["subclass"])),
        ("serial", safe(data["serial"]) if data["serial"] is not None else "(no CONFIG reply)"),
        ("firmware", safe(data["firmware"]) if data["firmware"] is not None else "(no CONFIG reply)"),
        ("port", port),
        ("simulator", f"yes ({why})" if sim else "no"),
    ]
    for key, value in rows:
        click.echo(f"{key + ':':<11}{value}")
    if app.verbosity >= 1:
        click.echo(f"{'handshake:':<11}{info.handshake_seconds * 1000:.0f} ms, {info.tries} tries")
    for note in info.notes:
        app.info(f"note: {safe(note)}")
    if info.corrupt_frames or info.garbage_bytes:
        app.info(
            f"note: {info.corrupt_frames} packets with bad checksums and {info.garbage_bytes} "
            "bytes of line garbage were skipped (a noisy line or USB adapter?)"
        )
