"""ARIA's INT rule, worked from its description (strtol, then ``> INT_MAX`` rejected).

ARIA's ``ArConfigArg`` reads an INT token with ``strtol`` (a ``0x`` prefix selects hex,
the rest of the token after ``0x`` goes to ``strtol`` base 16, which takes a sign) and
rejects a value above INT_MAX (2147483647): INT_MAX itself is a value.
"""

from __future__ import annotations

import pytest

from p2cfg.params.aria import parse_int


@pytest.mark.parametrize(("token", "value"), [
    ("2147483647", 2147483647),   # INT_MAX itself
    ("0x7fffffff", 2147483647),
    ("0x10", 16),
    ("0x-10", -16),               # strtol("-10", 16)
    ("010", 10),                  # no octal
    ("+5", 5),
])
def test_int_tokens(token: str, value: int) -> None:
    assert parse_int(token) == value


@pytest.mark.parametrize("token", ["2147483648", "0x80000000", "1500.5", "5abc"])
def test_int_tokens_refused(token: str) -> None:
    with pytest.raises(ValueError):  # AriaValueError
        parse_int(token)
