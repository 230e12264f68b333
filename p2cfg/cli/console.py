"""``p2cfg console``: an interactive prompt on an open robot connection.

Threads: the main thread reads lines (readline: history, tab completion);
one I/O thread owns the :class:`~p2cfg.link.Link` entirely: it sends what the
main thread queues, reads and prints decoded packets as they arrive, and
pulses the watchdog while idle (``Link.events`` calls ``keepalive``).  So the
link is never touched by two threads.  Packet lines printed while a prompt is
showing clear the prompt line, print, and redraw the prompt with what was
typed so far.
"""

from __future__ import annotations

import os
import queue
import signal
import sys
import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import click

from p2cfg.cli._context import get_app, handle_errors
from p2cfg.cli.command import safety_options

PROMPT = "p2cfg> "
CONSOLE_WORDS = ("help", "quit", "exit", "sips")
CONSOLE_HELP = """\
Type a command name or number and its argument, as for 'p2cfg command':
  SONAR 0            SETV 500          DIGOUT 0xFF,0x0F     CONFIG
  SAY \\1\\6\\2\\105     (string arguments take C escapes, or 0x + hex)
Console commands:
  help               this text and the command names
  help NAME          all about one command (number, argument, meaning, firmware)
  sips on|off|SECS   show SIPs (at most one line per SECS, default 1), or hide them
  quit, exit, Ctrl-D close the connection (CLOSE sent) and leave
Packets are shown as they arrive; SIPs summarised.  Commands that can move the
robot ask for confirmation once per session (unless --allow-motion)."""


@dataclass
class _Job:
    number: int
    arg: Any
    nul: bool
    #: the line printed once it is sent
    sent_line: str = ""
    done: threading.Event = field(default_factory=threading.Event)
    error: BaseException | None = None


class Console:
    def __init__(
        self,
        link: Any,
        *,
        allow_motion: bool = False,
        raw: bool = False,
        sip_interval: float = 1.0,
        out: Any = None,
        rl: Any = None,
    ) -> None:
        self.link = link
        self.allow_motion = allow_motion
        self.raw = raw
        self.sip_interval = sip_interval
        self.out = out or sys.stdout
        self.rl = rl
        self.tty = bool(getattr(self.out, "isatty", lambda: False)())
        self.dumb = os.environ.get("TERM", "") in ("", "dumb")
        self.jobs: queue.Queue[_Job] = queue.Queue()
        self.stop = threading.Event()
        self.lock = threading.Lock()
        self.error: BaseException | None = None
        self.prompt_showing = ""
        self._last_sip_shown: float | None = None
        self._sips_skipped = 0
        self._sip_state: tuple[bool, bool] | None = None
        self.thread = threading.Thread(target=self._io_loop, name="p2cfg-console-io",
                                       daemon=True)

    # ------------------------------------------------------------ output

    def emit(self, lines: list[str]) -> None:
        """Print lines without wrecking a prompt being typed at."""
        with self.lock:
            prompt = self.prompt_showing
            if prompt and self.tty:
                typed = self.rl.get_line_buffer() if self.rl is not None else ""
                clear = ("\r" + " " * (len(prompt) + len(typed)) + "\r" if self.dumb
                         else "\r\x1b[K")
                self.out.write(clear + "".join(line + "\n" for line in lines) + prompt + typed)
            else:
                self.out.write("".join(line + "\n" for line in lines))
            self.out.flush()

    def _show(self, event: Any, now: float) -> None:
        from p2cfg.protocol import SipReceived
        from p2cfg.replies import event_lines

        if isinstance(event, SipReceived):
            if self.sip_interval <= 0:
                return
            sip = event.sip
            state = (sip.moving, sip.motors_enabled)
            due = (self._last_sip_shown is None
                   or now - self._last_sip_shown >= self.sip_interval
                   or state != self._sip_state)
            if not due:
                self._sips_skipped += 1
                return
            line = event_lines(event)[0]
            if self._sips_skipped:
                line += f"  (+{self._sips_skipped} more)"
            self._last_sip_shown = now
            self._sips_skipped = 0
            self._sip_state = state
            self.emit([line])
            return
        self.emit(event_lines(event))

    # ------------------------------------------------------------ the I/O thread

    def _io_loop(self) -> None:
        from p2cfg.errors import P2cfgError

        try:
            while not self.stop.is_set():
                while True:
                    try:
                        job = self.jobs.get_nowait()
                    except queue.Empty:
                        break
                    try:
                        self.link.send(job.number, job.arg, nul=job.nul)
                        if job.sent_line:
                            self.emit([job.sent_line])
                    except P2cfgError as exc:
                        job.error = exc
                        raise
                    finally:
                        job.done.set()
                for event in self.link.events(0.1):
                    self._show(event, self.link.clock())
                    if self.stop.is_set():
                        break
        except P2cfgError as exc:
            self.error = exc
            self.stop.set()
            self.emit([f"error: {exc}"])
            with self.lock:
                waiting = bool(self.prompt_showing)
            if waiting and threading.current_thread() is not threading.main_thread():
                # wake the main thread out of input() (run() catches the interrupt)
                try:
                    os.kill(os.getpid(), signal.SIGINT)
                except (OSError, AttributeError, ValueError):  # pragma: no cover
                    pass

    # ------------------------------------------------------------ input

    def ask(self, prompt: str, reader: Callable[[str], str]) -> str:
        with self.lock:
            self.prompt_showing = prompt
        try:
            return reader(prompt)
        finally:
            with self.lock:
                self.prompt_showing = ""

    def send(self, job: _Job) -> bool:
        self.jobs.put(job)
        while not job.done.wait(0.1):
            if self.stop.is_set() or not self.thread.is_alive():
                return False
        return job.error is None

    def handle(self, line: str, reader: Callable[[str], str]) -> bool:
        """Run one input line; False when the console should end."""
        text = line.strip()
        if not text:
            return True
        word, _, rest = text.partition(" ")
        rest = rest.strip()
        low = word.lower()
        if low in ("quit", "exit"):
            return False
        if low in ("help", "?"):
            self._help(rest)
            return True
        if low == "sips":
            self._set_sips(rest)
            return True
        return self._send_line(word, rest, reader)

    def _help(self, name: str) -> None:
        """``help [NAME]``: all about one command, or the console help and every command."""
        from p2cfg.commandtable import COMMANDS, ArgumentSyntaxError, help_text, lookup
        from p2cfg.text import safe

        if not name:
            names = [f"{s.number}:{s.name}" for s in COMMANDS]
            rows = [" ".join(f"{n:<18}" for n in names[i:i + 4]).rstrip()
                    for i in range(0, len(names), 4)]
            self.emit(CONSOLE_HELP.splitlines() + ["Commands:"] + ["  " + r for r in rows])
            return
        try:
            number, spec = lookup(name)
        except ArgumentSyntaxError as exc:
            self.emit([f"error: {safe(str(exc))}"])
            return
        if spec is None:
            self.emit([f"command number {number} is not in the table"])
        else:
            self.emit(help_text(spec).splitlines())

    def _set_sips(self, arg: str) -> None:
        """``sips on|off|SECONDS``: show SIPs (at most one line per SECONDS) or hide them."""
        arg = arg.lower()
        if arg in ("off", "0"):
            self.sip_interval = 0.0
        elif arg in ("on", ""):
            self.sip_interval = 1.0
        else:
            try:
                self.sip_interval = max(0.05, float(arg))
            except ValueError:
                self.emit(["usage: sips on|off|SECONDS"])
                return
        self.emit(["SIPs hidden" if self.sip_interval <= 0 else
                   f"SIPs shown at most every {self.sip_interval:g} s"])

    def _prepare(self, word: str, rest: str) -> Any:
        """The command typed, checked and encoded (motion is asked about later); None, with
        the error printed, when it is refused or cannot be read."""
        from p2cfg.commandtable import ArgumentSyntaxError, lookup, parse_bytes, prepare
        from p2cfg.errors import RefusedCommand
        from p2cfg.protocol import Arg
        from p2cfg.text import safe

        try:
            _number, spec = lookup(word)
            data = None
            arg_text: str | None = rest or None
            if rest and (spec is not None and spec.arg is Arg.STR):
                data, arg_text = parse_bytes(rest), None
            return prepare(word, arg_text, data=data, allow_motion=True, raw=self.raw)
        except (ArgumentSyntaxError, RefusedCommand) as exc:
            self.emit([f"error: {safe(str(exc))}"] + ([f"  hint: {safe(exc.hint)}"]
                                                    if exc.hint else []))
            return None

    def _motion_allowed(self, prepared: Any, reader: Callable[[str], str]) -> bool:
        """Ask once per session before the first command that can move the robot."""
        if not prepared.moves or self.allow_motion:
            return True
        answer = self.ask(
            f"{prepared.describe()} can move the robot or enable its motors. "
            "Allow motion commands for this session? [y/N] ", reader)
        if answer.strip().lower() not in ("y", "yes"):
            self.emit(["not sent"])
            return False
        self.allow_motion = True
        return True

    def _send_line(self, word: str, rest: str, reader: Callable[[str], str]) -> bool:
        """A client command typed at the prompt: check, confirm motion, send; False after
        the link failed or CLOSE was sent."""
        from p2cfg.commandtable import BY_NAME

        prepared = self._prepare(word, rest)
        if prepared is None or not self._motion_allowed(prepared, reader):
            return True
        job = _Job(prepared.number, prepared.arg, prepared.nul,
                   f"sent {prepared.describe()}: {prepared.frame_hex}")
        if not self.send(job):
            return False
        if prepared.spec is not None and prepared.spec is BY_NAME["CLOSE"]:
            self.emit(["session closed"])
            return False
        return True

    def run(self, reader: Callable[[str], str] = input) -> None:
        self.thread.start()
        try:
            while not self.stop.is_set():
                try:
                    line = self.ask(PROMPT, reader)
                    if not self.handle(line, reader):
                        break
                except EOFError:
                    self.emit([""])
                    break
                except KeyboardInterrupt:
                    if self.stop.is_set():
                        break
                    self.emit(["", "(quit or Ctrl-D leaves)"])
        finally:
            self.stop.set()
            self.thread.join(5)


def _setup_readline(history: str | None) -> Any:
    try:
        import readline
    except ImportError:  # Windows without pyreadline
        return None
    from p2cfg.commandtable import names

    words = sorted(set(names()) | {w.upper() for w in CONSOLE_WORDS})

    def complete(text: str, state: int) -> str | None:
        buf = readline.get_line_buffer()
        before = buf[: readline.get_begidx()].strip().lower()
        if before not in ("", "help", "?"):
            return None
        matches = [w for w in words if w.startswith(text.upper())]
        if text and text == text.lower():
            matches = [w.lower() for w in matches]
        # CPython's readline appends nothing to a completion: add the space ourselves
        matches = [w + " " for w in matches]
        return matches[state] if state < len(matches) else None

    readline.set_completer(complete)
    readline.set_completer_delims(" \t\n")
    if "libedit" in (readline.__doc__ or ""):
        readline.parse_and_bind("bind ^I rl_complete")
    else:
        readline.parse_and_bind("tab: complete")
    if history:
        try:
            readline.read_history_file(history)
        except OSError:
            pass
    return readline


@click.command()
@safety_options
@click.option("--history", metavar="FILE", type=click.Path(dir_okay=False),
              envvar="P2CFG_HISTORY",
              help="Load and save the line history in FILE (default $P2CFG_HISTORY; "
              "none: history for this session only).")
@click.option("--sip-interval", type=click.FloatRange(min=0), default=1.0, show_default=True,
              metavar="SECONDS", help="Show at most one SIP line per SECONDS (0 hides SIPs).")
@handle_errors
def console(allow_motion: bool, raw: bool, history: str | None, sip_interval: float) -> None:
    """Interactive console: send commands and watch packets on an open connection.

    Type a command as for 'p2cfg command' (SONAR 0, SETV 500, CONFIG);
    'help NAME' explains one; tab completes names; Ctrl-D or 'quit' closes
    the connection (CLOSE sent).  Packets are printed decoded as they arrive
    (SIPs at most once a second) and the watchdog is pulsed while idle.  The
    first command that can move the robot asks for confirmation, unless
    --allow-motion was given; --raw allows unknown numbers and HOSTBAUD,
    RESET, MAINTENANCE, SKRMAINT.

    \b
    Examples:
      p2cfg console
      p2cfg --port /dev/ttyUSB0 console --history ~/.p2cfg_history
      p2cfg --port socket://127.0.0.1:8101 console --sip-interval 0

    Exit codes: 0 closed normally, 3 no robot answered or the connection was lost.
    """
    from p2cfg.link import Link
    from p2cfg.text import safe

    app = get_app()
    link = Link(app.port_url, **app.link_options())
    try:
        info = link.connect()
        rl = _setup_readline(history) if sys.stdin.isatty() else None
        ident = info.identity
        click.echo(f"connected to {safe(ident.name)} ({safe(ident.robot_class)} "
                   f"{safe(ident.subclass)}) on {safe(info.port)}; "
                   "'help' lists commands, 'quit' or Ctrl-D leaves")
        con = Console(link, allow_motion=allow_motion, raw=raw, sip_interval=sip_interval, rl=rl)
        try:
            con.run()
        except KeyboardInterrupt:
            if con.error is None:  # a real Ctrl-C, not the I/O thread's wake-up call
                raise
        finally:
            if rl is not None and history:
                try:
                    rl.write_history_file(history)
                except OSError as exc:
                    app.info(f"note: cannot save the history to {safe(history)}: {exc}")
        if con.error is not None:
            raise con.error
    finally:
        link.close()
    click.echo("closed")
