"""Doctor: ``p2cfg doctor`` on one robot and ``p2cfg fleet doctor`` over 32, whole processes.

Starts ``p2cfg sim --count 32 --listen 127.0.0.1:0`` (real time, TCP), then times,
in the same run, ``p2cfg --port socket://... doctor --seconds S`` for one robot
and ``p2cfg fleet doctor FLEET --seconds S`` for all 32 (what a user waits for,
start-up, handshake, the watch and CLOSE included).

Targets (issue 23): one robot within S + 0.5 s; 32 robots within 1.5x one.
"""

from __future__ import annotations

import os
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = 32
SECONDS = 1.0
ONE_MARGIN = 0.5
RATIO_TARGET = 1.5


def _timed(argv: list[str], env: dict[str, str]) -> tuple[float, int]:
    t0 = time.perf_counter()
    code = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                          cwd=str(ROOT)).returncode
    return time.perf_counter() - t0, code


def run(quick: bool = False) -> list[dict]:
    sys.path.insert(0, str(ROOT))
    from bench._util import process_env, start_sim

    env = process_env()
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    repeat = 3 if quick else 7
    work = Path(tempfile.mkdtemp(prefix="p2cfg-doctor-bench-"))
    sim, addresses = start_sim(ROBOTS, env, ROOT)
    p2cfg = [sys.executable, "-m", "p2cfg", "-q"]
    try:
        lines = ["kind: fleet", "defaults: {simulator: true}", "robots:"]
        for i, address in enumerate(addresses):
            lines += [f"  - name: p2cfg-sim-{i + 1}", f'    port: "socket://{address}"']
        fleet = work / "fleet.yaml"
        fleet.write_text("\n".join(lines) + "\n")
        one_cmd = p2cfg + ["--port", f"socket://{addresses[0]}", "doctor", "--seconds", f"{SECONDS:g}"]
        all_cmd = p2cfg + ["fleet", "doctor", str(fleet), "--seconds", f"{SECONDS:g}"]
        one: list[float] = []
        many: list[float] = []
        _timed(one_cmd, env)  # warm-up
        for _ in range(repeat):
            for argv, into in ((one_cmd, one), (all_cmd, many)):
                wall, code = _timed(argv, env)
                if code != 0:
                    raise RuntimeError(f"{' '.join(argv[3:5])} exited {code}")
                into.append(wall)
    finally:
        sim.send_signal(signal.SIGTERM)
        try:
            sim.wait(timeout=10)
        except subprocess.TimeoutExpired:
            sim.kill()
            sim.wait()
        if sim.stdout:
            sim.stdout.close()
        for path in work.iterdir():
            path.unlink()
        work.rmdir()
    med_one, med_many = statistics.median(one), statistics.median(many)
    limit = SECONDS + ONE_MARGIN
    return [
        {"name": f"doctor: p2cfg doctor --seconds {SECONDS:g}, one robot (sim, TCP)",
         "value": med_one * 1000, "unit": "ms", "spread": (max(one) - min(one)) * 1000,
         "target": f"<= {limit * 1000:.0f} ms", "met": med_one <= limit,
         "note": f"{repeat} runs, whole process"},
        {"name": f"doctor: p2cfg fleet doctor --seconds {SECONDS:g}, {ROBOTS} robots",
         "value": med_many * 1000, "unit": "ms", "spread": (max(many) - min(many)) * 1000,
         "target": "-", "met": True, "note": f"{repeat} runs, whole process"},
        {"name": f"doctor: fleet doctor of {ROBOTS} robots / doctor of 1", "value": med_many / med_one,
         "unit": "x", "target": f"<= {RATIO_TARGET:g} x", "met": med_many / med_one <= RATIO_TARGET,
         "note": "same run"},
    ]


if __name__ == "__main__":
    for row in run(quick=True):
        print(row)
