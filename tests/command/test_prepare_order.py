"""The order of prepare's checks: which refusal a command that fails several gets."""

from __future__ import annotations

import pytest

from p2cfg.commandtable import ArgumentSyntaxError, prepare
from p2cfg.errors import RefusedCommand


def test_an_unknown_number_is_refused_before_its_argument_is_read() -> None:
    with pytest.raises(RefusedCommand, match="not in p2cfg's command table"):
        prepare("200", "1", data=b"x")


def test_an_argument_and_bytes_together_are_a_usage_error() -> None:
    with pytest.raises(ArgumentSyntaxError, match="not both"):
        prepare("SONAR", "1", data=b"x")


def test_the_argument_is_read_before_the_danger_check() -> None:
    with pytest.raises(ArgumentSyntaxError):
        prepare("HOSTBAUD", "fast")
    with pytest.raises(RefusedCommand, match="needs --raw"):
        prepare("HOSTBAUD", "1")


def test_a_default_argument_and_a_packed_two_byte_argument() -> None:
    assert prepare("CONFIG").arg == 1
    digout = prepare("DIGOUT", str(0x1F0F))
    assert digout.arg == 0x1F0F
    assert digout.two_bytes == (0x1F, 0x0F)
