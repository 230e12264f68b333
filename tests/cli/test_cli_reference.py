"""docs/cli.md is generated from the commands' --help and must be current."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_cli_reference_is_current() -> None:
    result = subprocess.run([sys.executable, str(ROOT / "tools" / "gen_cli_reference.py"), "--check"],
                            capture_output=True, text=True, cwd=ROOT)
    assert result.returncode == 0, result.stderr


def test_cli_reference_names_the_program_p2cfg() -> None:
    text = (ROOT / "docs" / "cli.md").read_text()
    usages = [line for line in text.splitlines() if line.startswith("Usage: ")]
    assert usages and all(line.startswith("Usage: p2cfg") for line in usages), [
        u for u in usages if not u.startswith("Usage: p2cfg")]


def test_help_texts_do_not_name_an_unconfirmed_tool() -> None:
    # docs/flash-images.md: no public source confirms the name of the P2OS-era cf tool
    text = (ROOT / "docs" / "cli.md").read_text()
    assert "p2oscf" not in text.lower().replace("p2oscf-style", "")


def test_params_format_does_not_promise_a_plain_y_key() -> None:
    text = (ROOT / "docs" / "params-format.md").read_text()
    assert "a hand-written `y:` is read as `y` too" not in text
    assert "`validate` reports a plain\n    `y:` key" in text
