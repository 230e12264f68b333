"""Running one job per robot, many at once, and stopping them all cleanly.

Each robot gets its own thread and its own link; a link's time limits come
from the robot's own ``--timeout``, so a silent robot never holds up the
others.  Stopping (Ctrl-C) works through the clock each link is given: once
the run is stopped, the clock raises :class:`p2cfg.errors.Interrupted`, which
every link loop notices within one read slice (20 ms); the link's ``with``
block then sends CLOSE where connected and closes the port.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from dataclasses import dataclass
from typing import Generic, TypeVar

from p2cfg.errors import Interrupted

T = TypeVar("T")
R = TypeVar("R")

#: how often the waiting thread wakes (progress, Ctrl-C) while robots are worked on
TICK = 0.1


class StopClock:
    """``time.monotonic`` that raises :class:`Interrupted` once the run is stopped."""

    def __init__(self, stop: threading.Event) -> None:
        self.stop = stop

    def __call__(self) -> float:
        if self.stop.is_set():
            raise Interrupted("stopped by the user (Ctrl-C); the link was closed")
        return time.monotonic()


@dataclass
class Outcome(Generic[R]):
    """A robot's result, or None when the run was stopped before the robot's turn."""

    result: R | None
    seconds: float = 0.0


#: ``progress(done, total)`` after each robot
ProgressFn = Callable[[int, int], None]


def run_all(
    items: Sequence[T],
    work: Callable[[T, StopClock], R],
    *,
    jobs: int,
    progress: ProgressFn | None = None,
) -> tuple[list[Outcome[R]], bool]:
    """``work(item, clock)`` for every item, ``jobs`` at a time; results in input order.

    ``work`` must turn every expected failure of its robot into its result (it
    runs in a worker thread).  Returns the outcomes and whether the run was
    interrupted: on Ctrl-C the running jobs are stopped through their clocks
    (their links close and send CLOSE), jobs not yet started are not started
    (their outcome's result is None), and the call returns once every running
    job has finished.
    """
    stop = threading.Event()
    clock = StopClock(stop)
    outcomes: list[Outcome[R]] = [Outcome(None) for _ in items]
    if not items:
        return outcomes, False

    def one(index: int) -> None:
        start = time.monotonic()
        if stop.is_set():
            return
        outcomes[index] = Outcome(work(items[index], clock), time.monotonic() - start)

    interrupted = False
    done_count = 0
    pool = ThreadPoolExecutor(max_workers=max(1, min(jobs, len(items))),
                              thread_name_prefix="p2cfg-fleet")
    try:
        pending: set[Future[None]] = {pool.submit(one, i) for i in range(len(items))}
        try:
            while pending:
                finished, pending = wait(pending, timeout=TICK, return_when=FIRST_COMPLETED)
                for fut in finished:
                    fut.result()
                    done_count += 1
                    if progress is not None:
                        progress(done_count, len(items))
        except KeyboardInterrupt:
            interrupted = True
            stop.set()
            for fut in pending:
                fut.cancel()
            _wait_quietly(pending)
    finally:
        pool.shutdown(wait=True)
    return outcomes, interrupted


def _wait_quietly(pending: set[Future[None]]) -> None:
    """Wait for the running jobs to notice the stop; a second Ctrl-C does not abandon them."""
    while pending:
        try:
            _, pending = wait(pending, timeout=TICK)
        except KeyboardInterrupt:
            continue
