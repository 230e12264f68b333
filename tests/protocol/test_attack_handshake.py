"""The handshake with a robot that answers late, an echo server, a dropped link
(attack 2 on link.py: #3 the baud scan, #7 the late hint and the time spent, #8 notes).

The simulator runs on its virtual clock, so a 20 s handshake takes a fraction of a second.
"""

from __future__ import annotations

import socket
import threading
from collections.abc import Iterator

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.errors import HandshakeError
from p2cfg.link import Link

LATE = "sim://p3dx-sh?clock=virtual&fault=delay:{}"


def identify(*args: str) -> tuple[int, str, str]:
    r = CliRunner().invoke(cli, list(args))
    return r.exit_code, r.stdout, r.stderr


@pytest.mark.parametrize(("delay", "timeout"), [(0.8, 5), (1.0, 5), (1.5, 20), (2.0, 20)])
def test_attack_03_baud_auto_stays_on_the_rate_whose_late_reply_came(delay: float,
                                                                     timeout: float) -> None:
    """#3: --baud auto left 9600 before the late reply came, and never heard it as a packet
    again; now the garbled late reply at the next rate sends the scan back to 9600."""
    with Link(LATE.format(delay), timeout=timeout) as link:
        info = link.connect()
        assert info.baud == 9600 and info.config is not None
        assert "the robot answers late: waited longer for its replies" in info.notes


def test_attack_03_cli_identify_at_the_default_timeout_and_auto_baud() -> None:
    code, out, err = identify("--port", LATE.format(0.8), "identify")
    assert code == 0, err
    assert "at 9600 baud" in out and "serial:    SIM0001" in out


def test_attack_03_a_robot_too_late_for_the_timeout_is_called_late_not_a_baud_mismatch() -> None:
    code, _, err = identify("--port", LATE.format(3.5), "--timeout", "6", "identify")
    assert code == 3
    assert "baud-rate mismatch" not in err
    assert "hint: the robot answers late (up to " in err and "give a longer --timeout" in err


@pytest.fixture
def echo_twice() -> Iterator[str]:
    """A TCP server that sends back every packet twice."""
    server = socket.socket()
    server.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    server.bind(("127.0.0.1", 0))
    server.listen()

    def serve() -> None:
        try:
            conn, _ = server.accept()
        except OSError:
            return
        with conn:
            try:
                while data := conn.recv(4096):
                    conn.sendall(data + data)
            except OSError:
                pass

    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    yield f"socket://127.0.0.1:{server.getsockname()[1]}"
    server.close()
    thread.join(5)


def test_attack_07_an_echo_twice_server_is_not_a_late_robot(echo_twice: str) -> None:
    """#7: the second copy of each reply came 0.35 ms after it was asked for: not late.
    The message says how long the handshake took, not the --timeout it did not use."""
    with Link(echo_twice, timeout=30) as link, pytest.raises(HandshakeError) as caught:
        link.connect()
    message, hint = str(caught.value), caught.value.hint or ""
    assert "late" not in message and "late" not in hint, (message, hint)
    assert "gave up after 50 tries in " in message
    assert "in 30 s" not in message


def test_attack_07_gave_up_reports_the_time_spent() -> None:
    from p2cfg.protocol import Connection, Role
    from p2cfg.protocol.handshake import MAX_TRIES, ClientHandshake

    hs = ClientHandshake(Connection(Role.HOST), now=0.0, deadline=1e9, bauds=[9600])
    hs.start(0.0)
    while not hs.finished:
        hs.on_timeout(hs.wait_until)
    message = Link("socket://127.0.0.1:8101", timeout=5)._failure_message(hs, 0.2213)
    assert message.endswith(f"gave up after {MAX_TRIES} tries in 0.221 s; received: "
                            f"no answer {MAX_TRIES}x")


def test_attack_08_fixed_baud_note_says_why_close_went_to_the_other_rates() -> None:
    code, out, err = identify("--port", LATE.format(0.8), "-b", "9600", "identify")
    assert code == 0, err
    note = ("note: sent CLOSE at the other baud rates to reset a robot left at one of them "
            "(by HOSTBAUD); connecting only at 9600")
    assert out.count(note) + err.count(note) == 1, out + err
    assert "note: sent CLOSE at the other baud rates\n" not in out + err


def test_attack_08_a_dropped_link_says_what_had_come() -> None:
    code, _, err = identify("--port", "sim://p3dx-sh?clock=virtual&fault=disconnect:config",
                            "identify")
    assert code != 0
    first = err.splitlines()[0]
    assert first.endswith("(after 1 try; received: the SYNC0, SYNC1 and SYNC2 replies, the "
                          "first 81 bytes of a CONFIG reply, 125 bytes in all)"), first


def test_attack_08_dropped_during_sync_names_the_replies_that_came() -> None:
    code, _, err = identify("--port", "sim://p3dx-sh?clock=virtual&fault=disconnect:handshake",
                            "identify")
    assert code != 0
    assert err.splitlines()[0].endswith("(after 1 try; received: the SYNC0 reply, 6 bytes in all)")
