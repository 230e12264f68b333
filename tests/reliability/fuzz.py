"""Settings and invariants shared by the fuzz tests."""

from __future__ import annotations

import os
import time
from collections.abc import Iterator
from contextlib import contextmanager

from hypothesis import HealthCheck, settings

from tests.loadsafe import LOADED

#: per-example time allowed (generous: the slowest example of a bounded run is far below;
#: catches a hang or a blow-up, on a loaded machine too)
PER_EXAMPLE_SECONDS = 2.0 + LOADED


def fuzz_settings(examples: int = 150) -> settings:
    """``max_examples`` for this property, or 20,000 with HYPOTHESIS_PROFILE=long."""
    if os.environ.get("HYPOTHESIS_PROFILE") == "long":
        examples = int(os.environ.get("P2CFG_FUZZ_EXAMPLES", "20000"))
    return settings(max_examples=examples, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large,
                                           HealthCheck.filter_too_much])


@contextmanager
def bounded(what: str, seconds: float = PER_EXAMPLE_SECONDS) -> Iterator[None]:
    t0 = time.perf_counter()
    yield
    took = time.perf_counter() - t0
    assert took < seconds, f"{what} took {took:.2f} s on one example"
