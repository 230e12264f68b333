"""``p2cfg command``: send one client command, optionally wait for what it triggers."""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, output_option


def _usage(exc: Exception, param_hint: str | None = None) -> click.BadParameter:
    from p2cfg.text import safe

    return click.BadParameter(safe(str(exc)), param_hint=param_hint)


@contextmanager
def _bad_parameter(param_hint: str) -> Iterator[None]:
    """An :class:`ArgumentSyntaxError` in the block becomes a usage error about ``param_hint``."""
    from p2cfg.commandtable import ArgumentSyntaxError

    try:
        yield
    except ArgumentSyntaxError as exc:
        raise _usage(exc, param_hint) from None


def safety_options(func: Any) -> Any:
    """``--allow-motion`` and ``--raw`` (shared with ``console``)."""
    func = click.option(
        "--raw",
        is_flag=True,
        help="Allow command numbers the table does not know (with --allow-motion too), "
        "arguments outside the documented range, and the commands that need it (HOSTBAUD, "
        "RESET, MAINTENANCE, SKRMAINT).",
    )(func)
    func = click.option(
        "--allow-motion",
        is_flag=True,
        help="Allow commands that move the robot or enable its motors (VEL, MOVE, "
        "ENABLE 1, ...).  STOP and E_STOP are always allowed.",
    )(func)
    return func


@click.command(context_settings={"ignore_unknown_options": True})
@click.argument("name", metavar="NAME|NUMBER", required=False)
@click.argument("arg", metavar="[ARG]", required=False)
@click.option("--bytes", "data", metavar="ESCAPED",
              help="A string argument as bytes: C escapes (\\1\\6\\2\\105, \\x45, \\n) or "
              "0x followed by hex.  The length byte is computed.")
@click.option("--nul", is_flag=True,
              help="Append a NUL after a string argument, not counted in its length byte "
              "(as ARIA's comStr does).")
@click.option("--expect", "expect", metavar="TYPE",
              help="Wait for a packet of this type (CONFIG, SIP, ENCODER, IO, GYRO, ... or a "
              "number) and print it decoded.  --expect CONFIG after any other command asks "
              "for CONFIG once the command is sent, so working values can be read back.")
@click.option("--sips", type=click.IntRange(1, 10000), metavar="N",
              help="Watch N SIPs after sending, and print them summarised.")
@click.option("--wait", "wait", type=click.FloatRange(min=0.05, max=600), metavar="SECONDS",
              help="How long --expect or --sips waits (default 2 s; for --sips 1 s + 0.2 s "
              "per SIP).")
@safety_options
@click.option("--dry-run", is_flag=True,
              help="Print the exact frame (hex) and exit without connecting.")
@click.option("--list", "list_", is_flag=True,
              help="Print the command table (or, with NAME, all about that command).")
@output_option
@handle_errors
def command(
    name: str | None,
    arg: str | None,
    data: str | None,
    nul: bool,
    expect: str | None,
    sips: int | None,
    wait: float | None,
    allow_motion: bool,
    raw: bool,
    dry_run: bool,
    list_: bool,
    output: str,
) -> None:
    """Send one client command to the robot, by name or number.

    ARG is what the command takes: an integer (sent as 0x3B, or 0x1B when
    negative), text for string commands (or --bytes for binary data), or
    HI,LO for two-byte commands (VEL2, DIGOUT, PTUPOS).  Text that looks
    like C escapes (\\1, \\x45, as the manuals write strings) is refused:
    give it with --bytes for the bytes it means (--raw sends it as typed).  Names are
    case-insensitive; --list shows the table.  Everything is checked before
    anything is sent: commands that can move the robot need --allow-motion;
    the commands that are dangerous in other ways (HOSTBAUD, RESET,
    MAINTENANCE, SKRMAINT) need --raw; numbers the table does not know need
    both, since nothing says what they do.  The
    connection is closed (CLOSE sent) when done, also on errors and Ctrl-C.

    \b
    Examples:
      p2cfg command --list
      p2cfg command --list SONAR
      p2cfg command SAY --bytes '\\1\\6\\2\\105' --dry-run
      p2cfg command SONAR 0
      p2cfg command SETV 500 --expect CONFIG
      p2cfg command CONFIG --expect CONFIG -o json
      p2cfg command ENCODER 1 --expect ENCODER
      p2cfg command DIGOUT 0xFF,0x0F
      p2cfg command --sips 5 PULSE
      p2cfg command --allow-motion VEL -200

    Exit codes: 0 sent (and the reply arrived), 1 refused (nothing sent), 2
    usage error, 3 no robot answered, or no reply within --wait.
    """
    from p2cfg.commandtable import lookup, parse_bytes, prepare
    from p2cfg.replies import parse_packet_type

    app = get_app()
    if list_:
        _print_table(name, output)
        return
    if name is None:
        raise click.UsageError("give a command NAME or NUMBER (--list shows them)")
    if expect is not None and sips is not None:
        raise click.UsageError("give --expect or --sips, not both")
    with _bad_parameter("--bytes"):
        raw_bytes = parse_bytes(data) if data is not None else None
    with _bad_parameter("--expect"):
        wanted = parse_packet_type(expect) if expect is not None else None
    with _bad_parameter("NAME|NUMBER"):
        lookup(name)
    with _bad_parameter("ARG"):
        prepared = prepare(name, arg, data=raw_bytes, allow_motion=allow_motion, raw=raw,
                           nul=nul)
    if dry_run:
        _print_dry_run(prepared, output)
        return
    # text is printed as it happens (a dropped link or Ctrl-C keeps what arrived); JSON at the end
    out = _run(app, prepared, wanted, sips, wait, emit=None if output == "json" else click.echo)
    if output == "json":
        echo_json(out)


def _print_dry_run(prepared: Any, output: str) -> None:
    """``--dry-run``: the frame that would be sent, as hex (or JSON)."""
    if output == "json":
        echo_json({"dry_run": True, "sent": prepared.as_dict()})
    else:
        click.echo(prepared.frame_hex)


def _print_table(name: str | None, output: str) -> None:
    from p2cfg.commandtable import COMMANDS, help_text, lookup, table_rows

    if name is not None:
        with _bad_parameter("NAME|NUMBER"):
            number, spec = lookup(name)
        if spec is None:
            raise click.BadParameter(f"command number {number} is not in the table",
                                     param_hint="NAME|NUMBER")
        if output == "json":
            echo_json(spec.as_dict())
        else:
            click.echo(help_text(spec))
        return
    if output == "json":
        echo_json([spec.as_dict() for spec in COMMANDS])
        return
    for num, cmd, kind, text in table_rows():
        click.echo(f"{num:>3}  {cmd:<14} {kind:<9} {text}")
    click.echo("\nMOTION: needs --allow-motion.  RAW: needs --raw.  working: changes a working "
               "value that CONFIG reads back.")


def _run(app: Any, prepared: Any, wanted: Any, sips: int | None,
         wait: float | None, emit: Any = None) -> dict[str, Any]:
    """Connect, send, wait for what was asked; each text line goes to ``emit`` at once."""
    from p2cfg.link import Link
    from p2cfg.protocol import Command, ConfigReply
    from p2cfg.replies import event_lines, event_to_dict, packet_type_of
    from p2cfg.text import safe

    def say(*text: str) -> None:
        for line in text:
            if emit is not None:
                emit(line)

    out: dict[str, Any] = {}
    link = Link(app.port_url, **app.link_options())
    try:
        info = link.connect()
        ident = info.identity
        app.info(f"connected to {safe(ident.name)} ({safe(ident.robot_class)} "
                 f"{safe(ident.subclass)}) on {safe(info.port)}")
        link.send(prepared.number, prepared.arg, nul=prepared.nul)
        out["robot"] = {k: v for k, v in info.as_dict().items()
                        if k in ("name", "class", "subclass", "serial", "firmware", "port",
                                 "baud", "simulator")}
        out["sent"] = prepared.as_dict()
        say(f"sent {prepared.describe()}: {prepared.frame_hex}")
        if wanted is not None:
            label, codes = wanted
            timeout = 2.0 if wait is None else wait
            if 0x20 in codes and prepared.number != Command.CONFIG:
                # read back what the command changed: ask for CONFIG after it
                # (called through the class: Link.__init__ stores a bool under the same name)
                event: Any = ConfigReply(link.request_config(timeout=timeout))
                out["config_requested"] = True
            else:
                event = link.wait_for(lambda e: packet_type_of(e) in codes, timeout,
                                      f"{label} packet")
            out["reply"] = event_to_dict(event)
            say(*event_lines(event))
            spec = prepared.spec
            if isinstance(event, ConfigReply) and spec is not None and spec.working:
                for field in spec.working_for(prepared.arg):
                    if field in event.config:
                        say(f"{spec.name} changes {field}: now {safe(str(event.config[field]))}")
        elif sips is not None:
            out["sips"] = _watch_sips(link, sips, (1.0 + 0.2 * sips) if wait is None else wait, say)
    finally:
        link.close()
    return out


def _watch_sips(link: Any, sips: int, timeout: float, say: Any) -> list[dict[str, Any]]:
    """Wait for ``sips`` SIPs, saying each as it arrives; their JSON form."""
    from p2cfg.errors import LinkTimeout
    from p2cfg.protocol import SipReceived
    from p2cfg.replies import event_lines, event_to_dict

    got: list[Any] = []
    start = link.clock()
    try:
        for _ in range(sips):
            remaining = timeout - (link.clock() - start)
            ev = link.wait_for(lambda e: isinstance(e, SipReceived), remaining, "SIP")
            got.append(ev)
            say(*event_lines(ev))
    except LinkTimeout as exc:
        raise LinkTimeout(f"{len(got)} of {sips} SIPs arrived within {timeout:g} s",
                          hint="is the robot open and streaming (OPEN sent)?") from exc
    say(f"{len(got)} SIPs in {link.clock() - start:.2f} s")
    return [event_to_dict(e) for e in got]
