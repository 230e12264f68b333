"""The library's argument checks and the text escaper, at their edges."""

from __future__ import annotations

import pytest

from p2cfg import argcheck
from p2cfg.errors import SettingError
from p2cfg.text import safe


@pytest.mark.parametrize("value", ["no", "yes", 0, 1, None, "False"])
def test_a_flag_is_true_or_false_and_nothing_else(value: object) -> None:
    with pytest.raises(SettingError, match="must be True or False"):
        argcheck.flag(value, "allow_motion")


@pytest.mark.parametrize("value", [True, False])
def test_a_flag_passes_a_bool(value: bool) -> None:
    assert argcheck.flag(value, "allow_motion") is value


@pytest.mark.parametrize("value", [0, -1, True, 1.0, "2"])
def test_a_positive_int_refuses_zero_and_non_ints(value: object) -> None:
    with pytest.raises(SettingError, match="positive integer"):
        argcheck.positive_int(value, "jobs")


def test_a_positive_int_passes_one() -> None:
    assert argcheck.positive_int(1, "jobs") == 1


@pytest.mark.parametrize(("raw", "shown"), [
    ("\x1b[31m", "\\x1b[31m"),   # C0: ESC
    ("\x7f", "\\x7f"),           # DEL
    ("\x9b31m", "\\x9b31m"),     # C1: CSI, an escape sequence on its own in many terminals
    ("\x85", "\\x85"),           # C1: NEL
    ("\xa0é", "\xa0é"),          # printable from U+00A0 on
])
def test_control_characters_are_escaped_c0_del_and_c1(raw: str, shown: str) -> None:
    assert safe(raw) == shown
