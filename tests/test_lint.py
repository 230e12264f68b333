"""The code stays lint- and type-clean: ``ruff check`` and ``mypy p2cfg`` exit 0.

Both run as subprocesses of this interpreter (``python -m ruff`` / ``python -m mypy``)
from the repository root, so they read their settings from ``pyproject.toml``.
Each test skips when its tool is not installed (``pip install -e '.[test]'`` brings both).
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]

#: what ``ruff check`` covers (``tools`` is not in the sdist: only paths present are passed)
RUFF_PATHS = ["p2cfg", "tests", "bench", "tools"]


#: a bound that catches a hung tool, not a slow one: a cold mypy on a loaded machine takes minutes
TOOL_LIMIT = 500


def _run_tool(module: str, *args: str) -> None:
    if importlib.util.find_spec(module) is None:
        pytest.skip(f"{module} is not installed (pip install -e '.[test]')")
    cmd = [sys.executable, "-m", module, *args]
    result = subprocess.run(
        cmd, cwd=REPO_ROOT, capture_output=True, text=True, timeout=TOOL_LIMIT, check=False
    )
    output = (result.stdout + result.stderr).strip()
    assert result.returncode == 0, (
        f"`{' '.join(['python', '-m', module, *args])}` exited {result.returncode}:\n{output}"
    )


@pytest.mark.timeout(TOOL_LIMIT + 20)
def test_ruff_check_is_clean() -> None:
    paths = [p for p in RUFF_PATHS if (REPO_ROOT / p).is_dir()]
    _run_tool("ruff", "check", *paths)


@pytest.mark.slow
@pytest.mark.timeout(TOOL_LIMIT + 20)
def test_mypy_is_clean() -> None:
    _run_tool("mypy", "p2cfg")
