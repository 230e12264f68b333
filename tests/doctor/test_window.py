"""The doctor's watch counts what came within its window, over the window's length."""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import p2cfg.doctor as doctor
from p2cfg.doctor import Observation
from p2cfg.doctor.collect import IO_PACKET, watch
from p2cfg.protocol.connection import OtherPacket

IOPAC = bytes([1, 0, 0, 0, 0, 1, 0, 0])  # nDigIn, DIGIN, bumps, IRS, nDigOut, DIGOUT, nAn 0


class _Link:
    """A link whose reads end where told (a read may end past the watch, by up to a slice)."""

    def __init__(self, arrivals: list[float]) -> None:
        self.now = 0.0
        self.arrivals = arrivals
        self.sent: list[tuple[int, int | None]] = []

    def clock(self) -> float:
        return self.now

    def send(self, command: int, arg: int | None = None) -> None:
        self.sent.append((command, arg))

    def events(self, seconds: float) -> Iterator[Any]:
        for t in self.arrivals:
            self.now = t
            yield OtherPacket(IO_PACKET, IOPAC)


def test_an_event_at_the_end_of_the_window_counts_one_read_past_it_does_not() -> None:
    link = _Link([0.5, 1.0, 1.015])
    obs = Observation()
    watch(link, 1.0, obs, start=0.0)
    assert [s.t for s in obs.io] == [0.5, 1.0]
    assert obs.seconds == 1.0


def test_a_watch_that_ends_early_is_as_long_as_it_was() -> None:
    link = _Link([0.2, 0.4])
    obs = Observation()
    watch(link, 1.0, obs, start=0.0)
    assert [s.t for s in obs.io] == [0.2, 0.4]
    assert obs.seconds == 0.4


def test_a_robot_at_another_rate_is_not_reported_slow_for_the_baud_search() -> None:
    """sim:// at HostBaud 38400: the last read of the watch ended 19 ms past it, so the
    window read 1.019 s and 10 SIPs became 9.8/s."""
    report = doctor.run("sim://p3at-sh?clock=virtual&baud=38400", seconds=1)
    link = next(c for c in report.checks if c.name == "link")
    assert report.seconds == 1.0
    assert link.summary.startswith("10 SIPs at 10.0/s"), link.summary
