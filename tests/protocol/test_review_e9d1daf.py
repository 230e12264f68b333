"""Review e9d1daf #43: a robot whose replies come late is reached, and the hint names the cause."""

from __future__ import annotations

import pytest

from p2cfg.link import Link
from p2cfg.protocol import Connection, Role
from p2cfg.protocol.connection import SyncEcho
from p2cfg.protocol.handshake import ClientHandshake, Send


@pytest.mark.parametrize("baud_rates", [None, [9600]])
def test_review_43_replies_0_4_s_late_connect_at_the_default_timeout(baud_rates) -> None:
    url = "sim://p3dx-sh?fault=delay:0.4&clock=virtual"  # simulated time: nothing waits
    with Link(url, baud_rates=baud_rates, timeout=5.0) as link:
        info = link.connect()
    assert info.identity.name == "p2cfg-sim" and info.config is not None
    assert "the robot answers late: waited longer for its replies" in info.notes


def test_review_43_over_tcp_replies_0_5_s_late_connect() -> None:
    from p2cfg.sim.robot import SimRobot
    from p2cfg.sim.server import ServerThread, SimServer

    server = SimServer()
    host, port = server.add_tcp(SimRobot("p3dx-sh", faults="delay:0.5"), "127.0.0.1", 0)
    with ServerThread(server), Link(f"socket://{host}:{port}", timeout=5.0) as link:
        assert link.connect().identity.name == "p2cfg-sim"


def _sent(actions: list) -> list[int]:
    return [a.command.command for a in actions if isinstance(a, Send)]


def test_review_43_a_late_echo_of_an_earlier_try_is_not_taken_for_a_wrong_reply() -> None:
    hs = ClientHandshake(Connection(Role.HOST), now=0.0, deadline=10.0, bauds=[9600])
    assert _sent(hs.start(0.0)) == [0]
    assert _sent(hs.on_timeout(0.4)) == [0]  # silence: SYNC0 again, no flush
    assert _sent(hs.on_event(SyncEcho(0), 0.41)) == [1]  # the first try's echo, late
    # the second try's echo arrives while SYNC1 is waited for: late, not wrong
    assert hs.on_event(SyncEcho(0), 0.81) == []
    assert hs.attempts.wrong_replies == 0 and hs.attempts.late == 1
    assert hs.wait_until > 0.82  # the wait for SYNC1's reply grew past the robot's latency
    assert _sent(hs.on_event(SyncEcho(1), 0.82)) == [2]


def test_review_43_the_hint_names_late_replies_not_another_client() -> None:
    hs = ClientHandshake(Connection(Role.HOST), now=0.0, deadline=5.0)
    hs.attempts.sips, hs.attempts.late, hs.attempts.latency = 1, 3, 0.5
    hint = Link("socket://127.0.0.1:8101", timeout=5)._failure_hint(hs)
    assert hint.startswith("the robot answers late (up to 0.5 s) (so the SIPs came from this "
                           "handshake's own earlier tries, not another client): give a longer --timeout")
