"""Benchmark for ``p2cfg ros check``: one whole process checking a URDF and a Nav2 file.

The URDF and the Nav2 snippet are ``ros urdf``'s and ``ros nav2``'s output for
p3dx-sh-lms1xx (16 sonar frames, a laser, two wheels): what a user's CI job waits for.
``python -m bench --only roscheck``.
"""

from __future__ import annotations

import tempfile
from pathlib import Path
from typing import Any

from bench._util import ROOT, median_spread, p2cfg_cmd, time_process

#: one check, start-up included
TARGET_S = 0.3


def run(quick: bool = False) -> list[dict[str, Any]]:
    from p2cfg import ros

    params = str(ROOT / "params" / "p3dx-sh-lms1xx.yaml")
    with tempfile.TemporaryDirectory() as tmp:
        urdf, nav2 = Path(tmp) / "robot.urdf", Path(tmp) / "nav2.yaml"
        urdf.write_text(ros.urdf(params).text)
        nav2.write_text(ros.nav2(params).text)
        argv = p2cfg_cmd() + ["ros", "check", str(urdf), str(nav2), "--params", params]
        median, spread = median_spread(time_process(argv, 3 if quick else 10))
    return [{"name": "ros check: a URDF and a Nav2 file, p3dx-sh-lms1xx (whole process)",
             "median_s": round(median, 4), "spread_s": round(spread, 4),
             "target": f"< {TARGET_S:g} s", "met": median < TARGET_S}]


if __name__ == "__main__":
    for row in run():
        print(row)
