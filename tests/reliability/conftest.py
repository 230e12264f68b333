"""Hypothesis profiles for the reliability fuzz tests.

The fuzz tests take their settings from :func:`tests.reliability.fuzz.fuzz_settings`,
which reads ``HYPOTHESIS_PROFILE``: unset or ``reliability`` gives the suite's bounded
run (150 examples per property), ``long`` a long local run (20,000; see
docs/fuzzing.md).  Loading a profile globally is done only when the variable names one
of these, so other test directories keep their own settings.
"""

from __future__ import annotations

import os

from hypothesis import HealthCheck, settings

settings.register_profile(
    "reliability", max_examples=150, deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
settings.register_profile(
    "long", max_examples=20_000, deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
)
if os.environ.get("HYPOTHESIS_PROFILE") == "long":
    settings.load_profile("long")

# the suite judges a slow cell instead of killing it (a hang is what outlives this);
# the bench keeps matrix.HARD_LIMIT, the limit docs/reliability.md states
from tests.reliability import matrix as _matrix  # noqa: E402

_matrix.KILL_LIMIT = _matrix.SUITE_KILL_LIMIT
