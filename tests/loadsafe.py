"""Bounds for the tests that must watch the wall clock, robust on a loaded machine (issue 25).

The suite runs in parallel (pytest-xdist) beside other work, so a step that takes 0.1 s on an
idle machine may take seconds.  A test therefore never asserts speed (``python -m bench``
measures that).  Where a test must watch the clock (a timeout is honoured, one job does not
wait for another, a refusal does not read the whole input) it asserts, in this order of
preference:

* something that is not time: memory (:func:`peak_bytes`), the simulator's virtual clock,
  a count of calls;
* ordering: at least the timeout was waited; one job ended before the other;
* an upper bound of the step's own time plus :data:`LOADED` seconds, which still catches a
  hang or a wait for something that never comes.
"""

from __future__ import annotations

import tracemalloc
from collections.abc import Iterator
from contextlib import contextmanager

#: seconds a loaded 2-core machine may add to a step that takes well under a second idle
LOADED = 10.0


class Peak:
    """The peak of traced Python memory inside a :func:`peak_bytes` block, in bytes."""

    bytes = 0


@contextmanager
def peak_bytes() -> Iterator[Peak]:
    """Trace Python allocations in the block; ``.bytes`` is their peak afterwards."""
    peak = Peak()
    tracemalloc.start()
    try:
        yield peak
        peak.bytes = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
