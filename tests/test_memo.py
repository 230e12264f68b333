"""p2cfg.memo.once: threads that miss at the same moment share one computation."""

from __future__ import annotations

import threading

import pytest

from p2cfg.memo import once


def test_concurrent_callers_compute_each_key_once() -> None:
    calls: list[str] = []
    release = threading.Event()

    @once()
    def slow(key: str) -> str:
        calls.append(key)
        release.wait(5)
        return key.upper()

    results: list[str] = []
    threads = [threading.Thread(target=lambda: results.append(slow("a"))) for _ in range(16)]
    for t in threads:
        t.start()
    release.set()
    for t in threads:
        t.join(5)
    assert results == ["A"] * 16
    assert calls == ["a"]
    assert slow("b") == "B" and calls == ["a", "b"]


def test_an_exception_is_not_remembered() -> None:
    tries: list[int] = []

    @once()
    def flaky(n: int) -> int:
        tries.append(n)
        if len(tries) == 1:
            raise OSError("first try fails")
        return n

    with pytest.raises(OSError):
        flaky(1)
    assert flaky(1) == 1 and flaky(1) == 1
    assert tries == [1, 1]


def test_the_oldest_key_goes_when_full() -> None:
    calls: list[int] = []

    @once(maxsize=2)
    def f(n: int) -> int:
        calls.append(n)
        return n

    for n in (1, 2, 3, 1):
        f(n)
    assert calls == [1, 2, 3, 1]
