"""``p2cfg lookup``: which parameter files apply to a robot, as ARIA decides."""

from __future__ import annotations

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, output_option


@click.command()
@click.option(
    "--class", "robot_class", metavar="CLASS", help="The robot's class (SYNC2 type), e.g. Pioneer."
)
@click.option(
    "--subclass", metavar="SUBCLASS", help="The robot's subclass (SYNC2 subtype), e.g. p3dx-sh."
)
@click.option(
    "--name", metavar="NAME", help="The robot's name, exactly as it reports it (case matters)."
)
@click.option(
    "--params-dir",
    metavar="DIR",
    type=click.Path(file_okay=False),
    help="Parameter directory to look in.  Default: $P2CFG_PARAMS, else the shipped one.",
)
@click.option(
    "--effective",
    is_flag=True,
    help="Also print the merged parameters as YAML (JSON output always has them).",
)
@output_option
@handle_errors
def lookup(
    robot_class: str | None,
    subclass: str | None,
    name: str | None,
    params_dir: str | None,
    effective: bool,
    output: str,
) -> None:
    """Show the parameter files that apply to a robot, in the order ARIA applies them.

    ARIA loads <subclass>.p (the subclass lower-cased), then <name>.p (the name
    exactly as the robot sends it), over the built-in defaults of the subclass.
    p2cfg looks for <stem>.yaml, else <stem>.p, in the params directory, and
    warns where ARIA itself would behave differently.  Without --subclass the
    robot on --port is asked who it is.

    \b
    Examples:
      p2cfg lookup --class Pioneer --subclass P3DX-SH --name Rover
      p2cfg lookup --subclass researchPB -o json
      p2cfg lookup --subclass p3dx-sh --params-dir /usr/local/Aria/params --effective
      p2cfg --port /dev/ttyUSB0 lookup

    Exit codes: 0 found, 1 unknown subclass or unsafe name, 3 robot unreachable.
    """
    from p2cfg.api import connect
    from p2cfg.api import lookup as do_lookup
    from p2cfg.text import safe

    app = get_app()
    if not subclass:
        with connect(app.port_url, timeout=app.timeout, baud=app.baud_rates(),
                     trace=app.trace_writer(), log=app.debug) as live:
            ident = live.identity
        subclass = ident.subclass
        robot_class = robot_class or ident.robot_class
        if name is None:
            name = ident.name
    result = do_lookup(subclass, name=name, robot_class=robot_class, params_dir=params_dir)
    if output == "json":
        echo_json(result.to_dict())
        return
    r = result.robot
    parts = []
    if r.robot_class is not None:
        parts.append(f"class {safe(r.robot_class)}")
    parts.append(f"subclass {safe(r.subclass)}")
    if r.name is not None:
        parts.append(f"name {safe(r.name)}")
    click.echo(f"robot: {', '.join(parts)}")
    click.echo(f"params directory: {safe(result.params_dir)}")
    for i, entry in enumerate(result.files, 1):
        state = "found" if entry.exists else "missing"
        click.echo(f"{i}. {entry.role:<8} {state:<7} {safe(entry.path)}")
        click.echo(f"   {safe(entry.reason)}")
    if result.defaults == "generic":
        click.echo("defaults: ARIA's generic defaults")
    else:
        click.echo(f"defaults: built-in, as in {safe(result.defaults)}")
    for warning in result.warnings:
        click.echo(f"warning: {safe(warning)}")
    if effective:
        from p2cfg.params.model import dump_yaml

        click.echo(
            dump_yaml(result.effective, title=f"effective parameters for {r.name or r.subclass}"),
            nl=False,
        )
