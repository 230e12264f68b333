"""Concurrent writers and permission cases, as data: run by the tests and by
``python -m bench.reliability --write`` (which writes the figures into docs/reliability.md).

Every case runs the real command line (``python -m p2cfg ...``) in a subprocess.
"""

from __future__ import annotations

import os
import stat
import subprocess
import sys
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}

#: keys of a robot-name file that all take the value 100, one per concurrent writer
KEYS = ("RobotRadius", "RobotDiagonal", "RobotWidth", "RobotLength", "RobotLengthFront",
        "RobotLengthRear", "TransVelMax", "RotVelMax")
WRITERS = len(KEYS)
#: rounds the test suite runs, and rounds ``bench.reliability --write`` runs
TEST_ROUNDS = 1
BENCH_ROUNDS = 5
NAME_FILE = "kind: robot-name\nname: conc\n"


def start(*args: str, cwd: Path) -> subprocess.Popen[str]:
    return subprocess.Popen([sys.executable, "-m", "p2cfg", *args], cwd=cwd, env=ENV, text=True,
                            stdin=subprocess.DEVNULL, stdout=subprocess.PIPE, stderr=subprocess.PIPE)


def run(*args: str, cwd: Path, timeout: float = 60) -> tuple[int, str, str]:
    proc = start(*args, cwd=cwd)
    out, err = proc.communicate(timeout=timeout)
    return proc.returncode, out, err


@dataclass
class Round:
    exits: list[int]
    keys_written: int
    leftovers: list[str]
    seconds: float
    errors: list[str] = field(default_factory=list)

    @property
    def lost(self) -> int:
        """Runs that exited 0 but whose key is not in the file."""
        return sum(1 for code in self.exits if code == 0) - self.keys_written


def concurrent_round(directory: Path) -> Round:
    """WRITERS ``params set conc.yaml KEY=100`` runs started at once on one file."""
    from p2cfg.reading import read_checked

    directory.mkdir(parents=True, exist_ok=True)
    target = directory / "conc.yaml"
    target.write_text(NAME_FILE)
    t0 = time.monotonic()
    procs = [start("-q", "params", "set", "conc.yaml", f"{key}=100", cwd=directory) for key in KEYS]
    outs = [p.communicate(timeout=120) for p in procs]
    seconds = time.monotonic() - t0
    data = read_checked(target).data
    got = {**data.get("General settings", {}), **data.get("Movement control parameters", {})}
    return Round([p.returncode for p in procs], sum(1 for k in KEYS if got.get(k) == 100),
                 sorted(p.name for p in directory.iterdir() if p.name != "conc.yaml"), seconds,
                 [err for _, err in outs if err])


# -- permissions and kinds of file ------------------------------------------------------------------


@dataclass(frozen=True)
class Case:
    name: str
    what: str
    exit: int
    outcome: str
    #: sets up the directory, returns the argv (after ``python -m p2cfg``)
    setup: Callable[[Path], list[str]]
    #: checks the directory after the run; returns what is wrong ("" when all is well)
    check: Callable[[Path, str], str]


def _name_file(d: Path, mode: int | None = None) -> Path:
    f = d / "Rover.yaml"
    f.write_text("kind: robot-name\nname: Rover\n")
    if mode is not None:
        f.chmod(mode)
    return f


def _unchanged(d: Path, err: str) -> str:
    return "" if (d / "Rover.yaml").read_text() == "kind: robot-name\nname: Rover\n" else "file changed"


def _forced(d: Path, err: str) -> str:
    f = d / "Rover.yaml"
    if "RobotRadius: 260" not in f.read_text():
        return "value not written"
    return "" if stat.S_IMODE(f.stat().st_mode) == 0o444 else "mode not kept"


def _link_setup(d: Path) -> list[str]:
    real = d / "real.yaml"
    real.write_text("kind: robot-name\nname: Rover\n")
    (d / "Rover.yaml").symlink_to(real)
    return ["params", "set", "Rover.yaml", "RobotRadius=260"]


def _link_check(d: Path, err: str) -> str:
    if not (d / "Rover.yaml").is_symlink():
        return "link replaced"
    return "" if "260" not in (d / "real.yaml").read_text() else "target changed"


def _fifo_setup(d: Path) -> list[str]:
    os.mkfifo(d / "Rover.yaml")
    return ["params", "set", "Rover.yaml", "RobotRadius=260"]


def _dir_setup(d: Path) -> list[str]:
    (d / "Rover.yaml").mkdir()
    return ["params", "set", "Rover.yaml", "RobotRadius=260", "--force"]


def _kind_kept(kind: Callable[[os.stat_result], bool]) -> Callable[[Path, str], str]:
    def check(d: Path, err: str) -> str:
        return "" if kind(os.lstat(d / "Rover.yaml")) else "replaced"

    return check


def _export_setup(d: Path) -> list[str]:
    src = d / "src"
    src.mkdir()
    (src / "Rover.yaml").write_text("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 260\n")
    out = d / "out"
    out.mkdir()
    (out / "Rover.p").write_text("old\n")
    (out / "Rover.p").chmod(0o444)
    return ["aria", "export", "src/Rover.yaml", "--to", "out", "--force"]


def _export_check(d: Path, err: str) -> str:
    return "" if (d / "out" / "Rover.p").read_text() == "old\n" else "read-only .p replaced"


CASES = (
    Case("read-only", "`params set` on a `chmod 444` file", 2, "refused, file unchanged",
         lambda d: (_name_file(d, 0o444), ["params", "set", "Rover.yaml", "RobotRadius=260"])[1],
         _unchanged),
    Case("read-only --force", "`params set --force` on a `chmod 444` file", 0,
         "written, mode 0444 kept",
         lambda d: (_name_file(d, 0o444),
                    ["params", "set", "Rover.yaml", "RobotRadius=260", "--force"])[1],
         _forced),
    Case("read-only .p --force", "`aria export --force` onto a `chmod 444` .p file that differs",
         0, "written",
         _export_setup, lambda d, err: "" if "RobotRadius" in (d / "out" / "Rover.p").read_text()
         else "not written"),
    Case("symbolic link", "`params set` on a link to a name file", 2,
         "refused, link and target unchanged", _link_setup, _link_check),
    Case("FIFO", "`params set` on a named pipe", 2, "refused at once (never opened for reading)",
         _fifo_setup, _kind_kept(lambda st: stat.S_ISFIFO(st.st_mode))),
    Case("directory", "`params set --force` on a directory", 2, "refused",
         _dir_setup, _kind_kept(lambda st: stat.S_ISDIR(st.st_mode))),
    Case("read-only .p", "`aria export` onto a `chmod 444` .p file that differs", 1,
         "refused (differs, no --force), file unchanged",
         lambda d: _export_setup(d)[:-1], _export_check),
)


@dataclass
class CaseResult:
    case: Case
    code: int
    err: str
    problem: str
    seconds: float

    @property
    def ok(self) -> bool:
        return self.code == self.case.exit and not self.problem and "Traceback" not in self.err


def run_case(case: Case, directory: Path) -> CaseResult:
    directory.mkdir(parents=True, exist_ok=True)
    argv = case.setup(directory)
    t0 = time.monotonic()
    code, _, err = run(*argv, cwd=directory, timeout=30)
    return CaseResult(case, code, err, case.check(directory, err), time.monotonic() - t0)


def render_expected() -> str:
    """The section as the tests assert it (docs/reliability.md, above the marker)."""
    lines = [
        "## Concurrency and permissions",
        "",
        f"Concurrent writers: {WRITERS} `p2cfg params set conc.yaml KEY=100` processes (one key "
        "each) started at once on one file; every run exits 0 and every key is in the file "
        f"afterwards: **lost updates: 0** ({TEST_ROUNDS} round in the test suite, "
        f"{BENCH_ROUNDS} rounds in `--write`, figures below). No temporary or lock file is left "
        "beside the file. The mechanism: `p2cfg.fileio` (docs/development.md).",
        "",
        "| case | what | exit | outcome |",
        "|---|---|---|---|",
    ]
    lines += [f"| {c.name} | {c.what} | {c.exit} | {c.outcome} |" for c in CASES]
    return "\n".join(lines)
