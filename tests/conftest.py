"""Shared fixtures for the whole suite.

* ``shared_dir``: the reference material in ``../shared`` (skips when absent:
  a user's clone does not have it).
* an autouse leak check: a test that leaves simulator threads, open
  ``sim://`` ports or servers, sockets or pseudo-terminals behind fails.
* a bytecode cache for the run where the environment turns it off, and Ctrl-C deliverable
  where the suite was started with it ignored (below).
"""

from __future__ import annotations

import atexit
import gc
import os
import shutil
import signal
import sys
import tempfile
import threading
import time
import weakref
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
SHARED = REPO_ROOT.parent / "shared"


#: the name of a run's bytecode cache in the temp dir: PREFIX<pid of the run>-<random>
PYCACHE_PREFIX = "p2cfg-tests-pycache-"


def _bytecode_cache_for_this_run() -> None:
    """With PYTHONDONTWRITEBYTECODE set (some sandboxes and CI images set it), every process
    the suite starts (hundreds of ``p2cfg`` commands, the workers) compiled the package and
    pytest rewrote every test module anew: a third of the suite's CPU time.  The suite then
    keeps the bytecode in a directory of its own for this run only (PYTHONPYCACHEPREFIX,
    removed at exit), so nothing is written beside the sources and no later run can read a
    stale file.  The workers and every subprocess inherit it from the environment.  A run
    killed before its exit handler (SIGKILL) leaves its directory: the next run removes it.
    """
    if not os.environ.get("PYTHONDONTWRITEBYTECODE") or os.environ.get("PYTEST_XDIST_WORKER"):
        return
    sweep_stale_bytecode_caches(Path(tempfile.gettempdir()))
    prefix = tempfile.mkdtemp(prefix=f"{PYCACHE_PREFIX}{os.getpid()}-")
    atexit.register(shutil.rmtree, prefix, ignore_errors=True)
    del os.environ["PYTHONDONTWRITEBYTECODE"]
    os.environ["PYTHONPYCACHEPREFIX"] = prefix
    sys.pycache_prefix = prefix
    sys.dont_write_bytecode = False


def sweep_stale_bytecode_caches(tmp: Path) -> list[Path]:
    """Remove the run caches in ``tmp`` whose run is gone; the ones removed.  (Removing one
    by mistake, a pid from another pid namespace, costs that run only recompiling.)"""
    removed = []
    for path in sorted(tmp.glob(f"{PYCACHE_PREFIX}*")):
        pid, dash, _ = path.name[len(PYCACHE_PREFIX):].partition("-")
        if dash and pid.isdigit() and not _alive(int(pid)):
            shutil.rmtree(path, ignore_errors=True)
            removed.append(path)
    return removed


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's process
        return True
    return True


_bytecode_cache_for_this_run()


def _ctrl_c_deliverable() -> None:
    """A suite started in the background by a shell without job control (``nohup pytest &``,
    some CI runners) inherits SIGINT ignored, and every process it starts would ignore
    Ctrl-C too (an ignored signal survives exec): the tests of what Ctrl-C does would then
    hang or fail.  The suite restores Python's own handler; its processes start with the
    default, so Python installs its handler in them as usual."""
    if signal.getsignal(signal.SIGINT) == signal.SIG_IGN:
        signal.signal(signal.SIGINT, signal.default_int_handler)


_ctrl_c_deliverable()

#: seconds a test's resources get to close (threads joining, sockets closing)
LEAK_GRACE = 2.0


@pytest.fixture(scope="session")
def shared_dir() -> Path:
    """``../shared`` from the repository root, or skip."""
    if not SHARED.is_dir():
        pytest.skip("../shared not present (reference material is not part of a clone)")
    return SHARED


# ---------------------------------------------------------------- leak check


def _fd_kinds() -> dict[int, str]:
    """Open file descriptors of this process that are sockets or ptys."""
    out: dict[int, str] = {}
    base = "/proc/self/fd"
    try:
        names = os.listdir(base)
    except OSError:
        return out
    for name in names:
        try:
            target = os.readlink(f"{base}/{name}")
        except OSError:
            continue
        if target.startswith("socket:") or target == "/dev/ptmx" or target.startswith("/dev/pts/"):
            out[int(name)] = target
    return out


def _sim_threads() -> set[threading.Thread]:
    return {t for t in threading.enumerate() if t.name.startswith("p2cfg-sim") and t.is_alive()}


def _sim_live() -> list[object]:
    try:
        from p2cfg.sim import live_resources
    except ImportError:
        return []
    return live_resources()


#: what was open: simulator threads, simulator resources (held weakly, by identity: an id
#: can be reused by a new port once the old one is collected), sockets and ptys by fd
Snapshot = tuple[set[threading.Thread], "weakref.WeakSet[object]", dict[int, str]]


def snapshot() -> Snapshot:
    return _sim_threads(), weakref.WeakSet(_sim_live()), _fd_kinds()


def find_leaks(before: Snapshot,
               grace: float = LEAK_GRACE) -> list[str]:
    """What was opened since ``before`` and is still open (waits up to ``grace`` s)."""
    deadline = time.monotonic() + grace
    problems = _open_since(before)
    while problems and time.monotonic() < deadline:
        # collect only when something looks open: a full collection costs tens of ms in the
        # suite's heap, which on every test was a sixth of the suite's CPU time
        gc.collect()
        problems = _open_since(before)
        if problems:
            time.sleep(0.02)
    return problems


def _open_since(before: Snapshot) -> list[str]:
    threads0, live0, fds0 = before
    problems: list[str] = []
    for t in _sim_threads() - threads0:
        problems.append(f"simulator thread {t.name!r} still running")
    for r in _sim_live():
        if r not in live0:
            problems.append(f"simulator resource still open: {r!r}")
    for fd, target in _fd_kinds().items():
        if fds0.get(fd) != target:
            problems.append(f"file descriptor {fd} ({target}) left open")
    return problems


@pytest.fixture(autouse=True)
def _no_leaks(request: pytest.FixtureRequest):
    if request.node.get_closest_marker("allow_leaks"):
        yield
        return
    before = snapshot()
    yield
    problems = find_leaks(before)
    if problems:
        pytest.fail("test leaked resources:\n  " + "\n  ".join(problems), pytrace=False)


def pytest_configure(config: pytest.Config) -> None:
    config.addinivalue_line("markers", "allow_leaks: skip the autouse leak check for this test")


def pytest_xdist_auto_num_workers(config: pytest.Config) -> int:
    """``-n auto``: two workers per CPU, as most tests wait (timeouts, subprocesses, the
    simulator's pacing) rather than compute; PYTEST_XDIST_AUTO_NUM_WORKERS overrides."""
    env = os.environ.get("PYTEST_XDIST_AUTO_NUM_WORKERS")
    if env:
        return int(env)
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1
    return 2 * cpus


def pytest_collection_modifyitems(items: list[pytest.Item]) -> None:
    """Modules with a test marked ``slow`` first (whole, in their order), then the rest as collected.

    pytest-xdist hands out whole files (``--dist loadfile``), so a long file (the docs
    examples, the fault matrix, mypy) started first overlaps the many short files the other
    workers run, instead of ending the run alone.  No test depends on this order.
    """
    long = {item.path for item in items if item.get_closest_marker("slow")}
    items.sort(key=lambda item: item.path not in long)
