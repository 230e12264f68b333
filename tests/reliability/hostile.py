"""Helpers for the hostile-input tests: the corpus, and running p2cfg against the fake robot."""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import Any

from tests.reliability import matrix
from tests.reliability.make_corpus import DATA
from tests.reliability.protocol_hostile import install, unhex

TIMEOUT = 2.0
LIMIT = TIMEOUT + 15.0

__all__ = ["DATA", "install", "unhex", "wire_cases", "run_fake_robot", "Result"]


def wire_cases() -> list[dict[str, Any]]:
    import yaml

    return yaml.safe_load((DATA / "wire.yaml").read_text())["cases"]


@dataclass
class Result:
    code: int | None
    stdout: str
    stderr: str
    seconds: float


def run_fake_robot(case: str, command: str, *extra: str) -> Result:
    """``p2cfg --port hostile://CASE COMMAND`` in a subprocess (the handler registered first)."""
    argv = [sys.executable, "-m", "tests.reliability.hostile_main", "--port", f"hostile://{case}",
            "--timeout", str(TIMEOUT), command, *extra]
    code, out, err, secs = matrix.run(argv, limit=max(LIMIT, matrix.KILL_LIMIT))
    return Result(code, out, err, secs)
