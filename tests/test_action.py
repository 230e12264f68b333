"""The GitHub Action (action.yml): its shape, and its validate step run as a runner runs it."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
CASES = ROOT / "tests" / "validation" / "cases"


def action() -> dict[str, Any]:
    data = yaml.safe_load((ROOT / "action.yml").read_text(encoding="utf-8"))
    assert isinstance(data, dict)
    return data


def test_action_is_a_composite_with_a_paths_input() -> None:
    data = action()
    assert data["runs"]["using"] == "composite"
    assert set(data["inputs"]) == {"paths", "python-version"}
    assert data["inputs"]["paths"]["default"] == "params/"
    steps = data["runs"]["steps"]
    assert all(s.get("shell") == "bash" for s in steps if "run" in s)
    # inputs reach the scripts through the environment, never pasted into them
    assert not any("${{" in s["run"] for s in steps if "run" in s)
    assert '"$P2CFG_BIN/p2cfg" validate --format github -- "${paths[@]}"' in steps[-1]["run"]


def run_validate_step(tmp_path: Path, paths: str) -> subprocess.CompletedProcess[str]:
    """The action's last step, with ``p2cfg`` in P2CFG_BIN being this checkout's."""
    if shutil.which("bash") is None:
        pytest.skip("no bash")
    bindir = tmp_path / "bin"
    bindir.mkdir()
    shim = bindir / "p2cfg"
    shim.write_text(f'#!/bin/sh\nexec "{sys.executable}" -m p2cfg "$@"\n')
    shim.chmod(0o755)
    env = dict(os.environ, P2CFG_PATHS=paths, P2CFG_BIN=str(bindir), PYTHONPATH=str(ROOT))
    env.pop("P2CFG_PARAMS", None)
    script = action()["runs"]["steps"][-1]["run"]
    return subprocess.run(["bash", "-e", "-c", script], cwd=tmp_path, env=env, text=True,
                          capture_output=True, timeout=60, check=False)


def test_validate_step_annotates_and_fails(tmp_path: Path) -> None:
    bad = CASES / "invalid" / "wrong-type.yaml"
    good = CASES / "valid"
    result = run_validate_step(tmp_path, f"  {good}\n {bad} ")
    assert result.returncode == 1, result.stderr
    expected = subprocess.run([sys.executable, "-m", "p2cfg", "validate", "--format", "github",
                               str(good), str(bad)], capture_output=True, text=True, cwd=ROOT,
                              timeout=60, check=False)
    assert result.stdout == expected.stdout
    assert result.stdout.startswith(f"::error file={bad},line=")


def test_validate_step_passes_valid_files(tmp_path: Path) -> None:
    result = run_validate_step(tmp_path, str(CASES / "valid"))
    # issue 22: the summary line, which GitHub shows in the job's log, also on success
    assert (result.returncode, result.stdout) == (0, "ok: 3 files valid\n")


def test_validate_step_never_evaluates_the_input(tmp_path: Path) -> None:
    result = run_validate_step(tmp_path, "$(touch pwned) `touch pwned2`")
    assert not (tmp_path / "pwned").exists() and not (tmp_path / "pwned2").exists()
    assert result.returncode == 1
    assert "$(touch" in result.stdout


def test_validate_step_refuses_empty_paths(tmp_path: Path) -> None:
    result = run_validate_step(tmp_path, " \n ")
    assert result.returncode == 2
    assert result.stdout == "::error::p2cfg validate: the 'paths' input is empty\n"


def _p2cfg_lines(text: str) -> list[list[str]]:
    """The ``p2cfg ...`` commands of a page's ``run:`` steps, as argument lists."""
    import re
    import shlex

    out = []
    for line in re.findall(r"run: (.*)", text):
        for part in re.split(r"&&|\|\|", line):
            words = shlex.split(part.split(">")[0])
            if words and words[0].endswith("/p2cfg"):
                out.append(words[1:])
    return out


def test_the_ci_page_uses_commands_and_options_that_exist() -> None:
    import click

    from p2cfg.cli import cli

    commands = _p2cfg_lines((ROOT / "docs" / "ci.md").read_text(encoding="utf-8"))
    commands += _p2cfg_lines((ROOT / "README.md").read_text(encoding="utf-8"))
    assert ["fleet", "audit", "fleet.yaml", "--format", "github"] in commands
    assert any(c[:2] == ["validate", "--format"] for c in commands)
    ctx = click.Context(cli)
    for args in commands:
        command: click.Command = cli
        rest = list(args)
        while isinstance(command, click.Group) and rest:
            sub = command.get_command(ctx, rest[0])
            if sub is None:
                break
            command = sub
            rest.pop(0)
        assert not isinstance(command, click.Group), args
        known = {o for p in command.get_params(ctx) for o in p.opts}
        for word in rest:
            if word.startswith("-") and word != "--":
                assert word in known, (args, word)
