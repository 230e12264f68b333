"""``p2cfg name [NEW --image FILE]``: print the robot's name, or rename it in an image."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, output_option

if TYPE_CHECKING:
    from pathlib import Path


@click.command()
@click.argument("new", required=False, metavar="[NEW]")
@click.option("--image", "image", metavar="FILE", type=click.Path(dir_okay=False),
              help="The robot's FLASH image to rename (needed with NEW).")
@click.option("--params-dir", metavar="DIR", type=click.Path(file_okay=False),
              help="Where the robot's name (override) parameter file lives; default "
              "$P2CFG_PARAMS.  (The shipped params directory is never written to.)")
@click.option("--force", is_flag=True,
              help="Replace an existing override file for NEW with the renamed one, and a "
              "read-only image.")
@output_option
@handle_errors
def name(new: str | None, image: str | None, params_dir: str | None, force: bool,
         output: str) -> None:
    """Print the connected robot's name, or set a new name in its FLASH image.

    Without NEW: connect and print the name the robot reports (SYNC2, and the
    CONFIG Name field if it differs).

    With NEW and --image FILE: set Name (and identity.name) in the image --
    printable ASCII, at most 19 characters, as the controller holds 20 bytes
    with the NUL -- and rename the robot's override parameter file
    <params dir>/<old name>.yaml to <params dir>/NEW.yaml (changing its
    'name:'), or create a minimal one, so the two stay consistent.  Nothing is
    sent to a robot: a real controller's FLASH is written only by the vendor's
    tool (ARCOScf for ARCOS, uARCScf for uARCS; AROScf for AROS; the P2OS-era
    tool's name is not confirmed by any public source), so the value to enter
    there is printed.  A simulator booted from the image
    (sim://MODEL?flash=FILE) reports the new name.

    \b
    Examples:
      p2cfg --port /dev/ttyUSB0 name
      p2cfg --port /dev/ttyUSB0 name -o json
      p2cfg name Rover2 --image Rover.flash.yaml --params-dir ./params
      p2cfg name Rover2 --image rover.rop --params-dir ./params
      p2cfg --port 'sim://p3dx-sh?flash=Rover.flash.yaml' name

    Exit codes: 0 done, 1 invalid name or file, 2 usage error, 3 no robot answered.
    """
    if new is None:
        if image is not None:
            _print_image_name(image, output)
        else:
            _print_robot_name(output)
        return
    if image is None:
        raise click.UsageError("setting a name needs --image FILE (the robot's FLASH image)")
    _rename_image(image, new, params_dir, force, output)


def _print_image_name(image: str, output: str) -> None:
    """``name --image FILE``: the name a FLASH image holds."""
    from p2cfg.flash import read_image
    from p2cfg.text import safe

    img = read_image(image)
    data = {"name": img.name, "source": "image", "image": image}
    if output == "json":
        echo_json(data)
    elif img.name is None:
        get_app().info(f"{safe(image)}: no Name (unset)")
    else:
        click.echo(safe(img.name))


def _print_robot_name(output: str) -> None:
    """``name``: the name the connected robot reports (and CONFIG's Name if it differs)."""
    from p2cfg.link import identify_robot
    from p2cfg.text import safe

    app = get_app()
    info = identify_robot(app.port_url, **app.link_options())
    config_name = info.config.get("Name") if info.config is not None else None
    if output == "json":
        echo_json({"name": info.identity.name, "config_name": config_name,
                   "class": info.identity.robot_class, "subclass": info.identity.subclass,
                   "port": info.port, "simulator": info.simulator[0]})
        return
    click.echo(safe(info.identity.name))
    if config_name is not None and config_name != info.identity.name:
        app.info(f"note: the CONFIG packet's Name is {safe(str(config_name))!r}")


def _writable_params_dir(params_dir: str | None) -> Path:
    """The params directory for the robot's name file; never the shipped one."""
    from p2cfg.errors import SettingError
    from p2cfg.resources import default_params_dir
    from p2cfg.resources import params_dir as resolve_params_dir

    pdir = resolve_params_dir(params_dir)
    if pdir.resolve() == default_params_dir().resolve():
        raise SettingError(
            "no params directory for the robot's name file: the shipped one belongs to p2cfg "
            "and is not written to",
            hint="give --params-dir DIR (or set $P2CFG_PARAMS) for your robots' parameter files",
        )
    return pdir


def _rename_image(image: str, new: str, params_dir: str | None, force: bool, output: str) -> None:
    """``name NEW --image FILE``: rename the image and the override file, say what to enter."""
    from p2cfg.flash import cf_tool, read_image
    from p2cfg.flash.rename import rename

    result = rename(image, new, _writable_params_dir(params_dir), force=force)
    img = read_image(image)
    sub = img.values.get("SubType") or img.identity.get("subclass")
    sim = bool(img.source.get("simulator"))
    tool = cf_tool(str(sub) if sub else None, simulator=sim)
    if output == "json":
        echo_json({"old": result.old, "new": result.new, "image": result.image,
                   "params_file": result.params_new, "params_old": result.params_old,
                   "params_action": result.params_action, "flash_tool": tool,
                   "flash_values": {"Name": result.new}, "messages": result.messages})
        return
    _rename_lines(result)
    _flash_step_lines(result, image, sub, sim, tool)


def _rename_lines(result: Any) -> None:
    """What the rename changed: the image's Name, the override file, and warnings."""
    from p2cfg.text import safe

    old = "(unset)" if result.old is None else repr(safe(result.old))
    click.echo(f"image {safe(result.image)}: Name {old} -> {safe(result.new)!r}")
    if result.params_action == "renamed":
        click.echo(f"params: renamed {safe(str(result.params_old))} -> {safe(result.params_new)}")
    elif result.params_action == "created":
        click.echo(f"params: created {safe(result.params_new)}")
    elif result.params_action == "updated":
        click.echo(f"params: {safe(result.params_new)} is the name file of both names; its name: changed")
    elif result.params_action == "taken-over":
        click.echo(f"params: updated {safe(result.params_new)} (it named another robot)")
    else:
        click.echo(f"params: {safe(result.params_new)} already exists; kept")
    for message in result.messages:
        click.echo(f"warning: {safe(message)}")


def _flash_step_lines(result: Any, image: str, sub: Any, sim: bool, tool: str) -> None:
    """How the new name reaches the robot: boot the simulator from the image, or the vendor tool."""
    from p2cfg.flash.rop import is_rop
    from p2cfg.text import safe

    if sim:
        click.echo("The image came from a simulator: boot it with "
                   f"sim://{safe(str(sub or 'MODEL'))}?flash={safe(result.image)} to use the new name.")
    else:
        click.echo("The robot itself is unchanged: p2cfg cannot write a controller's FLASH.")
        click.echo(f"To rename it, enter this value with {tool}:")
    click.echo(f"  Name  {safe(result.new)}")
    if is_rop(image) and not sim:
        from p2cfg.flash import vendor_step

        click.echo(vendor_step(result.image))
