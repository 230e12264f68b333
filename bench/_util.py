"""Small helpers shared by the benchmarks."""

from __future__ import annotations

import os
import platform
import statistics
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def p2cfg_cmd() -> list[str]:
    """How to run the p2cfg command from this checkout."""
    return [sys.executable, "-m", "p2cfg"]


def median_spread(samples: list[float]) -> tuple[float, float]:
    """Median and spread (max - min) of the samples."""
    return statistics.median(samples), (max(samples) - min(samples)) if samples else 0.0


def time_calls(fn: Callable[[], object], repeat: int, warmup: int = 1) -> list[float]:
    for _ in range(warmup):
        fn()
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return out


def process_env() -> dict[str, str]:
    """The environment for timed child processes: as on a normal install, with Python's
    bytecode cache on (some sandboxes set PYTHONDONTWRITEBYTECODE, which makes every
    start-up compile p2cfg from source)."""
    env = dict(os.environ)
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    return env


def time_process(argv: list[str], repeat: int, env: dict[str, str] | None = None,
                 warmup: int = 1) -> list[float]:
    """Wall times of ``argv`` run ``repeat`` times (after ``warmup`` untimed runs)."""
    env = env if env is not None else process_env()
    for _ in range(warmup):
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       env=env, cwd=ROOT)
    out = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        subprocess.run(argv, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                       env=env, cwd=ROOT)
        out.append(time.perf_counter() - t0)
    return out


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    return (f"{platform.system()} {platform.release()}, {os.cpu_count()} cores, {cpu}, "
            f"Python {platform.python_version()}")


def start_sim(count: int, env: dict[str, str], cwd: Path) -> tuple[subprocess.Popen[str], list[str]]:
    """``p2cfg sim --count COUNT`` on free TCP ports, and the addresses it prints."""
    proc = subprocess.Popen(
        [sys.executable, "-m", "p2cfg", "-q", "sim", "--count", str(count), "--listen", "127.0.0.1:0"],
        stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, cwd=str(cwd), env=env)
    addresses = []
    for _ in range(count):
        line = proc.stdout.readline().strip() if proc.stdout else ""
        if not line:
            raise RuntimeError("p2cfg sim did not print its addresses")
        addresses.append(line)
    return proc, addresses
