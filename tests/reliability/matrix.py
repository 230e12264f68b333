"""The fault matrix: every simulator fault crossed with every command that talks to a robot.

This module is the single source of truth shared by the tests
(``tests/reliability/test_fault_matrix.py``) and the generator of
``docs/reliability.md`` (``python -m bench.reliability``):

* :data:`ROWS` and :data:`COMMANDS` span the matrix;
* :data:`EXPECTED` says, per cell, which outcomes are acceptable;
* :func:`run_cells` runs cells as real ``python -m p2cfg`` subprocesses, several at
  a time (most failing cells spend their time waiting for ``--timeout``);
* :func:`violations` judges one result against its cell's expectation;
* :func:`render_table` renders the deterministic table from the expectations
  (so the doc is true exactly when every matrix test passes).

Nothing here depends on pytest.
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

from tests.loadsafe import LOADED

ROOT = Path(__file__).resolve().parents[2]

#: the client's --timeout in every cell, and the slack allowed on top of it (what
#: ``python -m bench.reliability`` measures and docs/reliability.md states)
TIMEOUT = 3.0
SLACK = 2.0
#: the slack in the test suite, which runs in parallel on a loaded machine (where a healthy
#: cell, 0.3 s of CPU, took 6 s): it catches a hang, the bench measures the 2 s
SUITE_SLACK = LOADED
#: hard limit for one subprocess (a hang shows as a violation, not a stuck suite)
HARD_LIMIT = TIMEOUT + 12.0
#: the limit :func:`run` applies: HARD_LIMIT for the bench; the suite's conftest raises it to
#: SUITE_KILL_LIMIT, so that a cell a loaded machine slowed down is judged, not killed as hung
KILL_LIMIT = HARD_LIMIT
SUITE_KILL_LIMIT = TIMEOUT + 120.0
#: start-ups of a bare ``p2cfg --version`` the suite allows on top of SUITE_SLACK
STARTUPS = 4.0
_startup: list[float] = []  # [measured at (monotonic), seconds]


def startup_seconds() -> float:
    """How long a bare ``p2cfg --version`` takes now: the machine's load, measured (cached 20 s)."""
    now = time.monotonic()
    if not _startup or now - _startup[0] > 20.0:
        secs = run(p2cfg_argv() + ["--version"])[3]
        _startup[:] = [time.monotonic(), secs]
    return _startup[1]


def suite_slack() -> float:
    """The seconds over --timeout the suite allows: SUITE_SLACK plus STARTUPS start-ups measured
    now, so the bound grows with the load and still catches a hang or a second --timeout."""
    return SUITE_SLACK + STARTUPS * startup_seconds()

MODEL = "p3dx-sh"
NAME = "Matrix"
#: the value a push writes (the simulator's default TransVelMax differs)
PUSH_FIELD = "TransVelMax"
PUSH_VALUE = 777


@dataclass(frozen=True)
class Row:
    label: str  # as shown in the doc
    fault: str  # the sim:// fault= spec ('' for none)
    args: tuple[str, ...] = ()  # extra global options (before the command)


ROWS: tuple[Row, ...] = (
    Row("none (baseline)", ""),
    Row("garbage:0.3", "garbage:0.3"),
    Row("badchecksum:2", "badchecksum:2"),
    Row("badchecksum:2, --baud 9600", "badchecksum:2", ("--baud", "9600")),
    Row("drop:0.02", "drop:0.02"),
    Row("delay:0.3 (under the 0.4 s reply timeout)", "delay:0.3"),
    Row("delay:0.5 (over the 0.4 s reply timeout)", "delay:0.5"),
    Row("silent", "silent"),
    Row("connected", "connected"),
    Row("baud:38400, --baud auto", "baud:38400", ("--baud", "auto")),
    Row("baud:38400, --baud 9600", "baud:38400", ("--baud", "9600")),
    Row("disconnect:handshake", "disconnect:handshake"),
    Row("disconnect:config", "disconnect:config"),
    Row("disconnect:command", "disconnect:command"),
    Row("ignore:SETV", "ignore:SETV"),
    Row("stall:0 (stalled at once; nothing here drives)", "stall:0"),
    Row("bump:0 (bumper hit at once; nothing here drives)", "bump:0"),
)
ROW_BY_LABEL = {r.label: r for r in ROWS}

#: column label -> argv after the global options ({file} is the cell's image path)
COMMANDS: dict[str, tuple[str, ...]] = {
    "identify": ("identify",),
    "lookup": ("lookup",),
    "robot show": ("robot", "show"),
    "robot pull": ("robot", "pull", "{file}"),
    "robot push": ("robot", "push", "{file}"),
}


@dataclass(frozen=True)
class Expect:
    """One acceptable outcome: exit 0 with the command's correct output, or a clean failure."""

    code: int  # 0, 1 or 3
    label: str  # the doc's text: "recovered", "exit 3: handshake failed", ...
    pattern: str = ""  # a regex the error message must match (failures only)

    def matches(self, res: CellResult) -> bool:
        if res.code != self.code:
            return False
        if self.code == 0:
            return True
        return bool(re.search(self.pattern, res.error_text, re.I | re.S))


RECOVERED = Expect(0, "recovered")
#: the handshake did not complete (silence, wrong baud, replies always late)
UNREACHABLE = Expect(3, "exit 3: no robot connection", r"no robot connection|handshake|timed out|no answer|did not answer")
#: the link went away in the middle
LOST = Expect(3, "exit 3: link lost", r"lost|closed|disconnect|failed while|went away|handshake|no robot connection")
#: no (whole) CONFIG came back: nothing to show or pull
NO_CONFIG = Expect(3, "exit 3: no CONFIG", r"CONFIG")
NOT_VERIFIED = Expect(1, "exit 1: refused by the robot", r"refused by the robot")
#: a push whose link went away part-way: `robot push` documents exit 1 (the values may be
#: half applied, so it is an unverified push); the README's exit 3 also fits ("stopped answering")
LOST_PUSH = Expect(1, "exit 1: link lost, not verified", r"lost|closed|disconnect|not verified|failed while")

ALL_CMDS = tuple(COMMANDS)
_ROBOT_CMDS = ("robot show", "robot pull", "robot push")


def _row(label: str, **per_cmd: tuple[Expect, ...]) -> dict[tuple[str, str], tuple[Expect, ...]]:
    out = {}
    default = per_cmd.pop("default", (RECOVERED,))
    for cmd in ALL_CMDS:
        out[(label, cmd)] = per_cmd.get(cmd.replace(" ", "_"), default)
    return out


#: (row label, command) -> acceptable outcomes (the first is the one documented first)
EXPECTED: dict[tuple[str, str], tuple[Expect, ...]] = {}
EXPECTED.update(_row("none (baseline)"))
EXPECTED.update(_row("garbage:0.3"))
EXPECTED.update(_row("badchecksum:2"))
EXPECTED.update(_row("badchecksum:2, --baud 9600"))
# 2 % of bytes lost: a 200-byte CONFIG rarely survives whole; identify and lookup
# need only SYNC2, the robot commands need CONFIG.  How many draws the seeded
# random generator makes depends on timing, so either outcome is acceptable.
EXPECTED.update(_row("drop:0.02", default=(RECOVERED, NO_CONFIG)))
EXPECTED.update(_row("delay:0.3 (under the 0.4 s reply timeout)"))
EXPECTED.update(_row("delay:0.5 (over the 0.4 s reply timeout)", default=(UNREACHABLE, RECOVERED)))
EXPECTED.update(_row("silent", default=(UNREACHABLE,)))
EXPECTED.update(_row("connected"))
EXPECTED.update(_row("baud:38400, --baud auto"))
EXPECTED.update(_row("baud:38400, --baud 9600", default=(UNREACHABLE,)))
EXPECTED.update(_row("disconnect:handshake", default=(LOST,)))
# half a CONFIG, then nothing: identify/lookup may report the robot without CONFIG
EXPECTED.update(_row("disconnect:config", default=(LOST, RECOVERED), robot_show=(LOST, NO_CONFIG),
                     robot_pull=(LOST, NO_CONFIG), robot_push=(LOST, NO_CONFIG)))
EXPECTED.update(_row("disconnect:command", robot_push=(LOST_PUSH, LOST)))
EXPECTED.update(_row("ignore:SETV", robot_push=(NOT_VERIFIED,)))
EXPECTED.update(_row("stall:0 (stalled at once; nothing here drives)"))
EXPECTED.update(_row("bump:0 (bumper hit at once; nothing here drives)"))

#: cells that show a bug in someone else's code: (row, command) -> what happens.
#: The test of such a cell is xfail(strict=True); the doc shows "BUG".
KNOWN_BUGS: dict[tuple[str, str], str] = {}


def expect_label(cell: tuple[str, str]) -> str:
    return " or ".join(e.label for e in EXPECTED[cell])


# ----------------------------------------------------------------------------- running


@dataclass
class CellResult:
    row: str
    command: str
    argv: list[str]
    code: int | None  # None: killed at HARD_LIMIT
    stdout: str
    stderr: str
    seconds: float
    file_before: bytes | None = None  # push: the image before; pull: None
    file_after: bytes | None = None  # the cell's file afterwards (None: absent)
    skipped: str = ""
    notes: list[str] = field(default_factory=list)

    @property
    def error_text(self) -> str:
        return self.stderr

    def first_error(self) -> str:
        for line in self.stderr.splitlines():
            if line.startswith("p2cfg: error:"):
                return line[len("p2cfg: error:"):].strip()
        return ""


def sim_url(fault: str, *, name: str = NAME, model: str = MODEL, extra: str = "") -> str:
    url = f"sim://{model}?name={name}&pace=0"
    if fault:
        url += f"&fault={fault}"
    if extra:
        url += "&" + extra
    return url


def p2cfg_argv() -> list[str]:
    return [sys.executable, "-m", "p2cfg"]


def child_env() -> dict[str, str]:
    env = dict(os.environ)
    env.pop("P2CFG_PORT", None)
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    env["NO_COLOR"] = "1"
    env["PYTHONWARNINGS"] = "default"
    return env


def command_available(command: str) -> str:
    """'' when ``command`` (a column label) can run, else the reason it cannot."""
    from p2cfg.cli import COMMANDS as CLI

    top = command.split()[0]
    try:
        import importlib.util

        if importlib.util.find_spec(CLI[top][0]) is None:
            return f"`p2cfg {top}` does not exist yet ({CLI[top][0]} missing)"
    except ModuleNotFoundError:
        return f"`p2cfg {top}` does not exist yet"
    if command.startswith("robot "):
        sub = command.split()[1]
        try:
            import importlib

            group = getattr(importlib.import_module(CLI[top][0]), CLI[top][1])
        except Exception as exc:  # noqa: BLE001 - someone else's module failed to import
            return f"`p2cfg {top}` cannot be imported: {type(exc).__name__}: {exc}"
        if sub not in getattr(group, "commands", {}):
            return f"`p2cfg {command}` does not exist yet"
    return ""


def sim_available() -> str:
    """'' when the sim:// handler exists, else why not."""
    import importlib.util

    try:
        if importlib.util.find_spec("p2cfg.sim") is None:
            return "p2cfg.sim is missing"
        import p2cfg.sim as sim

        if not hasattr(sim, "install"):
            return "p2cfg.sim.install (the sim:// handler) does not exist yet"
    except Exception as exc:  # noqa: BLE001
        return f"p2cfg.sim cannot be imported: {type(exc).__name__}: {exc}"
    return ""


def run(argv: list[str], *, limit: float | None = None, cwd: str | None = None) -> tuple[int | None, str, str, float]:
    limit = KILL_LIMIT if limit is None else limit
    t0 = time.monotonic()
    proc = subprocess.Popen(argv, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                            env=child_env(), cwd=cwd or str(ROOT))
    try:
        out, err = proc.communicate(timeout=limit)
        code: int | None = proc.returncode
    except subprocess.TimeoutExpired:
        proc.kill()
        out, err = proc.communicate()
        code = None
    return code, out.decode("utf-8", "replace"), err.decode("utf-8", "replace"), time.monotonic() - t0


_PUSH_RE = re.compile(rf"(^|\n)(\s*){PUSH_FIELD}:\s*[-0-9]+")


def make_push_image(workdir: Path) -> tuple[Path | None, str]:
    """A healthy pull from the simulator with ``PUSH_FIELD`` changed: the image every push cell sends."""
    image = workdir / "healthy.yaml"
    code, out, err, _ = run(p2cfg_argv() + ["--port", sim_url(""), "--timeout", str(TIMEOUT),
                                            "robot", "pull", str(image)])
    if code != 0 or not image.exists():
        return None, f"a healthy `robot pull` failed (exit {code}): {err.strip()[-300:]}"
    text = image.read_text()
    new, n = _PUSH_RE.subn(lambda m: f"{m.group(1)}{m.group(2)}{PUSH_FIELD}: {PUSH_VALUE}", text, count=1)
    if n != 1:
        return None, f"the pulled image has no {PUSH_FIELD}: line to change"
    push = workdir / "push.yaml"
    push.write_text(new)
    return push, ""


def _cell(row: Row, command: str, workdir: Path, push_image: Path | None) -> CellResult:
    celldir = Path(tempfile.mkdtemp(prefix="cell-", dir=workdir))
    target = celldir / "image.yaml"
    before = None
    if command == "robot push":
        assert push_image is not None
        before = push_image.read_bytes()
        target.write_bytes(before)
    args = [a.replace("{file}", str(target)) for a in COMMANDS[command]]
    argv = p2cfg_argv() + ["--port", sim_url(row.fault), "--timeout", str(TIMEOUT), *row.args, *args]
    code, out, err, secs = run(argv)
    after = target.read_bytes() if target.exists() else None
    leftovers = sorted(p.name for p in celldir.iterdir() if p.name != "image.yaml")
    res = CellResult(row.label, command, argv, code, out, err, secs, before, after)
    if leftovers:
        res.notes.append(f"files left next to the target: {leftovers}")
    return res


def default_jobs() -> int:
    """Cells run at once (most of a failing cell's time is spent waiting for --timeout)."""
    return max(2, min(6, 3 * (os.cpu_count() or 1)))


def start_cells(cells: list[tuple[str, str]], workdir: Path,
                pool: ThreadPoolExecutor) -> dict[tuple[str, str], Future[CellResult]]:
    """Submit the given (row, command) cells to ``pool``; each future gives its cell's result.

    The tests wait for one cell each (no test waits for the whole matrix); the push image
    every push cell sends is pulled first.
    """
    futures: dict[tuple[str, str], Future[CellResult]] = {}
    push_image = None
    if any(c == "robot push" for _, c in cells):
        push_image, why = make_push_image(workdir)
        if push_image is None:
            for cell in cells:
                if cell[1] == "robot push":
                    futures[cell] = Future()
                    futures[cell].set_result(CellResult(cell[0], cell[1], [], None, "", "", 0.0, skipped=why))
            cells = [c for c in cells if c[1] != "robot push"]
    # the timing-sensitive rows first, while the machine is quiet
    order = sorted(cells, key=lambda c: 0 if c[0].startswith("delay:0.3") else 1)
    for cell in order:
        futures[cell] = pool.submit(_cell, ROW_BY_LABEL[cell[0]], cell[1], workdir, push_image)
    return futures


def run_cells(cells: list[tuple[str, str]], workdir: Path, *, jobs: int | None = None) -> dict[tuple[str, str], CellResult]:
    """Run the given (row, command) cells as subprocesses, ``jobs`` at a time."""
    with ThreadPoolExecutor(max_workers=jobs or default_jobs()) as pool:
        futures = start_cells(cells, workdir, pool)
        return {cell: fut.result() for cell, fut in futures.items()}


# ----------------------------------------------------------------------------- judging


def _looks_like_image(data: bytes) -> str:
    """'' if ``data`` is a whole FLASH image file (YAML mapping naming the robot), else why not."""
    import yaml

    try:
        doc = yaml.safe_load(data.decode("utf-8"))
    except (UnicodeDecodeError, yaml.YAMLError) as exc:
        return f"not valid YAML: {exc}"
    if not isinstance(doc, dict):
        return "not a YAML mapping"
    text = data.decode("utf-8")
    if NAME not in text:
        return f"does not contain the robot's name {NAME!r}"
    if PUSH_FIELD not in text:
        return f"has no {PUSH_FIELD} field"
    return ""


def correct_output(res: CellResult) -> list[str]:
    """What is wrong with a successful cell's output (empty: correct)."""
    bad = []
    out = res.stdout
    if res.command == "identify":
        if NAME not in out or MODEL not in out:
            bad.append(f"identify output lacks the name {NAME!r} or subclass {MODEL!r}")
    elif res.command == "lookup":
        if MODEL not in out:
            bad.append(f"lookup output does not name the {MODEL} parameter file")
    elif res.command == "robot show":
        if PUSH_FIELD not in out:
            bad.append(f"robot show output lacks {PUSH_FIELD}")
    elif res.command == "robot pull":
        if res.file_after is None:
            bad.append("robot pull exited 0 but wrote no file")
        else:
            why = _looks_like_image(res.file_after)
            if why:
                bad.append(f"robot pull wrote a broken image: {why}")
    elif res.command == "robot push":
        bad += _push_report(res, r"changed|verified")
    return bad


def _push_report(res: CellResult, status: str) -> list[str]:
    """The push report must name the field pushed, with its status."""
    line = next((ln for ln in res.stdout.splitlines() if PUSH_FIELD in ln and "->" in ln), "")
    if not line:
        return [f"robot push does not report {PUSH_FIELD} (what was sent and read back)"]
    if not re.search(status, line, re.I):
        return [f"robot push reports {line.strip()!r}, expected a status matching {status!r}"]
    return []


def violations(res: CellResult, slack: float = SLACK) -> list[str]:
    """Everything wrong with one cell's result; empty when it meets its expectation.

    ``slack``: the seconds allowed over --timeout (:data:`SUITE_SLACK` in the suite).
    """
    cell = (res.row, res.command)
    bad: list[str] = []
    if res.code is None:
        return [f"hung: killed after {KILL_LIMIT:g} s"]
    if "Traceback" in res.stderr or "Traceback" in res.stdout:
        bad.append("traceback: " + res.stderr.strip().splitlines()[-1][:300])
    if "\x1b" in res.stdout or "\x1b" in res.stderr:
        bad.append("raw ESC on a terminal stream")
    if res.seconds > TIMEOUT + slack:
        bad.append(f"took {res.seconds:.2f} s, over --timeout {TIMEOUT:g} s + {slack:g} s")
    if res.code not in (0, 1, 3):
        bad.append(f"exit code {res.code} is not 0, 1 or 3 (README exit-code table)")
    if res.code in (1, 3) and not res.first_error():
        bad.append("failed without a 'p2cfg: error: ...' line")
    if res.code == 0:
        bad += correct_output(res)
    if res.command == "robot pull" and res.code != 0 and res.file_after is not None:
        why = _looks_like_image(res.file_after)
        if why:
            bad.append(f"failed pull left a partly written file: {why}")
    if res.command == "robot push" and res.file_before is not None and res.file_after != res.file_before:
        bad.append("robot push changed the image file")
    if res.command == "robot push" and res.code == 1:
        bad += _push_report(res, r"refused|unverified|not verified")
    bad += res.notes
    if not any(e.matches(res) for e in EXPECTED[cell]):
        got = "exit 0" if res.code == 0 else f"exit {res.code}: {res.first_error()[:200]!r}"
        bad.append(f"expected {expect_label(cell)}, got {got}")
    return bad


def cell_text(res: CellResult) -> str:
    """The actual outcome of a run, short (for the measured section)."""
    if res.skipped:
        return "skipped"
    if res.code is None:
        return "HUNG"
    for e in EXPECTED[(res.row, res.command)]:
        if e.matches(res) and not violations(res):
            return e.label
    return "UNEXPECTED"


# ----------------------------------------------------------------------------- rendering


def doc_cell(cell: tuple[str, str], missing: dict[str, str]) -> str:
    if cell in KNOWN_BUGS:
        return "**BUG**: " + KNOWN_BUGS[cell]
    if cell[1] in missing:
        return "n/a (command missing)"
    return expect_label(cell)


def render_table(missing: dict[str, str] | None = None) -> str:
    """The deterministic fault-matrix table (markdown)."""
    missing = missing or {}
    head = "| fault | " + " | ".join(f"`{c}`" for c in COMMANDS) + " |"
    lines = [head, "|" + "---|" * (len(COMMANDS) + 1)]
    for row in ROWS:
        cells = [doc_cell((row.label, c), missing) for c in COMMANDS]
        lines.append(f"| `{row.label}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)
