"""Fleet audit: ``p2cfg fleet audit`` of 1, 8 and 32 robots of ``p2cfg sim --count 32`` over TCP.

Starts ``p2cfg sim --count 32 --listen 127.0.0.1:0``, writes a fleet file for
the first 1, 8 and 32 robots (images pulled once with ``p2cfg fleet pull``, a
params directory with a name file per robot), then times whole ``p2cfg fleet
audit`` processes (what a user or a CI job waits for, start-up included) and
records each one's peak memory (``ru_maxrss`` from ``wait4``).  It also
reports how much CPU the simulator process used during the 32-robot audits,
to tell whether its single selectors loop is what limits the run.

Target: 32 robots in at most 2x the time of 1.
"""

from __future__ import annotations

import os
import shutil
import signal
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROBOTS = 32
SIZES = (1, 8, 32)
RATIO_TARGET = 2.0


def _cpu_seconds(pid: int) -> float:
    """utime + stime of a process, from /proc/PID/stat."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def _timed(argv: list[str], env: dict[str, str]) -> tuple[float, float, int]:
    """Wall seconds, peak RSS (MiB) and exit code of one process."""
    t0 = time.perf_counter()
    proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env,
                            cwd=str(ROOT))
    _pid, status, usage = os.wait4(proc.pid, 0)
    wall = time.perf_counter() - t0
    proc.returncode = os.waitstatus_to_exitcode(status)
    return wall, usage.ru_maxrss / 1024.0, proc.returncode


def _fleet(directory: Path, addresses: list[str], n: int) -> Path:
    lines = ["kind: fleet", "defaults: {params: params, simulator: true}", "robots:"]
    for i, address in enumerate(addresses[:n]):
        lines += [f"  - name: p2cfg-sim-{i + 1}", f'    port: "socket://{address}"']
    path = directory / f"fleet-{n}.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def run(quick: bool = False) -> list[dict]:
    sys.path.insert(0, str(ROOT))
    from bench._util import process_env, start_sim

    env = process_env()
    env["PYTHONPATH"] = str(ROOT) + os.pathsep + env.get("PYTHONPATH", "")
    repeat = 3 if quick else 7
    work = Path(tempfile.mkdtemp(prefix="p2cfg-fleet-bench-"))
    sim, addresses = start_sim(ROBOTS, env, ROOT)
    try:
        params = work / "params"
        params.mkdir()
        shutil.copy(ROOT / "params" / "p3dx-sh.yaml", params)
        for i in range(ROBOTS):
            (params / f"p2cfg-sim-{i + 1}.yaml").write_text(f"kind: robot-name\nname: p2cfg-sim-{i + 1}\n")
        fleets = {n: _fleet(work, addresses, n) for n in SIZES}
        p2cfg = [sys.executable, "-m", "p2cfg"]
        subprocess.run(p2cfg + ["fleet", "pull", str(fleets[ROBOTS])], check=True, env=env,
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        walls: dict[int, list[float]] = {n: [] for n in SIZES}
        peaks: dict[int, float] = dict.fromkeys(SIZES, 0.0)
        sim_cpu = sim_wall = 0.0
        for n in SIZES:
            _timed(p2cfg + ["fleet", "audit", str(fleets[n])], env)  # warm-up
        for _ in range(repeat):
            for n in SIZES:
                cpu0 = _cpu_seconds(sim.pid)
                wall, peak, code = _timed(p2cfg + ["fleet", "audit", str(fleets[n])], env)
                if code != 0:
                    raise RuntimeError(f"fleet audit of {n} robots exited {code}")
                if n == ROBOTS:
                    sim_cpu += _cpu_seconds(sim.pid) - cpu0
                    sim_wall += wall
                walls[n].append(wall)
                peaks[n] = max(peaks[n], peak)
    finally:
        sim.send_signal(signal.SIGTERM)
        try:
            sim.wait(timeout=10)
        except subprocess.TimeoutExpired:
            sim.kill()
            sim.wait()
        if sim.stdout:
            sim.stdout.close()
        shutil.rmtree(work, ignore_errors=True)
    rows = []
    med = {n: statistics.median(walls[n]) for n in SIZES}
    for n in SIZES:
        rows.append({"name": f"fleet: p2cfg fleet audit of {n} robot{'s' if n > 1 else ''} "
                             f"(sim --count {ROBOTS}, TCP)",
                     "value": med[n] * 1000, "unit": "ms",
                     "spread": (max(walls[n]) - min(walls[n])) * 1000, "target": "-", "met": True,
                     "note": f"peak RSS {peaks[n]:.0f} MiB; {repeat} runs, whole process"})
    ratio = med[ROBOTS] / med[1]
    rows.append({"name": f"fleet: audit time of {ROBOTS} robots / 1 robot", "value": ratio, "unit": "x",
                 "target": f"<= {RATIO_TARGET:g} x", "met": ratio <= RATIO_TARGET,
                 "note": f"the simulator used {sim_cpu / max(sim_wall, 1e-9) * 100:.0f} % of one core "
                         f"during the {ROBOTS}-robot audits"})
    return rows


if __name__ == "__main__":
    for row in run():
        print(row)
