"""Benchmark for vendor .rop files: read a 109-key file and validate it (in-process)."""

from __future__ import annotations

from typing import Any

from bench._util import ROOT, median_spread, time_calls

TARGET_MS = 10.0
FILE = ROOT / "tests" / "data" / "rop" / "p3at-factory.rop"


def run(quick: bool = False) -> list[dict[str, Any]]:
    from p2cfg.kinds import check_file

    def read_and_validate() -> None:
        result = check_file(str(FILE))
        assert not result.problems, result.problems  # the golden file is valid

    samples = time_calls(read_and_validate, repeat=10 if quick else 50)
    median, spread = median_spread([s * 1000 for s in samples])
    return [{
        "name": "read and validate a 109-key .rop file",
        "median_ms": round(median, 3),
        "spread_ms": round(spread, 3),
        "target": f"< {TARGET_MS:g} ms",
        "met": median < TARGET_MS,
    }]


if __name__ == "__main__":
    for row in run():
        print(row)
