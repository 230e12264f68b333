"""The suite's Ctrl-C tests need SIGINT deliverable, also when the suite was started with it
ignored (``nohup pytest &`` from a shell without job control): tests/conftest.py restores it."""

from __future__ import annotations

import signal
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _ignore_sigint() -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def test_a_suite_started_with_sigint_ignored_gets_python_s_handler_back() -> None:
    code = ("import signal; assert signal.getsignal(signal.SIGINT) == signal.SIG_IGN; "
            "import tests.conftest; "
            "assert signal.getsignal(signal.SIGINT) is signal.default_int_handler")
    subprocess.run([sys.executable, "-c", code], cwd=ROOT, check=True, timeout=60,
                   preexec_fn=_ignore_sigint)  # noqa: PLW1509 (no threads in the child yet)
