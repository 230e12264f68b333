"""A per-process memo that threads share without repeating the work.

``functools.lru_cache`` lets every thread that misses at the same moment compute
the value itself: when ``p2cfg fleet`` checks sixteen robots at once, sixteen
threads would each compile the same schema and parse the same type file.
:func:`once` computes a value once per key; the other callers wait for it.
An exception is not remembered: the next caller tries again.
"""

from __future__ import annotations

import functools
import threading
from collections.abc import Callable, Hashable
from typing import Any, TypeVar

T = TypeVar("T")


def once(maxsize: int = 64) -> Callable[[Callable[..., T]], Callable[..., T]]:
    """Decorate ``fn(*key)`` (positional, hashable arguments) to compute each key once."""

    def decorate(fn: Callable[..., T]) -> Callable[..., T]:
        values: dict[tuple[Hashable, ...], T] = {}
        locks: dict[tuple[Hashable, ...], threading.Lock] = {}
        guard = threading.Lock()

        @functools.wraps(fn)
        def wrapper(*key: Any) -> T:
            with guard:
                if key in values:
                    return values[key]
                lock = locks.setdefault(key, threading.Lock())
            with lock:
                with guard:
                    if key in values:
                        return values[key]
                value = fn(*key)
                with guard:
                    if len(values) >= maxsize:
                        values.pop(next(iter(values)))
                    values[key] = value
                    locks.pop(key, None)
                return value

        def cache_clear() -> None:
            with guard:
                values.clear()

        wrapper.cache_clear = cache_clear  # type: ignore[attr-defined]
        return wrapper

    return decorate
