"""The ``p2cfg`` command line: a thin skin over the library.

Subcommands live in their own modules and are imported only when run (see
``COMMANDS``), so ``p2cfg --version`` and ``p2cfg --help`` never load the
protocol, pyserial, PyYAML or jsonschema.
"""

from __future__ import annotations

import importlib
import importlib.util
from typing import Any

import click

from p2cfg import __version__

#: command name -> (module, attribute, one-line help shown in ``p2cfg --help``)
COMMANDS: dict[str, tuple[str, str, str]] = {
    "identify": ("p2cfg.cli.identify", "identify", "Connect to a robot and report who it is."),
    "lookup": ("p2cfg.cli.lookup", "lookup", "Find the parameter files for a robot, as ARIA would."),
    "params": ("p2cfg.cli.params", "params", "Show, get, set and diff robot parameter files."),
    "validate": ("p2cfg.cli.validate", "validate", "Validate parameter files and FLASH images (for CI)."),
    "aria": ("p2cfg.cli.aria", "aria", "Import and export ARIA .p parameter files."),
    "robot": ("p2cfg.cli.robot", "robot", "Show, pull and push the robot's FLASH and working values."),
    "name": ("p2cfg.cli.name", "name", "Print or set the robot's name."),
    "command": ("p2cfg.cli.command", "command", "Send one client command to the robot."),
    "calibrate": ("p2cfg.cli.calibrate", "calibrate",
                  "Calibrate TicksMM, DriftFactor, RevCount and the gyro by driving and measuring."),
    "doctor": ("p2cfg.cli.doctor", "doctor",
               "Check the robot's health and configuration from its own data, without moving it."),
    "console": ("p2cfg.cli.console", "console", "Interactive console on an open robot connection."),
    "fleet": ("p2cfg.cli.fleet", "fleet", "Inventory, back up, audit, push and check every robot of a lab at once."),
    "ros": ("p2cfg.cli.ros", "ros", "Generate ROS descriptions (URDF, xacro, Nav2) from parameter files, and check hand-written ones."),
    "sim": ("p2cfg.cli.sim", "sim", "Serve simulated P2OS robots on TCP or a pseudo-terminal."),
    "demo": ("p2cfg.cli.demo", "demo", "Walk through the main job against an embedded simulated robot."),
}


def _available(name: str) -> bool:
    module = COMMANDS[name][0]
    try:
        return importlib.util.find_spec(module) is not None
    except ModuleNotFoundError:
        return False


class LazyGroup(click.Group):
    """A group whose subcommands are imported on first use."""

    def list_commands(self, ctx: click.Context) -> list[str]:
        return [name for name in COMMANDS if _available(name)]

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        entry = COMMANDS.get(cmd_name)
        if entry is None or not _available(cmd_name):
            return None
        module = importlib.import_module(entry[0])
        command: click.Command = getattr(module, entry[1])
        return command

    def make_context(self, info_name: str | None, args: list[str],
                     parent: click.Context | None = None, **extra: Any) -> click.Context:
        try:
            return super().make_context(info_name, args, parent=parent, **extra)
        except click.UsageError as exc:
            _usage_json(exc, args)
            raise

    def invoke(self, ctx: click.Context) -> Any:
        try:
            return super().invoke(ctx)
        except click.UsageError as exc:
            error = self._global_option_hint(exc)
            _usage_json(error, ctx.meta.get("p2cfg.argv", []))
            if error is exc:
                raise
            raise error from None

    def _global_option_hint(self, exc: click.UsageError) -> click.UsageError:
        """``p2cfg identify --port X``: say that global options go before the command."""
        names = {o for p in self.params for o in (*p.opts, *p.secondary_opts)}
        if not isinstance(exc, click.NoSuchOption) or exc.option_name not in names:
            return exc
        where = exc.ctx.command_path if exc.ctx is not None else "p2cfg COMMAND"
        sub = where.split(" ", 1)[1] if " " in where else "COMMAND"
        return click.UsageError(
            f"No such option '{exc.option_name}' for '{sub}': {exc.option_name} is a global "
            f"option and goes before the command: p2cfg {exc.option_name} ... {sub} ...",
            ctx=exc.ctx)

    def parse_args(self, ctx: click.Context, args: list[str]) -> list[str]:
        ctx.meta["p2cfg.argv"] = list(args)
        return super().parse_args(ctx, args)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, COMMANDS[name][2]) for name in self.list_commands(ctx)]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(rows)


def _usage_json(exc: click.UsageError, args: list[str]) -> None:
    """With ``-o json``, a usage error is one JSON document on stdout too (exit 2)."""
    from p2cfg.cli._context import emit_error_json, json_wanted_in

    ctx = click.get_current_context(silent=True)
    wanted = ctx.find_root().meta.get("p2cfg.json_wanted") if ctx is not None else None
    if wanted is None:
        wanted = json_wanted_in(args)
    if wanted:
        from p2cfg.text import safe

        emit_error_json("usage", safe(exc.format_message()), exc.exit_code, wanted=True)


def _baud(value: str) -> str:
    return value


@click.group(
    "p2cfg",
    cls=LazyGroup,
    context_settings={"help_option_names": ["-h", "--help"], "max_content_width": 100},
)
@click.version_option(__version__, "-V", "--version", prog_name="p2cfg")
@click.option(
    "--port",
    "-p",
    envvar="P2CFG_PORT",
    metavar="URL",
    help=(
        "The robot's port: a device (/dev/ttyUSB0, COM3), socket://HOST:PORT (or just "
        "HOST:PORT), rfc2217://HOST:PORT or sim://MODEL?name=NAME.  Default: $P2CFG_PORT, "
        "else the embedded simulator sim://p3dx-sh."
    ),
)
@click.option(
    "--baud",
    "-b",
    default="auto",
    show_default=True,
    metavar="RATE|auto",
    help="Serial baud rate, or 'auto' to try 9600, 38400, 19200, 57600, 115200.",
)
@click.option(
    "--timeout",
    "-t",
    type=click.FloatRange(min=0.1, max=600),
    default=5.0,
    show_default=True,
    metavar="SECONDS",
    help="Give up on a silent or misbehaving robot after this long.",
)
@click.option("--trace", is_flag=True, help="Print every packet, both ways, decoded and as hex, to stderr.")
@click.option("-v", "--verbose", count=True, help="Say more (repeatable).")
@click.option("-q", "--quiet", is_flag=True, help="Print only results and errors.")
@click.pass_context
def cli(
    ctx: click.Context,
    port: str | None,
    baud: str,
    timeout: float,
    trace: bool,
    verbose: int,
    quiet: bool,
) -> None:
    """Configure Pioneer-family robots (P2OS, AROS, ARCOS) and their parameter files.

    \b
    Examples:
      p2cfg demo                                  # the main job, on a simulated robot
      p2cfg --port /dev/ttyUSB0 identify          # who is on this serial port?
      p2cfg --port socket://127.0.0.1:8101 identify -o json
      p2cfg lookup --class Pioneer --subclass p3dx-sh --name Rover
      p2cfg validate params/

    Exit codes: 0 success, 1 invalid or failed, 2 usage error, 3 robot unreachable.
    """
    from p2cfg.cli._context import AppContext

    ctx.obj = AppContext(
        port=port,
        baud=baud,
        timeout=timeout,
        trace=trace,
        verbosity=-1 if quiet else verbose,
        typed=frozenset(name for name in ("timeout", "baud")
                        if ctx.get_parameter_source(name) is not click.core.ParameterSource.DEFAULT),
    )


def main(argv: list[str] | None = None) -> Any:
    """Entry point of the ``p2cfg`` console script."""
    return cli.main(args=argv, prog_name="p2cfg")
