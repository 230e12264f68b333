"""The suite's per-run bytecode cache (tests/conftest.py) does not pile up in the temp dir."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import PYCACHE_PREFIX, REPO_ROOT, sweep_stale_bytecode_caches


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_the_cache_of_a_run_killed_before_its_exit_handler_is_removed_by_the_next_run(
        tmp_path: Path) -> None:
    """A run killed by SIGKILL (tools/mutants.py's --timeout kills pytest so) never runs
    its atexit handler; its cache (tens of MB) is removed when a later run starts, while
    a run still going (another pytest at the same time) keeps its own."""
    dead = tmp_path / f"{PYCACHE_PREFIX}{_dead_pid()}-abc"
    (dead / "p2cfg").mkdir(parents=True)
    (dead / "p2cfg" / "link.cpython-312.pyc").write_bytes(b"x")
    live = tmp_path / f"{PYCACHE_PREFIX}{os.getpid()}-def"
    live.mkdir()
    unknown = tmp_path / f"{PYCACHE_PREFIX}k7tct_w3"  # not named by a pid: not ours to judge
    unknown.mkdir()
    digits = tmp_path / f"{PYCACHE_PREFIX}{_dead_pid()}"  # an old name whose random part is digits
    digits.mkdir()
    other = tmp_path / "something-else-1"
    other.mkdir()
    assert sweep_stale_bytecode_caches(tmp_path) == [dead]
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [live.name, unknown.name, digits.name, other.name])


def test_this_run_names_its_cache_by_its_pid() -> None:
    prefix = sys.pycache_prefix
    if not prefix or not Path(prefix).name.startswith(PYCACHE_PREFIX):
        pytest.skip("PYTHONDONTWRITEBYTECODE was not set: the run keeps no cache of its own")
    pid = int(Path(prefix).name[len(PYCACHE_PREFIX):].split("-", 1)[0])
    assert pid in (os.getpid(), os.getppid())  # the main process (-n 0) or a worker's parent


def _run_with_the_suites_conftest(tmp_path: Path, expected: int) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ, PYTHONPATH=str(REPO_ROOT), PYTHONDONTWRITEBYTECODE="1", EXPECTED=str(expected))
    env.pop("PYTHONPYCACHEPREFIX", None)
    return subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-p", "tests.conftest",
         "--rootdir", str(tmp_path), str(tmp_path / "test_value.py")],
        cwd=tmp_path, env=env, capture_output=True, text=True, timeout=120)


def test_a_module_changed_between_runs_keeping_its_size_and_mtime_is_read_anew(tmp_path: Path) -> None:
    """What tools/mutants.py relies on (it runs each mutant's tests with bytecode writing off,
    so a stale .pyc never hides a mutant): the suite's bytecode cache lasts one run, so a
    source changed between runs is compiled again even when its size and mtime (the only
    things a .pyc is checked against) are the same."""
    module = tmp_path / "planted_value.py"
    (tmp_path / "test_value.py").write_text(
        "import os\n\nimport planted_value\n\n\ndef test_value():\n"
        "    assert planted_value.VALUE == int(os.environ['EXPECTED'])\n")
    module.write_text("VALUE = 1\n")
    stamp = module.stat()
    first = _run_with_the_suites_conftest(tmp_path, 1)
    assert first.returncode == 0, first.stdout + first.stderr
    module.write_text("VALUE = 2\n")
    os.utime(module, ns=(stamp.st_atime_ns, stamp.st_mtime_ns))
    second = _run_with_the_suites_conftest(tmp_path, 2)
    assert second.returncode == 0, second.stdout + second.stderr
    assert not list(tmp_path.rglob("*.pyc")), "bytecode was written beside the sources"
