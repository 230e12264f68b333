"""``p2cfg ros``: ROS descriptions (URDF, xacro, Nav2) generated from parameter files."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import click

from p2cfg.cli._context import echo_json, get_app, handle_errors, output_option


@click.group("ros")
def ros() -> None:
    """ROS robot descriptions from ARIA's parameter files.

    INPUT... is parameter files, layered as ARIA layers them (a type file, then
    name files), or, first, a subclass name looked up as 'p2cfg lookup' does
    (in --params-dir).  Poses follow REP 103: x forward, y left, z up, metres,
    radians; ARIA's (x, y, th) in mm and degrees becomes xyz (x/1000, y/1000, z),
    rpy (0, 0, radians(th)); LaserFlipped is roll pi.  base_link is ARIA's robot
    origin on the floor.

    \b
    Examples:
      p2cfg ros urdf p3dx-sh --sonar-z 0.2 --out p3dx.urdf
      p2cfg ros urdf params/p3dx-sh.yaml my/Rover.yaml --xacro --out rover.urdf.xacro
      p2cfg ros nav2 p3dx-sh --out costmap_footprint.yaml
    """


def _inputs(func: Callable[..., Any]) -> Callable[..., Any]:
    func = click.option("--params-dir", metavar="DIR", type=click.Path(file_okay=False),
                        help="Where a subclass name is looked up.  Default: $P2CFG_PARAMS, else "
                             "the shipped one.")(func)
    func = click.option("--force", is_flag=True,
                        help="Replace FILE when it is read-only, or a *.urdf/*.xacro file p2cfg "
                             "did not write.")(func)
    func = click.option("--out", metavar="FILE", type=click.Path(dir_okay=False),
                        help="Write to FILE (atomically) instead of standard output.")(func)
    return click.argument("inputs", nargs=-1, required=True, metavar="INPUT...")(func)


def _report(result: Any, output: str) -> None:
    from p2cfg.text import safe

    app = get_app()
    for note in result.notes + result.description.notes:
        app.info(f"note: {safe(note)}")
    for line in result.assumed:
        app.info(safe(line))
    if result.written:
        app.info(f"wrote {safe(result.written)}")
    if output == "json":
        echo_json(result.to_dict(with_text=result.written is None))
    elif result.written is None:
        click.echo(result.text, nl=False)


@ros.command("urdf")
@_inputs
@click.option("--name", metavar="NAME",
              help="The URDF robot name.  Default: the files' Subclass.")
@click.option("--sonar-z", type=float, metavar="M",
              help="Height of the sonar ring above the floor (ARIA gives none).  Default: 0.2.")
@click.option("--laser-z", type=float, metavar="M",
              help="Height of a laser whose LaserZ is 0 (not given).  Default: 0.3.")
@click.option("--wheel-radius", type=float, metavar="M",
              help="Drive wheel radius (ARIA gives none).  Default: 0.1.")
@click.option("--wheel-separation", type=float, metavar="M",
              help="Distance between the drive wheels.  Default: 2/DiffConvFactor mm, derived.")
@click.option("--xacro", "as_xacro", is_flag=True,
              help="Write xacro: one xacro:property per value, with the file and line it came from.")
@output_option
@handle_errors
def urdf(inputs: tuple[str, ...], out: str | None, force: bool, params_dir: str | None,
         name: str | None, sonar_z: float | None, laser_z: float | None,
         wheel_radius: float | None, wheel_separation: float | None, as_xacro: bool,
         output: str) -> None:
    """Write the robot's URDF: frames for the wheels, each sonar, laser, IR and bumper.

    base_link carries a box from the footprint rectangle; base_footprint
    coincides with it; left_wheel/right_wheel are continuous joints at half
    the separation; sonar_N is ARIA's SonarUnit N; laser is 'Laser
    parameters', laser_2 'Laser 2 parameters' (roll pi when LaserFlipped);
    ir_N is IRUnit N; front_bumper_N/rear_bumper_N the bumper segments.  Each
    joint's comment says where its values came from (file:line).  Every value
    ARIA's files do not give (sonar height, laser height when LaserZ is 0,
    wheel radius) is taken from its option or a default, and listed on stderr
    as 'assumed'.

    \b
    Examples:
      p2cfg ros urdf p3dx-sh > p3dx.urdf
      p2cfg ros urdf p3dx-sh --sonar-z 0.21 --laser-z 0.35 --wheel-radius 0.0975 --out p3dx.urdf
      p2cfg ros urdf params/powerbot-sh.yaml --xacro --out powerbot.urdf.xacro
      p2cfg ros urdf p3at-sh -o json

    Exit codes: 0 written, 1 a file that does not read or has a value the
    description cannot use (p2cfg validate shows it), 2 usage (a bad option,
    a name that is no URDF name, inputs that are not one type file then name
    files, a FILE p2cfg will not replace).
    """
    from p2cfg.ros.generate import urdf_output

    result = urdf_output(list(inputs), name=name, sonar_z=sonar_z, laser_z=laser_z,
                         wheel_radius=wheel_radius, wheel_separation=wheel_separation,
                         xacro=as_xacro, params_dir=params_dir, out=out, force=force)
    _report(result, output)


@ros.command("nav2")
@_inputs
@output_option
@handle_errors
def nav2(inputs: tuple[str, ...], out: str | None, force: bool, params_dir: str | None,
         output: str) -> None:
    """Write a Nav2 costmap snippet: footprint and robot_radius, with their sources.

    The footprint is ARIA's rectangle in base_link: front RobotLengthFront
    (0 means half of RobotLength), rear RobotLengthRear (likewise), width
    RobotWidth, centred; robot_radius is RobotRadius.  Both costmaps get them;
    comments say which file and line each came from.

    \b
    Examples:
      p2cfg ros nav2 p3dx-sh
      p2cfg ros nav2 params/p3dx-sh.yaml my/Rover.yaml --out footprint.yaml
    """
    from p2cfg.ros.generate import nav2_output

    _report(nav2_output(list(inputs), params_dir=params_dir, out=out, force=force), output)


def _add_check() -> None:
    from p2cfg.cli.ros_check import check

    ros.add_command(check)


_add_check()
