"""Run the documentation's examples on the simulator (conventions: docs/development.md).

Each *session* (a section of a Markdown file, or one command's ``--help``) gets a fresh
scratch directory seeded with the files a reader is assumed to have (``SEEDS``), and runs
its examples there in document order.  Ports are replaced by simulated robots
(``substitute_ports``: the table is ``PORTS``).  A plain ``p2cfg ...`` line runs in-process
with click's CliRunner; a line using shell features runs with ``bash -c`` and a ``p2cfg`` on
PATH that is the package under test; ``p2cfg sim`` (a server) runs until it prints its
address and is then stopped with SIGINT.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import signal
import subprocess
import sys
import time
import traceback
from dataclasses import dataclass, field
from pathlib import Path

from tests.docs.examples import ELLIPSIS, ROOT, Example

DATA = ROOT / "tests" / "data"
#: the robots a document's ports are replaced by: in-process sim:// ports
ROVER = "sim://p3dx-sh?name=Rover"
SCOUT = "sim://p3dx-sh?name=Scout"
#: a prompt the runner answers: "... measured: VALUE" in a console transcript is typed input
ANSWERED_PROMPT = re.compile(r"measured: (\S+)$")
#: shell syntax that needs bash (outside quotes); brackets alone do not (no file matches them)
SHELL_SYNTAX = re.compile(r"[|&;<>`$*?~(){}]|^\s*\w+=")
#: argv prefixes that mean "the p2cfg under test"
P2CFG = (["p2cfg"], [".venv/bin/p2cfg"], ["python", "-m", "p2cfg"], ["python3", "-m", "p2cfg"],
         [".venv/bin/python", "-m", "p2cfg"])
SERVER_TIMEOUT = 20.0
#: sessions whose examples use git get a repository and an author
GIT = {"GIT_AUTHOR_NAME": "doc tests", "GIT_AUTHOR_EMAIL": "docs@example.invalid",
       "GIT_COMMITTER_NAME": "doc tests", "GIT_COMMITTER_EMAIL": "docs@example.invalid",
       "GIT_CONFIG_GLOBAL": "/dev/null", "GIT_CONFIG_NOSYSTEM": "1"}
BASH_TIMEOUT = 120.0


@dataclass(frozen=True)
class Servers:
    """TCP ports of the fixture's ``p2cfg sim`` processes (Rover and Scout, consecutive)."""

    rover: int
    scout: int


def port_for(url: str, servers: Servers) -> str:
    """PORTS: what a documented port becomes (a sim:// URL, or the fixture's TCP robots)."""
    url = url.strip("'\"")
    if url == "/dev/ttyUSB1":
        return SCOUT
    if re.fullmatch(r"/dev/tty\w+|COM\d+|/dev/pts/N", url):
        return ROVER
    m = re.fullmatch(r"(?:socket://|rfc2217://)?[\w.-]+:(\d+)(?:-(\d+))?", url)
    if m and m.group(2):
        return f"socket://127.0.0.1:{servers.rover}-{servers.scout}"
    if m:
        return f"socket://127.0.0.1:{servers.rover}"
    return url


def virtual_clock(url: str) -> str:
    """sim:// URLs run on the simulated clock (a calibration drive takes no real time)."""
    if not url.startswith("sim://") or "clock=" in url:
        return url
    return url + ("&" if "?" in url else "?") + "clock=virtual"


PORT_OPTION = re.compile(r"(--port(?:-range)?[= ]|(?<!\S)-p )(['\"]?)([^\s'\"]+)\2")
ENV_PORT = re.compile(r"(P2CFG_PORT=)(['\"]?)([^\s'\"]+)\2")
PATHS = {"/usr/local/Aria/params": "aria-params", ".venv/bin/p2cfg": "p2cfg",
         ".venv/bin/python": "python"}


def substitute_ports(command: str, servers: Servers) -> str:
    """The command as run here: every port replaced (PORTS), ARIA's directory a scratch one.

    A simulated robot runs at the rate ``--baud N`` names (9600 otherwise), as the robot an
    example is written for would.
    """
    baud = re.search(r"--baud[= ](\d+)", command)

    def repl(m: re.Match[str]) -> str:
        url = port_for(m.group(3), servers)
        if baud and url.startswith("sim://") and "baud=" not in url:
            url += ("&" if "?" in url else "?") + f"baud={baud.group(1)}"
        return f"{m.group(1)}'{virtual_clock(url)}'"

    command = ENV_PORT.sub(repl, PORT_OPTION.sub(repl, command))
    for old, new in PATHS.items():
        command = command.replace(old, new)
    return command


def needs_shell(command: str) -> bool:
    unquoted = re.sub(r"'[^']*'|\"[^\"]*\"", "''", command)
    return bool(SHELL_SYNTAX.search(unquoted)) or "\n" in command or "$" in command


def p2cfg_args(argv: list[str]) -> list[str] | None:
    for prefix in P2CFG:
        if argv[:len(prefix)] == prefix:
            return argv[len(prefix):]
    return None


# ------------------------------------------------------------------ output


def output_matches(expected: tuple[str, ...], actual: str) -> bool:
    """Line by line, trailing blanks ignored; a line ``...`` is any lines, ``...`` in a line any text."""
    pattern = []
    for line in expected:
        if line.strip() == ELLIPSIS:
            pattern.append(r"(?:[^\n]*\n)*?")
        else:
            parts = [re.escape(p) for p in line.rstrip().split(ELLIPSIS)]
            pattern.append("[^\\n]*".join(parts) + r"[ \t]*\n")
    text = "\n".join(line.rstrip() for line in actual.splitlines()) + "\n"
    return re.fullmatch("".join(pattern), text if actual.strip() else "") is not None


# ------------------------------------------------------------------ seeds


def _rop(source: str, name: str) -> str:
    """A vendor .rop file of the tests' data, made out for a p3dx-sh called ``name`` with the
    simulator's serial number (a serial that differs is another robot's)."""
    text = (DATA / "rop" / source).read_text(encoding="utf-8")
    text = re.sub(r"^SerNum \S+", lambda m: f"{'SerNum SIM0001':<{len(m.group(0))}}", text, flags=re.M)
    text = re.sub(r"^SubType \S+", lambda m: f"{'SubType p3dx-sh':<{len(m.group(0))}}", text,
                  flags=re.M)
    return re.sub(r"^Name \S+", lambda m: f"{'Name ' + name:<{len(m.group(0))}}", text, flags=re.M)


NAME_FILE = ("kind: robot-name\nname: {name}\nGeneral settings:\n  RobotRadius: {radius}\n")
SCHEMA = '{"type": "object", "required": ["kind"]}\n'


def _fleet(servers: Servers) -> str:
    return ("kind: fleet\ndefaults: {params: params/, simulator: true}\nrobots:\n"
            f"  - {{name: Rover, port: 'socket://127.0.0.1:{servers.rover}', "
            "image: images/Rover.flash.yaml}\n"
            f"  - {{name: Scout, port: 'socket://127.0.0.1:{servers.scout}', "
            "image: images/Scout.flash.yaml}\n")


def make_seed(cache: Path, servers: Servers) -> Path:
    """SEEDS: the files a reader of the docs is assumed to have, made once per test run."""
    from click.testing import CliRunner

    from p2cfg.cli import cli

    seed = cache / "seed"
    shutil.copytree(ROOT / "params", seed / "params")
    for d in ("docs", "images", "aria-params"):
        (seed / d).mkdir()
    texts = {
        "my-robots/Rover.yaml": NAME_FILE.format(name="Rover", radius=260),
        "my-robots/Scout.yaml": NAME_FILE.format(name="Scout", radius=255),
        "my/Rover.yaml": NAME_FILE.format(name="Rover", radius=260),
        "old/Rover.yaml": NAME_FILE.format(name="Rover", radius=250),
        "new/Rover.yaml": NAME_FILE.format(name="Rover", radius=260),
        "factory.rop": _rop("p3at-factory.rop", "Rover"),
        "tuned.rop": _rop("p3at-tuned.rop", "Rover"),
        "my.schema.json": SCHEMA,
        "data/robot.yaml": "kind: robot-name\n",
        "fleet.yaml": _fleet(servers),
    }
    for name, text in texts.items():
        (seed / name).parent.mkdir(parents=True, exist_ok=True)
        (seed / name).write_text(text, encoding="utf-8")
    for name in ("robot.urdf", "nav2_params.yaml"):  # hand-written descriptions (README: ros check)
        shutil.copy(ROOT / "tests" / "ros" / "data" / name, seed / name)
    for p in (DATA / "aria" / "lab").glob("*.p"):
        for d in ("lab", "old", "."):
            (seed / d).mkdir(exist_ok=True)
            shutil.copy(p, seed / d / p.name)
    runs = [["aria", "export", *map(str, sorted((seed / "params").glob("*.yaml"))), "--to",
             str(seed / "aria-params")],
            ["--port", virtual_clock(ROVER), "robot", "pull", str(seed / "Rover.flash.yaml")],
            ["robot", "convert", str(seed / "tuned.rop"), str(seed / "tuned.flash.yaml")],
            ["--port", f"127.0.0.1:{servers.rover}", "robot", "pull",
             str(seed / "images" / "Rover.flash.yaml")],
            ["--port", f"127.0.0.1:{servers.scout}", "robot", "pull",
             str(seed / "images" / "Scout.flash.yaml")]]
    runs.append(["--port", virtual_clock(ROVER), "robot", "pull", str(seed / "rover.rop"),
                 "--base", str(seed / "factory.rop")])
    for args in runs:
        result = CliRunner().invoke(cli, args)
        assert result.exit_code == 0, (args, result.output)
    for name in OPTIONAL_SEEDS:
        (seed / name).write_text(NAME_FILE.format(name="Rover", radius=260), encoding="utf-8")
    return seed


#: seed files given only to the sessions that name them (a second Rover name file in params/
#: would make ``validate params/ my-robots/`` report two override files for one robot)
OPTIONAL_SEEDS = ("params/Rover.yaml",)


#: files an example writes (so its session is not given a seed copy of them)
WRITES = [re.compile(p) for p in (
    r"robot pull (?:--\S+ )*(\S+\.(?:yaml|rop))", r"robot convert \S+ (\S+)", r"(?:-o|--out) (\S+\.yaml)",
    r"fleet init (?:--\S+ )*(\S+\.ya?ml)",
    r"> ?(\S+)", r"--svg (\S+)")]


def written_by(example: Example) -> set[str]:
    out = {m.group(1) for w in WRITES for m in w.finditer(example.command)}
    if re.search(r"robot pull\s*(?:$|#|--force)", example.command):
        out.add("Rover.flash.yaml")
    return out


# ------------------------------------------------------------------ running


@dataclass
class Outcome:
    exit_code: int
    output: str
    how: str  #: "in-process", "bash" or "server"


@dataclass
class Session:
    """One scratch directory where a session's examples run in order."""

    directory: Path
    servers: Servers
    bindir: Path
    env: dict[str, str] = field(default_factory=dict)

    @classmethod
    def start(cls, directory: Path, seed: Path, examples: list[Example], servers: Servers,
              bindir: Path) -> Session:
        own = set().union(*(written_by(e) for e in examples)) if examples else set()
        own |= {n for n in OPTIONAL_SEEDS if not any(n in e.command for e in examples)}
        directory.mkdir(parents=True)
        for item in seed.iterdir():
            target = directory / item.name
            if item.is_dir():
                shutil.copytree(item, target, ignore=lambda d, names: [
                    n for n in names if os.path.relpath(Path(d) / n, seed) in own])
            elif item.name not in own:
                shutil.copy(item, target)
        env = {"HOME": str(directory), "P2CFG_PORT": virtual_clock(ROVER)}
        if any(re.search(r"\bgit ", e.command) for e in examples):
            env.update(GIT)
            subprocess.run(["git", "init", "-q", str(directory)], check=True, env={**os.environ, **GIT})
        return cls(directory, servers, bindir, env)

    def run(self, example: Example) -> Outcome:
        command = substitute_ports(example.command, self.servers)
        m = re.fullmatch(r"export (\w+)=(\S+)", command)
        if m and len(shlex.split(m.group(2))) == 1:
            self.env[m.group(1)] = virtual_clock(shlex.split(m.group(2))[0])
            return Outcome(0, "", "in-process")
        if not needs_shell(command):
            args = p2cfg_args(shlex.split(command))
            if args is not None and args[:1] == ["sim"] and "--help" not in args:
                return self._server(args)
            if args is not None and not {"console", "demo"} & set(args):
                return self._in_process(args, example)
        return self._bash(command)

    def _full_env(self) -> dict[str, str]:
        env = {k: v for k, v in os.environ.items() if not k.startswith("P2CFG")}
        env.update(self.env)
        env["PATH"] = f"{self.bindir}{os.pathsep}{env.get('PATH', '')}"
        return env

    def _in_process(self, args: list[str], example: Example) -> Outcome:
        from click.testing import CliRunner

        from p2cfg.cli import cli

        answers = [m.group(1) for line in example.expected or ()
                   if (m := ANSWERED_PROMPT.search(line))]
        env: dict[str, str | None] = {k: None for k in os.environ if k.startswith("P2CFG")}
        env.update(self.env)
        cwd = os.getcwd()
        os.chdir(self.directory)
        try:
            result = CliRunner().invoke(cli, args, env=env, input="".join(a + "\n" for a in answers),
                                        prog_name="p2cfg")
        finally:
            os.chdir(cwd)
        output = result.output
        if result.exception is not None and not isinstance(result.exception, SystemExit):
            output += "".join(traceback.format_exception(result.exception))
        return Outcome(result.exit_code, output, "in-process")

    def _bash(self, command: str) -> Outcome:
        proc = subprocess.run(["bash", "-c", command], cwd=self.directory, env=self._full_env(),
                              stdin=subprocess.DEVNULL, stdout=subprocess.PIPE,
                              stderr=subprocess.STDOUT, text=True, timeout=BASH_TIMEOUT)
        return Outcome(proc.returncode, proc.stdout, "bash")

    def _server(self, args: list[str]) -> Outcome:
        """``p2cfg sim``: passes when it prints its address; then stopped with SIGINT."""
        if "--pty" not in args:
            args = [("127.0.0.1:0" if i and args[i - 1] == "--listen" else a)
                    for i, a in enumerate(args)]
            if "--listen" not in args:
                args += ["--listen", "127.0.0.1:0"]
        proc = subprocess.Popen([sys.executable, "-m", "p2cfg", *args], cwd=self.directory,
                                env=self._full_env(), stdin=subprocess.DEVNULL,
                                stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        try:
            assert proc.stdout is not None
            first = proc.stdout.readline()
            deadline = time.monotonic() + SERVER_TIMEOUT
            if first and proc.poll() is None:
                proc.send_signal(signal.SIGINT)
            out, err = proc.communicate(timeout=max(1.0, deadline - time.monotonic()))
        finally:
            if proc.poll() is None:
                proc.kill()
                proc.wait()
        code = proc.returncode if first else (proc.returncode or 1)
        return Outcome(code, first + out + err, "server")


def start_servers(count_tries: int = 20) -> tuple[list[subprocess.Popen[str]], Servers]:
    """Two ``p2cfg sim`` processes, Rover and Scout, on consecutive TCP ports."""
    for _ in range(count_tries):
        rover = _sim_process(["--listen", "127.0.0.1:0", "--name", "Rover"])
        port = int(rover[1].rsplit(":", 1)[1])
        scout = _sim_process(["--listen", f"127.0.0.1:{port + 1}", "--name", "Scout"])
        if scout[1]:
            return [rover[0], scout[0]], Servers(port, port + 1)
        stop_servers([rover[0], scout[0]])
    raise RuntimeError("no two consecutive free TCP ports for the fixture robots")


def _sim_process(args: list[str]) -> tuple[subprocess.Popen[str], str]:
    proc = subprocess.Popen([sys.executable, "-m", "p2cfg", "sim", *args], stdin=subprocess.DEVNULL,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    assert proc.stdout is not None
    return proc, proc.stdout.readline().strip()


def stop_servers(procs: list[subprocess.Popen[str]]) -> None:
    for proc in procs:
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
    for proc in procs:
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        if proc.stdout:
            proc.stdout.close()


def make_bindir(directory: Path) -> Path:
    """A PATH directory where ``p2cfg`` and ``python`` are the interpreter running the tests."""
    directory.mkdir(parents=True, exist_ok=True)
    scripts = {"p2cfg": f'exec "{sys.executable}" -m p2cfg "$@"\n',
               "python": f'exec "{sys.executable}" "$@"\n',
               "python3": f'exec "{sys.executable}" "$@"\n'}
    for name, body in scripts.items():
        path = directory / name
        path.write_text("#!/bin/sh\n" + body)
        path.chmod(0o755)
    return directory
