"""The link's small rules at their edges (port range, the URL's own timeout, the loopback hint)."""

from __future__ import annotations

from types import SimpleNamespace

import pytest

from p2cfg.errors import PortURLError
from p2cfg.link import Link, _bounded_url, _check_address


@pytest.mark.parametrize("url", ["socket://127.0.0.1:0", "socket://127.0.0.1:65536",
                                 "rfc2217://127.0.0.1:0"])
def test_a_port_outside_1_65535_is_a_usage_error(url: str) -> None:
    with pytest.raises(PortURLError, match="1..65535"):
        _check_address(url)


@pytest.mark.parametrize("url", ["socket://127.0.0.1:1", "socket://127.0.0.1:65535"])
def test_ports_1_and_65535_are_accepted(url: str) -> None:
    _check_address(url)


def test_the_urls_own_timeout_is_kept() -> None:
    assert _bounded_url("rfc2217://127.0.0.1:2217?timeout=7", 2.0) == "rfc2217://127.0.0.1:2217?timeout=7"
    assert _bounded_url("rfc2217://127.0.0.1:2217", 2.0) == "rfc2217://127.0.0.1:2217?timeout=2"
    assert _bounded_url("rfc2217://h:1?logging=debug", 0.5) == "rfc2217://h:1?logging=debug&timeout=0.5"


def _attempts(**kw: int) -> SimpleNamespace:
    base = dict(garbage_bytes=0, corrupt=0, wrong_replies=0, late=0, sips=0, echoes=0, latency=0.0)
    base.update(kw)
    return SimpleNamespace(**base)


@pytest.mark.parametrize(("echoes", "wrong", "loopback"), [
    (3, 10, True),    # three echoes are a loopback, however many other wrong replies
    (2, 10, False),
    (2, 4, True),     # or echoes making up half the wrong replies
])
def test_the_loopback_hint(echoes: int, wrong: int, loopback: bool) -> None:
    link = Link("socket://127.0.0.1:8101", timeout=5)
    hint = link._failure_hint(SimpleNamespace(attempts=_attempts(echoes=echoes, wrong_replies=wrong)))
    assert ("looped back" in hint) is loopback, hint
