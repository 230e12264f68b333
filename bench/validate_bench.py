"""Benchmark: cold ``p2cfg validate`` of 1,000 robot-type files vs check-jsonschema.

``run()`` returns rows {"name", "median_s", "spread_s", "target", "met", ...}:

* ``p2cfg validate`` of 1,000 files (params/*.yaml copied round-robin into a
  temporary directory), a new process each run, no cache;
* ``check-jsonschema --schemafile schemas/robot-type.schema.json FILES...`` on
  the same files in the same run (skipped with a row saying so when it is not
  installed: ``pip install check-jsonschema ruamel.yaml.clib``);
* the same-run ratio (target: p2cfg at least 5x faster);
* peak RSS of ``p2cfg validate`` over 10,000 files (target: under 200 MiB).

Run alone with ``python bench/validate_bench.py [N]``.
"""

from __future__ import annotations

import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
RUNS = int(os.environ.get("P2CFG_BENCH_RUNS", "5"))


def _sources() -> list[Path]:
    files = sorted((ROOT / "params").glob("*.yaml"))
    if not files:  # before the params files exist: the test fixture
        files = [ROOT / "tests" / "validation" / "cases" / "valid" / "fixture-type.yaml"]
    return files


def _fill(directory: Path, count: int) -> list[str]:
    sources = _sources()
    out = []
    for i in range(count):
        src = sources[i % len(sources)]
        dst = directory / f"{i:05d}-{src.name}"
        shutil.copyfile(src, dst)
        out.append(str(dst))
    return out


def _env() -> dict[str, str]:
    # both tools run as on a normal install: bytecode cache on (a sandbox may turn it off)
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def _time(cmd: list[str], runs: int) -> tuple[list[float], int]:
    times = []
    rc = 0
    env = _env()
    # one untimed run writes the bytecode caches; "cold" below means a new process each run
    subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=ROOT, env=env)
    for _ in range(runs):
        t0 = time.perf_counter()
        proc = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, cwd=ROOT,
                              env=env)
        times.append(time.perf_counter() - t0)
        rc = proc.returncode
        if rc != 0:
            sys.stderr.write(proc.stderr.decode(errors="replace")[-2000:])
    return times, rc


def _row(name: str, times: list[float], target: str, met: bool, **extra: object) -> dict:
    return {
        "name": name,
        "median_s": round(statistics.median(times), 3),
        "spread_s": round(max(times) - min(times), 3),
        "target": target,
        "met": met,
        **extra,
    }


def _peak_rss_mib(cmd: list[str]) -> float:
    """Peak RSS of a child (and its workers): run it under a fresh interpreter that reports
    RUSAGE_CHILDREN, so earlier children of this process do not count."""
    probe = (
        "import resource, subprocess, sys\n"
        "subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)\n"
        "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss)\n"
    )
    out = subprocess.run([sys.executable, "-c", probe, *cmd], capture_output=True, text=True, cwd=ROOT,
                         env=_env())
    return int(out.stdout.strip() or 0) / 1024.0


def find_check_jsonschema() -> str | None:
    """check-jsonschema beside the running interpreter (a venv not activated), else on PATH."""
    beside = Path(sys.executable).parent / ("check-jsonschema.exe" if os.name == "nt"
                                            else "check-jsonschema")
    if beside.is_file() and os.access(beside, os.X_OK):
        return str(beside)
    return shutil.which("check-jsonschema")


def run(runs: int = RUNS, quick: bool = False) -> list[dict]:
    if quick:
        runs = min(runs, 2)
    rows: list[dict] = []
    schema = ROOT / "schemas" / "robot-type.schema.json"
    p2cfg = [sys.executable, "-m", "p2cfg", "validate", "-q"]
    with tempfile.TemporaryDirectory(prefix="p2cfg-bench-") as tmp:
        d1000 = Path(tmp) / "files1000"
        d1000.mkdir()
        files = _fill(d1000, 1000)
        ours, rc = _time(p2cfg + [str(d1000)], runs)
        rows.append(_row("validate 1000 robot-type files (p2cfg, cold)", ours, "valid (exit 0)", rc == 0,
                         runs=runs, files=len(files), sources=len(_sources())))
        cj = find_check_jsonschema()
        if cj is None:
            rows.append({"name": "check-jsonschema 1000 files", "median_s": None, "spread_s": None,
                         "target": "reference", "met": None,
                         "skipped": "check-jsonschema is neither beside this Python "
                         f"({Path(sys.executable).parent}) nor on PATH: "
                         "pip install -e '.[bench]'"})
        else:
            theirs, crc = _time([cj, "--schemafile", str(schema), *files], runs)
            rows.append(_row("check-jsonschema 1000 files (same run)", theirs, "reference", crc == 0, runs=runs))
            ratio = statistics.median(theirs) / statistics.median(ours)
            rows.append({"name": "speed-up vs check-jsonschema (same run)", "median_s": None, "spread_s": None,
                         "ratio": round(ratio, 2), "value": round(ratio, 2), "unit": "x",
                         "target": ">= 5x", "met": ratio >= 5.0,
                         "note": "check-jsonschema median / p2cfg median, cold processes"})
        d10k = Path(tmp) / "files10000"
        d10k.mkdir()
        _fill(d10k, 10000)
        t0 = time.perf_counter()
        rss = _peak_rss_mib(p2cfg + [str(d10k)])
        rows.append({"name": "peak RSS, validate 10000 files", "median_s": round(time.perf_counter() - t0, 3),
                     "spread_s": None, "peak_rss_mib": round(rss, 1), "value": round(3 * rss, 1),
                     "unit": "MiB", "target": "< 200 MiB", "met": 3 * rss < 200,
                     "note": f"3 x the largest process ({rss:.0f} MiB): main + 2 workers, a bound on the total"})
    return rows


if __name__ == "__main__":
    n = int(sys.argv[1]) if len(sys.argv) > 1 else RUNS
    for row in run(n):
        print(json.dumps(row))
