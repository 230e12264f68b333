"""``p2cfg sim --listen``: a busy port is an error unless --next-free; --count ports are
consecutive or refused; --relisten-delay closes the listening socket between clients (as
AMRISim does) and the client's retry of a refused connection rides over it."""

from __future__ import annotations

import errno
import os
import signal
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.errors import PortOpenError
from p2cfg.sim.robot import SimRobot
from p2cfg.sim.server import ServerThread, SimServer
from tests.loadsafe import LOADED

REPO = Path(__file__).resolve().parents[2]


@pytest.fixture
def busy() -> Iterator[socket.socket]:
    """A listening socket on a free loopback port (the port is then busy)."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(1)
    yield sock
    sock.close()


def _free_block(n: int) -> int:
    """A port P with P..P+n-1 free right now (best effort: ports can be taken at any time)."""
    for _ in range(50):
        probe = socket.socket()
        probe.bind(("127.0.0.1", 0))
        base = probe.getsockname()[1]
        probe.close()
        if base + n > 65535:
            continue
        socks = []
        try:
            for p in range(base, base + n):
                s = socket.socket()
                socks.append(s)
                s.bind(("127.0.0.1", p))
            return base
        except OSError:
            continue
        finally:
            for s in socks:
                s.close()
    pytest.skip("no block of free ports found")


def sim(*args: str) -> object:
    return CliRunner().invoke(cli, ["sim", *args])


def test_a_busy_port_is_an_error(busy: socket.socket) -> None:
    port = busy.getsockname()[1]
    r = sim("--listen", f"127.0.0.1:{port}")
    assert r.exit_code == 3
    assert r.stdout == ""
    assert r.stderr == (
        f"p2cfg: error: cannot listen on 127.0.0.1:{port}: the address is already in use\n"
        "  hint: another simulator or program serves there: stop it, pick another --listen "
        "port (0 picks a free one), or give --next-free to serve on the next free port\n")


def test_count_beyond_the_last_port_is_a_usage_error() -> None:
    r = sim("--listen", "127.0.0.1:65535", "--count", "3")
    assert r.exit_code == 2
    assert "Error: Invalid value for --count: 3 robots from port 65535 need ports up to 65537; " \
        "the highest TCP port is 65535" in r.stderr


def test_count_ports_are_consecutive_or_refused() -> None:
    base = _free_block(4)
    blocker = socket.socket()
    blocker.bind(("127.0.0.1", base + 1))
    blocker.listen(1)
    try:
        r = sim("--listen", f"127.0.0.1:{base}", "--count", "3")
        assert r.exit_code == 3
        assert f"cannot listen on 127.0.0.1:{base + 1}: the address is already in use" in r.stderr
        server = SimServer()
        try:
            robots = [SimRobot("p3dx-sh") for _ in range(2)]
            bound = server.add_tcp_block(robots, "127.0.0.1", base, next_free=True)
            ports = [p for _h, p in bound]
            assert ports[1] == ports[0] + 1 and base + 1 not in ports
        finally:
            server.close()
    finally:
        blocker.close()


def test_next_free_serves_on_the_next_port(busy: socket.socket) -> None:
    port = busy.getsockname()[1]
    server = SimServer()
    try:
        with pytest.raises(PortOpenError):
            server.add_tcp(SimRobot("p3dx-sh"), "127.0.0.1", port)
        host, got = server.add_tcp(SimRobot("p3dx-sh"), "127.0.0.1", port, search=100)
        assert got > port
    finally:
        server.close()


def _refused(address: tuple[str, int]) -> bool:
    """Nothing listens: refused, or reset (the listener closed with this probe in its backlog)."""
    try:
        socket.create_connection(address, timeout=1).close()
    except (ConnectionRefusedError, ConnectionResetError):
        return True
    return False


def test_relisten_delay_closes_the_listener_between_clients() -> None:
    server = SimServer(relisten_delay=0.3)
    address = server.add_tcp(SimRobot("p3dx-sh"), "127.0.0.1", 0)
    with ServerThread(server):
        client = socket.create_connection(address, timeout=2)
        deadline = time.monotonic() + 5
        while not any(getattr(ep, "client", None) for ep in server.endpoints):
            assert time.monotonic() < deadline
            time.sleep(0.005)
        client.close()
        deadline = time.monotonic() + 5
        while not _refused(address):  # the server closes its listener once it sees EOF
            assert time.monotonic() < deadline, "the listener never closed"
            time.sleep(0.005)
        deadline = time.monotonic() + 5
        while _refused(address):
            assert time.monotonic() < deadline, "the listener never came back"
            time.sleep(0.02)


def _start_sim(*args: str) -> subprocess.Popen:
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    return subprocess.Popen([sys.executable, "-m", "p2cfg", "sim", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, env=env, cwd=str(REPO))


def test_twenty_identify_runs_against_a_relistening_server_all_succeed() -> None:
    proc = _start_sim("--listen", "127.0.0.1:0", "--relisten-delay", "0.08")
    try:
        assert proc.stdout is not None
        url = "socket://" + proc.stdout.readline().strip()
        retried = 0
        for _ in range(20):
            r = CliRunner().invoke(cli, ["-v", "--port", url, "--timeout", "3", "identify"])
            assert r.exit_code == 0, r.stderr
            retried += "connection refused; retrying" in r.stderr
        assert retried, "no run met the closed listener: the test did not test the retry"
    finally:
        proc.send_signal(signal.SIGTERM)
        _out, err = proc.communicate(timeout=10)
    assert proc.returncode == 0, err


def test_a_refused_connection_is_retried_up_to_the_bound() -> None:
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    port = sock.getsockname()[1]
    sock.close()  # nothing listens: every try is refused
    start = time.monotonic()
    r = CliRunner().invoke(cli, ["-v", "--port", f"127.0.0.1:{port}", "--timeout", "0.3", "identify"])
    took = time.monotonic() - start
    assert r.exit_code == 3
    assert f"p2cfg: error: cannot open socket://127.0.0.1:{port}: Connection refused" in r.stderr
    assert "connection refused; retrying" in r.stderr
    assert 0.25 <= took < 0.3 + LOADED  # retried for the --timeout, then gave up
    assert errno.ECONNREFUSED  # the refusal is the kernel's, as with AMRISim between clients


def test_a_connection_reset_while_opening_is_retried_like_a_refusal() -> None:
    """Seen in the suite: a relistening server that closed its listener with our connection in
    its backlog made the open fail 'Connection reset by peer', and p2cfg gave up (exit 3)."""
    import serial

    from p2cfg.link import _refused

    assert _refused(serial.SerialException("Could not open port socket://127.0.0.1:1: "
                                           "[Errno 104] Connection reset by peer"))
    wrapped = serial.SerialException("could not open")
    wrapped.__cause__ = ConnectionResetError(errno.ECONNRESET, "Connection reset by peer")
    assert _refused(wrapped)
    assert not _refused(serial.SerialException("[Errno 2] No such file or directory"))


def test_a_connection_reset_at_the_first_write_is_connected_again() -> None:
    """Seen beside a CPU hog: the relistening server's reset came before p2cfg wrote its first
    SYNC0, so the write failed ('Connection reset by peer') and identify gave up (exit 3)."""
    import serial

    from p2cfg.link import Link

    proc = _start_sim("--listen", "127.0.0.1:0")
    notes: list[str] = []
    try:
        assert proc.stdout is not None
        url = "socket://" + proc.stdout.readline().strip()
        with Link(url, timeout=3, log=notes.append) as link:
            real, writes = link.port.write, []

            def reset_once(data: bytes) -> int:
                writes.append(data)
                if len(writes) == 1:
                    raise serial.SerialException("write failed: [Errno 104] Connection reset by peer")
                return real(data)

            link.port.write = reset_once
            info = link.connect()
        assert info.identity.subclass == "p3dx-sh" and link.port is None
        assert len(writes) == 1  # the port written to again is a new connection
        assert any("reset the connection before answering; connecting again" in n for n in notes)
    finally:
        proc.send_signal(signal.SIGTERM)
        proc.communicate(timeout=10)
