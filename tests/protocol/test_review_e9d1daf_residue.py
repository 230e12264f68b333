"""Handshake summaries of the hostile review of e9d1daf (the previous review's #17, residue)."""

from __future__ import annotations

import re
import socket
import threading
from collections.abc import Iterator

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli


@pytest.fixture
def echo_server() -> Iterator[int]:
    """A TCP server that sends back every byte it gets (a loopback, as far as bytes go)."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    stop = threading.Event()

    def serve() -> None:
        server.settimeout(0.1)
        while not stop.is_set():
            try:
                client, _ = server.accept()
            except TimeoutError:
                continue
            with client:
                client.settimeout(0.1)
                while not stop.is_set():
                    try:
                        data = client.recv(4096)
                    except TimeoutError:
                        continue
                    if not data:
                        break
                    client.sendall(data)

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield server.getsockname()[1]
    stop.set()
    thread.join(5)
    server.close()


def test_review_old17_an_echo_server_is_named_as_one(echo_server: int) -> None:
    r = CliRunner().invoke(cli, ["--port", f"127.0.0.1:{echo_server}", "--timeout", "1", "identify"])
    assert r.exit_code == 3
    first, hint = r.stderr.splitlines()
    assert re.search(r"received: \d+ wrong or unexpected replies \(all of them our own SYNC2 as sent: "
                     r"an echo\?\)$", first)
    assert hint == ("  hint: the replies to SYNC2 were SYNC2 itself, as sent, with no name: the port is "
                    "probably looped back (TX joined to RX, a loopback plug) or an echo server answers "
                    "there; check the cable and the port")


def test_review_old17_a_silent_robot_counts_every_try_it_did_not_answer() -> None:
    """Old #17: 'after 5 tries ... no answer 4x' (the last try, cut short by the deadline, was not counted)."""
    r = CliRunner().invoke(cli, ["--port", "sim://p3dx-sh?fault=silent", "--timeout", "1", "identify"])
    assert r.exit_code == 3
    found = re.search(r"after (\d+) tries in 1 s; received: no answer (\d+)x$", r.stderr.splitlines()[0])
    assert found is not None, r.stderr
    assert found.group(1) == found.group(2)
