"""The pre-commit hook is given the files `p2cfg validate DIR` checks: *.yaml, *.yml and *.rop."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from p2cfg.kinds import WALK_SUFFIXES

ROOT = Path(__file__).resolve().parents[1]


def _hook() -> dict:
    (hook,) = yaml.safe_load((ROOT / ".pre-commit-hooks.yaml").read_text(encoding="utf-8"))
    return hook


@pytest.mark.parametrize("name", ["params/p3dx-sh.yaml", "a.yml", "images/Rover.rop",
                                  "IMAGES/ROVER.ROP", "x.FLASH.YAML"])
def test_the_hook_takes_every_file_validate_dir_takes(name: str) -> None:
    hook = _hook()
    assert re.search(hook["files"], name)
    assert name.lower().endswith(WALK_SUFFIXES)
    assert hook["types"] == ["file"]  # no `yaml` tag, which would drop .rop files


@pytest.mark.parametrize("name", ["README.md", "tools/x.py", "a.yaml.bak", "rop"])
def test_the_hook_leaves_other_files_alone(name: str) -> None:
    assert not re.search(_hook()["files"], name)
    assert not name.lower().endswith(WALK_SUFFIXES)
