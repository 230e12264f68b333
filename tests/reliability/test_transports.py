"""A few matrix cells over real transports (TCP, a pty), in-process cells, and leak checks."""

from __future__ import annotations

import os
import selectors
import socket
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager

import pytest
from click.testing import CliRunner

from tests.reliability import matrix

pytestmark = pytest.mark.skipif(bool(matrix.sim_available()), reason=matrix.sim_available() or "-")


def children() -> list[int]:
    """Live (non-zombie) child processes of this process, from /proc."""
    me = os.getpid()
    out = []
    try:
        entries = os.listdir("/proc")
    except OSError:  # pragma: no cover - no /proc
        return []
    for entry in entries:
        if not entry.isdigit():
            continue
        try:
            with open(f"/proc/{entry}/stat") as fh:
                stat = fh.read()
        except OSError:
            continue
        fields = stat.rsplit(")", 1)[1].split()
        if int(fields[1]) == me and fields[0] != "Z":
            out.append(int(entry))
    return out


@contextmanager
def sim_server(*args: str) -> Iterator[tuple[subprocess.Popen[bytes], str]]:
    """``p2cfg sim ARGS`` in a subprocess; yields it and the first stdout line (its address)."""
    proc = subprocess.Popen(matrix.p2cfg_argv() + ["sim", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, env=matrix.child_env(),
                            cwd=str(matrix.ROOT))
    assert proc.stdout is not None and proc.stderr is not None
    try:
        sel = selectors.DefaultSelector()
        sel.register(proc.stdout, selectors.EVENT_READ)
        line = b""
        deadline = time.monotonic() + 10.0
        while not line.endswith(b"\n") and time.monotonic() < deadline:
            if sel.select(timeout=max(0.0, deadline - time.monotonic())):
                chunk = os.read(proc.stdout.fileno(), 1)
                if not chunk:
                    break
                line += chunk
        sel.close()
        assert line.endswith(b"\n"), f"p2cfg sim printed no address; stderr: {proc.stderr.read1(4000)!r}"
        yield proc, line.decode().strip()
    finally:
        proc.terminate()
        try:
            proc.wait(10)
        except subprocess.TimeoutExpired:  # pragma: no cover
            proc.kill()
            proc.wait(5)
            pytest.fail("p2cfg sim did not exit within 10 s of SIGTERM")
        finally:
            proc.stdout.close()
            proc.stderr.close()


def _judge(row_label: str, command: str, port: str) -> matrix.CellResult:
    """Run one cell against ``port`` (instead of a sim:// URL) and return it."""
    row = matrix.ROW_BY_LABEL[row_label]
    argv = matrix.p2cfg_argv() + ["--port", port, "--timeout", str(matrix.TIMEOUT), *row.args,
                                  *matrix.COMMANDS[command]]
    code, out, err, secs = matrix.run(argv)
    return matrix.CellResult(row_label, command, argv, code, out, err, secs)


def _port_closed(address: str) -> bool:
    host, port = address.rsplit(":", 1)
    try:
        with socket.create_connection((host, int(port)), timeout=1.0):
            return False
    except OSError:
        return True


TCP_CELLS = [
    ("none (baseline)", "identify"),
    ("garbage:0.3", "identify"),
    ("silent", "identify"),
    ("connected", "identify"),
    ("disconnect:handshake", "identify"),
    ("ignore:SETV", "robot show"),
]


@pytest.mark.parametrize("cell", TCP_CELLS, ids=[f"{r.split(' ')[0]}-{c}" for r, c in TCP_CELLS])
def test_tcp_cell(cell: tuple[str, str]) -> None:
    row = matrix.ROW_BY_LABEL[cell[0]]
    why = matrix.command_available(cell[1])
    if why:
        pytest.skip(why)
    faults = ["--fault", row.fault] if row.fault else []
    with sim_server("--listen", "127.0.0.1:0", "--name", matrix.NAME, *faults) as (proc, address):
        address = address.split()[-1]
        port = address if "://" in address else "socket://" + address
        res = _judge(cell[0], cell[1], port)
        assert proc.poll() is None, "the simulator died while serving"
    assert proc.returncode is not None
    assert _port_closed(address.split("://")[-1]), "the simulator's port is still open after it exited"
    problems = matrix.violations(res, slack=matrix.suite_slack())
    assert not problems, "; ".join(problems) + f"\n{res.stdout}\n{res.stderr}"


PTY_CELLS = [
    ("none (baseline)", "identify"),
    ("baud:38400, --baud auto", "identify"),
    ("baud:38400, --baud 9600", "identify"),
    ("garbage:0.3", "robot pull"),
]


@pytest.mark.skipif(not hasattr(os, "openpty"), reason="no pseudo-terminals on this platform")
@pytest.mark.parametrize("cell", PTY_CELLS, ids=[f"{r.split(' ')[0]}-{c}" for r, c in PTY_CELLS])
def test_pty_cell(cell: tuple[str, str], tmp_path: object) -> None:
    row = matrix.ROW_BY_LABEL[cell[0]]
    why = matrix.command_available(cell[1])
    if why:
        pytest.skip(why)
    faults = ["--fault", row.fault] if row.fault else []
    with sim_server("--pty", "--name", matrix.NAME, *faults) as (proc, device):
        device = device.split()[-1]
        assert os.path.exists(device), device
        argv_cmd = [a.replace("{file}", f"{tmp_path}/image.yaml") for a in matrix.COMMANDS[cell[1]]]
        argv = matrix.p2cfg_argv() + ["--port", device, "--timeout", str(matrix.TIMEOUT), *row.args,
                                      *argv_cmd]
        code, out, err, secs = matrix.run(argv)
        after = None
        if cell[1] == "robot pull" and os.path.exists(f"{tmp_path}/image.yaml"):
            with open(f"{tmp_path}/image.yaml", "rb") as fh:
                after = fh.read()
        res = matrix.CellResult(cell[0], cell[1], argv, code, out, err, secs, None, after)
        assert proc.poll() is None, "the simulator died while serving"
    problems = matrix.violations(res, slack=matrix.suite_slack())
    assert not problems, "; ".join(problems) + f"\n{res.stdout}\n{res.stderr}"


INPROC_ROWS = ["none (baseline)", "garbage:0.3", "silent", "connected", "disconnect:handshake",
               "disconnect:config"]


def _sim_threads() -> set[threading.Thread]:
    return {t for t in threading.enumerate() if t is not threading.main_thread()}


@pytest.mark.parametrize("row_label", INPROC_ROWS)
def test_in_process_identify_leaves_nothing_behind(row_label: str) -> None:
    """identify via CliRunner: same outcome as the subprocess cell, and no thread or open sim port left."""
    from p2cfg.cli import cli
    from p2cfg.sim import live_resources

    before = _sim_threads()
    row = matrix.ROW_BY_LABEL[row_label]
    t0 = time.monotonic()
    result = CliRunner().invoke(cli, ["--port", matrix.sim_url(row.fault), "--timeout",
                                      str(matrix.TIMEOUT), *row.args, "identify"])
    secs = time.monotonic() - t0
    assert not isinstance(result.exception, Exception) or isinstance(result.exception, SystemExit), (
        repr(result.exception))
    res = matrix.CellResult(row_label, "identify", [], result.exit_code, result.stdout, result.stderr, secs)
    problems = matrix.violations(res, slack=matrix.suite_slack())
    assert not problems, "; ".join(problems) + f"\n{result.output}"
    deadline = time.monotonic() + 3.0
    while time.monotonic() < deadline and (_sim_threads() - before or live_resources()):
        time.sleep(0.02)
    assert not (_sim_threads() - before), f"threads left behind: {_sim_threads() - before}"
    assert not live_resources(), f"simulator resources left open: {live_resources()}"


def test_no_child_processes_left() -> None:
    """Runs after the matrix and transport tests in this session (file order): nothing left running."""
    deadline = time.monotonic() + 5.0
    while children() and time.monotonic() < deadline:
        time.sleep(0.05)
    assert not children(), f"child processes still running: {children()}"


def test_sim_subprocess_exits_on_sigterm() -> None:
    with sim_server("--listen", "127.0.0.1:0") as (proc, address):
        pass
    assert proc.returncode is not None
    assert sys.platform == "win32" or proc.returncode in (0, -15, 143, 130)
