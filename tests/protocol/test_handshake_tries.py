"""The handshake gives up after MAX_TRIES tries, and says so once, with the right count."""

from __future__ import annotations

from p2cfg.link import Link
from p2cfg.protocol import Connection, Role
from p2cfg.protocol.handshake import MAX_TRIES, ClientHandshake


def test_gives_up_after_max_tries_and_the_message_counts_them_once() -> None:
    hs = ClientHandshake(Connection(Role.HOST), now=0.0, deadline=1e9, bauds=[9600])
    hs.start(0.0)
    for _ in range(10 * MAX_TRIES):
        if hs.finished:
            break
        hs.on_timeout(hs.wait_until)
    assert hs.finished and hs.identity is None
    assert hs.failure == f"gave up after {MAX_TRIES} tries"
    assert hs.attempts.tries == MAX_TRIES
    message = Link("socket://127.0.0.1:8101", timeout=5)._failure_message(hs)
    assert message == (f"no robot connection on port socket://127.0.0.1:8101: handshake gave up "
                       f"after {MAX_TRIES} tries in 5 s; received: no answer {MAX_TRIES}x")
