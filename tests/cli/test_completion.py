"""Shell completion as the README documents it: click's, under the program name ``p2cfg``."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def _complete(words: str, cword: int) -> list[str]:
    env = {**os.environ, "_P2CFG_COMPLETE": "bash_complete", "COMP_WORDS": words,
           "COMP_CWORD": str(cword)}
    code = "import sys; from p2cfg.cli import main; sys.argv[0] = 'p2cfg'; main()"
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=60, check=True).stdout
    return out.splitlines()


def test_bash_completes_commands_and_subcommands() -> None:
    assert "plain,fleet" in _complete("p2cfg fle", 1)
    assert {"plain,audit", "plain,init", "plain,pull", "plain,push", "plain,status"} <= set(
        _complete("p2cfg fleet ", 2))


def test_the_readme_names_the_variable_click_reads() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert 'eval "$(_P2CFG_COMPLETE=bash_source p2cfg)"' in readme
