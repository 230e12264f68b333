"""run_all: "the others never wait for a silent robot", measured for the whole run.

Asserting each robot's own seconds cannot catch a pool one worker too small: a robot
that waited in the queue for the silent one still reports a short session.  Here every
job waits at a barrier for all the others: it passes only if ``jobs`` robots are really
worked on at once.  No clock is read.
"""

from __future__ import annotations

import threading

import pytest

from p2cfg.fleet.run import run_all


@pytest.mark.parametrize(("n", "jobs"), [(2, 2), (5, 5), (5, 8)])
def test_all_robots_are_in_flight_at_once(n: int, jobs: int) -> None:
    barrier = threading.Barrier(n, timeout=30)

    def work(item: int, clock) -> int:
        barrier.wait()  # raises BrokenBarrierError if fewer than n run at once
        return item * 10

    outcomes, interrupted = run_all(list(range(n)), work, jobs=jobs)
    assert not interrupted
    assert [o.result for o in outcomes] == [i * 10 for i in range(n)]


def test_no_more_than_jobs_at_once() -> None:
    lock = threading.Lock()
    running = peak = 0
    gate = threading.Event()

    def work(item: int, clock) -> int:
        nonlocal running, peak
        with lock:
            running += 1
            peak = max(peak, running)
            if running == 2:
                gate.set()
        gate.wait(30)
        with lock:
            running -= 1
        return item

    outcomes, _ = run_all(list(range(6)), work, jobs=2)
    assert [o.result for o in outcomes] == list(range(6))
    assert peak == 2
