"""Shared state and helpers for the CLI commands.

Only this package prints or exits.  Library errors (``P2cfgError``) become a
message on stderr and their exit code in :func:`handle_errors`.
"""

from __future__ import annotations

import contextlib
import functools
import json
import sys
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any, TypeVar

import click

from p2cfg.errors import P2cfgError

F = TypeVar("F", bound=Callable[..., Any])

DEFAULT_PORT = "sim://p3dx-sh"


@dataclass
class AppContext:
    port: str | None = None
    baud: str = "auto"
    timeout: float = 5.0
    trace: bool = False
    verbosity: int = 0
    #: the global options the user gave (``timeout``, ``baud``): they beat a fleet file's values
    typed: frozenset[str] = frozenset()
    _closers: list[Callable[[], None]] = field(default_factory=list)

    _default_noted: bool = False

    @property
    def port_url(self) -> str:
        if self.port:
            return self.port
        if not self._default_noted:
            # say so: configuring the simulator while thinking it is the robot is a classic
            self._default_noted = True
            self.info(f"note: no --port (or $P2CFG_PORT) given: using p2cfg's simulated robot {DEFAULT_PORT}")
        return DEFAULT_PORT

    def baud_rates(self) -> list[int] | None:
        """``None`` for auto, else the one rate asked for."""
        if self.baud.lower() == "auto":
            return None
        try:
            rate = int(self.baud)
        except ValueError:
            raise click.BadParameter(
                f"{self.baud!r} is not a baud rate; give a number such as 9600 or 'auto'",
                param_hint="--baud",
            ) from None
        if rate <= 0:
            raise click.BadParameter("the baud rate must be positive", param_hint="--baud")
        return [rate]

    def trace_writer(self) -> Callable[[str], None] | None:
        if not self.trace:
            return None

        def write(line: str) -> None:
            click.echo(line, err=True)

        return write

    def link_options(self) -> dict[str, Any]:
        """The keyword arguments of :class:`p2cfg.link.Link` from the global options."""
        return {"baud_rates": self.baud_rates(), "timeout": self.timeout,
                "trace": self.trace_writer(), "log": self.debug}

    def info(self, message: str) -> None:
        """A progress or context line on stderr (hidden by -q)."""
        if self.verbosity >= 0:
            click.echo(message, err=True)

    def debug(self, message: str) -> None:
        if self.verbosity >= 1:
            click.echo(message, err=True)


def get_app(ctx: click.Context | None = None) -> AppContext:
    ctx = ctx or click.get_current_context()
    obj = ctx.find_object(AppContext)
    if obj is None:  # a command invoked without the group (tests)
        obj = AppContext()
        ctx.obj = obj
    return obj


def handle_errors(func: F) -> F:
    """Turn library errors into a message and their documented exit code.

    With ``-o json`` the error is also printed on stdout as the command's one
    JSON document (see :func:`error_document`), unless the command already
    printed its document.
    """

    @functools.wraps(func)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        formats = {kwargs.get("output"), kwargs.get("fmt")} - {None}
        if formats:
            _root_meta()[_JSON_WANTED] = "json" in formats
        try:
            return func(*args, **kwargs)
        except P2cfgError as exc:
            fail(exc)
        except RecursionError:  # the last line of defence; the readers refuse deep input first
            from p2cfg.errors import InvalidParams

            fail(InvalidParams("the input is nested too deeply to process",
                               hint="a parameter file or schema needs no more than a few levels"))
        except KeyboardInterrupt:
            click.echo("p2cfg: interrupted", err=True)
            emit_error_json("interrupted", "interrupted (Ctrl-C)", 130)
            sys.exit(130)

    return wrapper  # type: ignore[return-value]


@contextlib.contextmanager
def usage_errors() -> Iterator[None]:
    """The errors raised inside are about an argument the user typed (an input file that
    is not valid, a missing or malformed option): usage errors, exit 2 (as the help says)."""
    from p2cfg.errors import EXIT_USAGE

    try:
        yield
    except P2cfgError as exc:
        exc.exit_code = EXIT_USAGE
        raise


def fail(exc: P2cfgError) -> None:
    from p2cfg.text import safe

    message = safe(str(exc), keep_newlines=True)
    hint = safe(exc.hint, keep_newlines=True) if exc.hint else ""
    click.echo(f"p2cfg: error: {message}", err=True)
    if hint:
        click.echo(f"  hint: {hint}", err=True)
    emit_error_json(exc.code, message, exc.exit_code, hint)
    sys.exit(exc.exit_code)


# ---------------------------------------------------------------- one JSON document

_JSON_WANTED = "p2cfg.json_wanted"
_JSON_PRINTED = "p2cfg.json_printed"


def _root_meta() -> dict[str, Any]:
    ctx = click.get_current_context(silent=True)
    return ctx.find_root().meta if ctx is not None else {}


def json_wanted_in(args: list[str]) -> bool:
    """Whether command-line ``args`` ask for ``-o json`` (or validate's ``-f json``).

    Used only when click refuses the arguments, before any command has seen
    its own ``--output``.
    """
    for i, arg in enumerate(args):
        if arg == "--":
            break
        if arg in ("-o", "--output", "-f", "--format"):
            if i + 1 < len(args) and args[i + 1] == "json":
                return True
        elif arg in ("-ojson", "-fjson", "--output=json", "--format=json"):
            return True
    return False


def error_document(code: str, message: str, exit_code: int, hint: str = "") -> dict[str, Any]:
    """The JSON document of a command that failed or was refused."""
    error: dict[str, Any] = {"code": code, "message": message, "exit": exit_code}
    if hint:
        error["hint"] = hint
    return {"ok": False, "error": error}


def outcome(ok: bool, code: str = "", message: str = "", exit_code: int = 1) -> dict[str, Any]:
    """``ok`` and, when not ok, the error object: for a command's own result document."""
    if ok:
        return {"ok": True}
    return error_document(code, message, exit_code)


def emit_error_json(code: str, message: str, exit_code: int, hint: str = "",
                    *, wanted: bool | None = None) -> None:
    """Print the error document on stdout if JSON is wanted and none was printed yet."""
    meta = _root_meta()
    if wanted is None:
        wanted = bool(meta.get(_JSON_WANTED))
    if wanted and not meta.get(_JSON_PRINTED):
        echo_json(error_document(code, message, exit_code, hint))


def output_option(func: F) -> F:
    """``-o text|json`` for a command that prints results."""
    return click.option(
        "-o",
        "--output",
        type=click.Choice(["text", "json"]),
        default="text",
        show_default=True,
        help="Output format: text for people, json for scripts.",
    )(func)


def _finite(data: Any) -> Any:
    """NaN and infinities as YAML spells them (JSON has no such numbers)."""
    if isinstance(data, float) and data != data:
        return ".nan"
    if isinstance(data, float) and data in (float("inf"), float("-inf")):
        return ".inf" if data > 0 else "-.inf"
    if isinstance(data, dict):
        return {k: _finite(v) for k, v in data.items()}
    if isinstance(data, (list, tuple)):
        return [_finite(v) for v in data]
    return data


def echo_json(data: Any) -> None:
    """Print one JSON document (strict JSON: no NaN/Infinity, ASCII only)."""
    _root_meta()[_JSON_PRINTED] = True
    click.echo(json.dumps(_finite(data), indent=2, sort_keys=False, ensure_ascii=True,
                          allow_nan=False))
