"""Where the suite's CPU time goes: per test file, the test process's own and its children's.

The suite is CPU-bound on a 2-core machine (its wall time is about its CPU time over the
cores), so the files that cost most CPU are the ones to make cheaper.  Usage, from the
repository::

    PYTHONPATH=tools .venv/bin/python -m pytest -p suite_cpu          # records, then
    python tools/suite_cpu.py [--top 25] [--dir DIR]                   # the table

As a pytest plugin (``-p suite_cpu``), each worker appends one JSON line per test to
``DIR/cpu-<pid>.jsonl`` (DIR: $SUITE_CPU_DIR, default ``<tmp>/p2cfg-suite-cpu``, emptied by
the controller at the start): the test's id, the CPU seconds its process spent (threads
included: the in-process simulator) and those of the subprocesses it waited for.  Work a
module fixture starts in the background is counted in the test that waits for it.  The
workers' start-up and collection are not in any test (the summary prints the total, to
compare with ``time``'s user + sys).  Not a test: a tool for finding what to speed up.
"""

from __future__ import annotations

import argparse
import collections
import json
import os
import resource
import shutil
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path
from typing import Any

DIR = Path(os.environ.get("SUITE_CPU_DIR") or Path(tempfile.gettempdir()) / "p2cfg-suite-cpu")


def _cpu() -> tuple[float, float]:
    own = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime, kids.ru_utime + kids.ru_stime


# ---------------------------------------------------------------- the pytest plugin


def pytest_configure(config: Any) -> None:
    if not os.environ.get("PYTEST_XDIST_WORKER"):
        shutil.rmtree(DIR, ignore_errors=True)
    DIR.mkdir(parents=True, exist_ok=True)


def _hookwrapper(fn: Any) -> Any:
    import pytest

    return pytest.hookimpl(hookwrapper=True)(fn)


@_hookwrapper
def pytest_runtest_protocol(item: Any, nextitem: Any) -> Iterator[None]:
    before = _cpu()
    yield
    after = _cpu()
    line = json.dumps([item.nodeid, after[0] - before[0], after[1] - before[1]])
    with open(DIR / f"cpu-{os.getpid()}.jsonl", "a", encoding="utf-8") as f:
        f.write(line + "\n")


# ---------------------------------------------------------------- the summary


def summary(directory: Path, top: int) -> str:
    files: dict[str, list[float]] = collections.defaultdict(lambda: [0.0, 0.0, 0])
    for path in sorted(directory.glob("cpu-*.jsonl")):
        for line in path.read_text(encoding="utf-8").splitlines():
            nodeid, own, kids = json.loads(line)
            entry = files[nodeid.split("::")[0]]
            entry[0] += own
            entry[1] += kids
            entry[2] += 1
    if not files:
        return f"no records in {directory}: run pytest with -p suite_cpu first (see --help)"
    own = sum(e[0] for e in files.values())
    kids = sum(e[1] for e in files.values())
    rows = [f"{'CPU s':>7} {'own':>7} {'children':>8} {'tests':>5}  file"]
    for name, (o, k, n) in sorted(files.items(), key=lambda kv: -(kv[1][0] + kv[1][1]))[:top]:
        rows.append(f"{o + k:7.1f} {o:7.1f} {k:8.1f} {int(n):5}  {name}")
    rows.append(f"{own + kids:7.1f} {own:7.1f} {kids:8.1f} {sum(int(e[2]) for e in files.values()):5}"
                "  all tests (worker start-up and collection not included)")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--top", type=int, default=25, help="files shown (default 25)")
    parser.add_argument("--dir", type=Path, default=DIR, help=f"the records (default {DIR})")
    args = parser.parse_args(argv)
    print(summary(args.dir, args.top))
    return 0


if __name__ == "__main__":
    sys.exit(main())
