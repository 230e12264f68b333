"""Benchmarks for parameter files: load one file, resolve one lookup, import a whole ARIA
directory (in-process)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable
from typing import Any

TARGET_MS = 20.0
IMPORT_DIR_TARGET_MS = 1000.0


def _measure(fn: Callable[[], Any], repeat: int = 30) -> tuple[float, float]:
    fn()  # warm caches (schema catalog, imports)
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        fn()
        times.append((time.perf_counter() - start) * 1000)
    return statistics.median(times), max(times) - min(times)


def run(quick: bool = False) -> list[dict[str, Any]]:
    from p2cfg.params.io import load_param_file
    from p2cfg.params.lookup import lookup
    from p2cfg.resources import default_params_dir

    shipped = default_params_dir()
    rows = []
    for name, fn in (
        ("load one params file", lambda: load_param_file(shipped / "p3dx-sh.yaml")),
        (
            "resolve a lookup (subclass + name)",
            lambda: lookup("Pioneer", "P3DX-SH", "Rover", params_dir=shipped),
        ),
    ):
        median, spread = _measure(fn)
        rows.append(
            {
                "name": name,
                "median_ms": round(median, 3),
                "spread_ms": round(spread, 3),
                "target": f"< {TARGET_MS:g} ms",
                "met": median < TARGET_MS,
            }
        )
    rows.append(_import_dir_row(shipped, quick))
    return rows


def _import_dir_row(shipped: Any, quick: bool) -> dict[str, Any]:
    """``p2cfg aria import DIR``'s library call on the 48 files ARIA ships, into a fresh directory.

    The .p files are written from the shipped YAML (p2cfg's export is byte-exact with
    ARIA's files), so the benchmark needs no ARIA install.  Each run writes all 48 YAML
    files (atomic: temporary file, fsync, rename).
    """
    import tempfile
    from pathlib import Path

    from p2cfg.params.aria import convert_all, expand_sources, import_file, write_p
    from p2cfg.params.io import load_param_file

    with tempfile.TemporaryDirectory(prefix="p2cfg-bench-") as tmp:
        src = Path(tmp) / "params"
        src.mkdir()
        for y in sorted(shipped.glob("*.yaml")):
            (src / f"{y.stem}.p").write_text(write_p(load_param_file(y)), encoding="ascii")
        sources, _ = expand_sources([str(src)], ".p")
        runs = [0]

        def once() -> None:
            runs[0] += 1
            out = Path(tmp) / f"out{runs[0]}"
            out.mkdir()
            batch = convert_all(import_file, sources, out)
            assert not batch.failed and len(batch.done) == 48, batch.summary()

        median, spread = _measure(once, repeat=3 if quick else 10)
    return {
        "name": f"import a {len(sources)}-file ARIA directory",
        "median_ms": round(median, 1),
        "spread_ms": round(spread, 1),
        "target": f"< {IMPORT_DIR_TARGET_MS / 1000:g} s",
        "met": median < IMPORT_DIR_TARGET_MS,
        "note": "p2cfg aria import DIR --to DIR: parse, YAML, validate, atomic write",
    }


if __name__ == "__main__":
    for row in run():
        print(row)
