"""Benchmarks for ``p2cfg params plot``: draw one robot, check all 48 shipped types (in-process).

Reading the files is included: it is what a user waits for.  ``python -m bench --only plot``.
"""

from __future__ import annotations

from typing import Any

from bench._util import median_spread, time_calls

#: drawing one robot should feel instant next to starting the program
DRAW_TARGET_MS = 50.0
#: --check over every shipped type file (48 files)
CHECK_TARGET_MS = 1000.0


def run(quick: bool = False) -> list[dict[str, Any]]:
    from p2cfg.params.plot import plot
    from p2cfg.resources import default_params_dir
    from p2cfg.yamlio import read_yaml

    shipped = default_params_dir()
    types = sorted(shipped.glob("*.yaml"))

    def draw_one() -> None:
        plot([read_yaml(shipped / "peoplebot-sh-lms1xx.yaml")])

    def check_all() -> None:
        plot([read_yaml(p) for p in types], with_checks=True)

    rows = []
    for name, fn, target, repeat in (
        ("params plot: draw one robot (peoplebot-sh-lms1xx, 32 sonars)", draw_one,
         DRAW_TARGET_MS, 5 if quick else 30),
        (f"params plot --check: all {len(types)} shipped types", check_all, CHECK_TARGET_MS, 2 if quick else 7),
    ):
        median, spread = median_spread([t * 1000 for t in time_calls(fn, repeat)])
        rows.append({"name": name, "median_ms": round(median, 2), "spread_ms": round(spread, 2),
                     "target": f"< {target:g} ms", "met": median < target})
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
