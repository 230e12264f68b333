"""rfc2217:// honours --timeout, and works against a real RFC 2217 server.

The server here is pyserial's own RFC 2217 port manager in front of p2cfg's simulated robot
(``sim://``), on a loopback port; the unresponsive one accepts TCP and never negotiates.
"""

from __future__ import annotations

import socket
import threading
import time
from collections.abc import Iterator

import pytest
import serial
import serial.rfc2217
from click.testing import CliRunner

from p2cfg.cli import cli
from tests.loadsafe import LOADED


class Rfc2217Bridge:
    """One RFC 2217 client at a time, bridged to a simulated robot."""

    def __init__(self) -> None:
        from p2cfg.sim import install

        install()
        self.listener = socket.socket()
        self.listener.bind(("127.0.0.1", 0))
        self.listener.listen(1)
        self.listener.settimeout(0.1)
        self.port = self.listener.getsockname()[1]
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._serve, name="test-rfc2217", daemon=True)
        self.thread.start()

    def _serve(self) -> None:
        while not self.stop.is_set():
            try:
                conn, _ = self.listener.accept()
            except TimeoutError:
                continue
            with conn:
                self._session(conn)

    def _session(self, conn: socket.socket) -> None:
        robot = serial.serial_for_url("sim://p3dx-sh?name=Bridged&pace=0", timeout=0.01)

        class Out:
            def write(self, data: bytes) -> None:
                conn.sendall(data)

        manager = serial.rfc2217.PortManager(robot, Out())
        conn.settimeout(0.01)
        try:
            while not self.stop.is_set():
                try:
                    data = conn.recv(4096)
                except TimeoutError:
                    data = None
                if data == b"":
                    break
                if data:
                    robot.write(b"".join(manager.filter(data)))
                out = robot.read(4096)
                if out:
                    conn.sendall(b"".join(manager.escape(out)))
        except OSError:
            pass
        finally:
            robot.close()

    def close(self) -> None:
        self.stop.set()
        self.thread.join(5)
        self.listener.close()


@pytest.fixture
def bridge() -> Iterator[Rfc2217Bridge]:
    b = Rfc2217Bridge()
    yield b
    b.close()


@pytest.fixture
def mute() -> Iterator[int]:
    """A TCP listener that accepts and never answers."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(4)
    yield sock.getsockname()[1]
    sock.close()


@pytest.mark.parametrize("baud", ["9600", "auto"])
def test_identify_over_rfc2217(bridge: Rfc2217Bridge, baud: str) -> None:
    r = CliRunner().invoke(cli, ["--port", f"rfc2217://127.0.0.1:{bridge.port}", "--baud", baud,
                                 "--timeout", "3", "identify"])
    assert r.exit_code == 0, r.output
    assert r.stdout.startswith("name:      Bridged\nclass:     Pioneer\nsubclass:  p3dx-sh\n")
    assert f"port:      rfc2217://127.0.0.1:{bridge.port} at 9600 baud\n" in r.stdout


def test_rfc2217_to_a_silent_listener_honours_the_timeout(mute: int) -> None:
    start = time.monotonic()
    r = CliRunner().invoke(cli, ["--port", f"rfc2217://127.0.0.1:{mute}", "--timeout", "0.5",
                                 "identify"])
    took = time.monotonic() - start
    assert r.exit_code == 3
    assert r.stderr.startswith(f"p2cfg: error: cannot open rfc2217://127.0.0.1:{mute}: ")
    assert "did not negotiate RFC 2217 in time" in r.stderr
    assert "For a raw TCP bridge or a simulator use socket://HOST:PORT" in r.stderr
    assert 0.5 <= took < 0.5 + LOADED, f"took {took:.2f} s with --timeout 0.5"  # waited, did not hang
