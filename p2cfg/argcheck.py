"""Argument checks for the Python API: a wrong type or value is a :class:`SettingError`.

Every public function of :mod:`p2cfg.api` (and :mod:`p2cfg.fleet`) checks its
arguments with these before it opens a port or reads a file, so a script gets
the same kind of error the CLI's option parser gives (exit code 2), with a
message naming the argument, never a bare ``TypeError`` from deep inside.
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Iterable, Mapping
from typing import Any

from p2cfg.errors import SettingError

#: the range of ``--timeout`` (seconds), which the API's ``timeout`` keeps to as well
TIMEOUT_MIN = 0.1
TIMEOUT_MAX = 600.0


def _shown(value: object) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def url(value: object) -> str:
    """A port URL is text (``sim://p3dx-sh``, ``/dev/ttyUSB0``, ``socket://HOST:PORT``)."""
    if not isinstance(value, str) or not value.strip():
        raise SettingError(f"url must be a port URL such as 'sim://p3dx-sh', '/dev/ttyUSB0' or "
                           f"'socket://HOST:PORT', not {_shown(value)}")
    return value


def timeout(value: object, name: str = "timeout") -> float:
    """Seconds, a real number in TIMEOUT_MIN..TIMEOUT_MAX (as the CLI's ``--timeout``)."""
    seconds = math.nan
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        try:
            seconds = float(value)
        except OverflowError:  # an int too large for a float (10**400): out of range too
            seconds = math.inf
    if not TIMEOUT_MIN <= seconds <= TIMEOUT_MAX:  # NaN is in no range
        raise SettingError(f"{name} must be a number of seconds in {TIMEOUT_MIN:g}..{TIMEOUT_MAX:g} "
                           f"(as --timeout), not {_shown(value)}")
    return seconds


def flag(value: object, name: str) -> bool:
    """``True`` or ``False``, nothing else (``"no"`` is truthy; a safety gate must not be)."""
    if not isinstance(value, bool):
        raise SettingError(f"{name} must be True or False, not {_shown(value)}")
    return value


def callback(value: object, name: str) -> Callable[[str], None] | None:
    """``None`` or a callable taking one line of text."""
    if value is not None and not callable(value):
        raise SettingError(f"{name} must be a function taking one line of text (or None), "
                           f"not {_shown(value)}")
    return value


def path(value: object, name: str = "path") -> str:
    """A file path: text or an ``os.PathLike`` giving text (not bytes)."""
    if isinstance(value, os.PathLike):
        value = os.fspath(value)
    if not isinstance(value, str) or not value:
        raise SettingError(f"{name} must be a file path (str or pathlib.Path), not {_shown(value)}")
    return value


def optional_path(value: object, name: str = "path") -> str | None:
    return None if value is None else path(value, name)


def paths(value: object, name: str = "paths") -> list[str]:
    """One path, or an iterable of paths."""
    if isinstance(value, (str, os.PathLike)):
        return [path(value, name)]
    if isinstance(value, (bytes, bytearray)) or not isinstance(value, Iterable):
        raise SettingError(f"{name} must be a file path (str or pathlib.Path) or a list of them, "
                           f"not {_shown(value)}")
    return [path(item, f"each of {name}") for item in value]


def text(value: object, name: str, *, optional: bool = False) -> str | None:
    if value is None and optional:
        return None
    if not isinstance(value, str):
        raise SettingError(f"{name} must be text{' (or None)' if optional else ''}, not {_shown(value)}")
    return value


def config_values(value: object) -> dict[str, Any]:
    """CONFIG values to push: a mapping of field names (text) to values."""
    if not isinstance(value, Mapping):
        raise SettingError(f"values must be a mapping of CONFIG field names to values, such as "
                           f"{{'TransVelMax': 900}}, not {_shown(value)}")
    for key in value:
        if not isinstance(key, str):
            raise SettingError(f"values: a CONFIG field name is text, not {_shown(key)}")
    return dict(value)


def positive_int(value: object, name: str, *, optional: bool = False) -> int | None:
    if value is None and optional:
        return None
    if isinstance(value, bool) or not isinstance(value, int) or value <= 0:
        raise SettingError(f"{name} must be a positive integer{' (or None)' if optional else ''}, "
                           f"not {_shown(value)}")
    return value


def baud_rates(value: object, name: str = "baud") -> list[int] | None:
    """``None`` (scan the usual rates), one rate, or an iterable of rates: positive integers."""
    if value is None:
        return None
    rates: list[Any] = []
    if isinstance(value, int):
        rates = [value]
    elif isinstance(value, Iterable) and not isinstance(value, (str, bytes, bytearray, Mapping)):
        rates = list(value)
    if not rates or any(isinstance(r, bool) or not isinstance(r, int) or r <= 0 for r in rates):
        raise SettingError(f"{name} must be a positive integer (or several, or None for auto), "
                           f"not {_shown(value)}")
    return rates


def names(value: object, name: str) -> tuple[str, ...]:
    """Names: one (text) or an iterable of them; text is one name, never its letters."""
    if isinstance(value, str):
        value = (value,)
    if isinstance(value, (bytes, bytearray, Mapping)) or not isinstance(value, Iterable):
        raise SettingError(f"{name} must be a robot name or a list of them, such as ['Rover'], "
                           f"not {_shown(value)}")
    items = tuple(value)
    for item in items:
        if not isinstance(item, str) or not item:
            raise SettingError(f"{name}: a robot name is text, not {_shown(item)}")
    return items
