"""tools/suite_cpu.py: the per-file CPU table the suite's speed work is steered by."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tools"))

import suite_cpu  # noqa: E402

sys.path.pop(0)


def test_summary_adds_up_per_file_and_sorts_by_total(tmp_path: Path) -> None:
    records = [["tests/a/test_x.py::t1", 1.0, 0.5], ["tests/a/test_x.py::t2", 0.25, 0.0],
               ["tests/b/test_y.py::t[1]", 0.5, 3.0]]
    (tmp_path / "cpu-1.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records[:2]))
    (tmp_path / "cpu-2.jsonl").write_text(json.dumps(records[2]) + "\n")
    assert suite_cpu.summary(tmp_path, 10).splitlines() == [
        "  CPU s     own children tests  file",
        "    3.5     0.5      3.0     1  tests/b/test_y.py",
        "    1.8     1.2      0.5     2  tests/a/test_x.py",
        "    5.2     1.8      3.5     3  all tests (worker start-up and collection not included)",
    ]


def test_summary_without_records_says_how_to_make_them(tmp_path: Path) -> None:
    assert "run pytest with -p suite_cpu" in suite_cpu.summary(tmp_path, 10)


def test_the_plugin_records_a_test_s_children(tmp_path: Path) -> None:
    (tmp_path / "test_spin.py").write_text(
        "import subprocess, sys\n"
        "def test_child():\n"
        "    subprocess.run([sys.executable, '-c', 'sum(range(3_000_000))'], check=True)\n")
    env = {**os.environ, "PYTHONPATH": str(ROOT / "tools"), "SUITE_CPU_DIR": str(tmp_path / "rec")}
    subprocess.run([sys.executable, "-m", "pytest", "-q", "-n", "0", "-p", "suite_cpu",
                    "-p", "no:cacheprovider", str(tmp_path / "test_spin.py")],
                   cwd=tmp_path, env=env, check=True, capture_output=True, timeout=120)
    (line,) = "".join(p.read_text() for p in (tmp_path / "rec").glob("cpu-*.jsonl")).splitlines()
    nodeid, own, children = json.loads(line)
    assert nodeid == "test_spin.py::test_child" and own >= 0 and children > 0
