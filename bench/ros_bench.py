"""Benchmarks for ``p2cfg ros``: the URDF of every shipped type, in one process.

Reading the files and writing the text are included (not the file write): it is what a
user waits for.  ``python -m bench --only ros``.
"""

from __future__ import annotations

from typing import Any

from bench._util import median_spread, time_calls

#: ros urdf for all 48 shipped type files, in-process
URDF_ALL_TARGET_MS = 1000.0


def run(quick: bool = False) -> list[dict[str, Any]]:
    from p2cfg.resources import default_params_dir
    from p2cfg.ros import urdf

    types = [str(p) for p in sorted(default_params_dir().glob("*.yaml"))]

    def urdf_all() -> None:
        for path in types:
            urdf(path)

    median, spread = median_spread([t * 1000 for t in time_calls(urdf_all, 2 if quick else 7)])
    return [{"name": f"ros urdf: all {len(types)} shipped types (in-process)",
             "median_ms": round(median, 2), "spread_ms": round(spread, 2),
             "target": f"< {URDF_ALL_TARGET_MS:g} ms", "met": median < URDF_ALL_TARGET_MS}]


if __name__ == "__main__":
    for row in run():
        print(row)
