"""The benchmark runner's own helpers: where it finds check-jsonschema, and how it marks targets."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

from bench.__main__ import _met
from bench.validate_bench import find_check_jsonschema


def test_a_row_without_a_target_verdict_is_not_marked_no() -> None:
    assert [_met(True), _met(False), _met(None)] == ["yes", "NO", "-"]


@pytest.mark.skipif(os.name == "nt", reason="POSIX executable bits")
def test_check_jsonschema_beside_the_interpreter_is_found_without_path(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A venv that is not activated: the tool is beside sys.executable, not on PATH."""
    tool = tmp_path / "check-jsonschema"
    tool.write_text("#!/bin/sh\n")
    tool.chmod(0o755)
    monkeypatch.setattr(sys, "executable", str(tmp_path / "python"))
    monkeypatch.setenv("PATH", str(tmp_path / "nowhere"))
    assert find_check_jsonschema() == str(tool)
    tool.chmod(0o644)  # not executable: not taken
    assert find_check_jsonschema() is None
