"""`aria import|export` problems of the hostile review of e9d1daf (the previous review's #24)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

ROOT = Path(__file__).resolve().parents[2]


def run(*args: str) -> object:
    return CliRunner().invoke(cli, list(args))


@pytest.mark.parametrize("text", ["", "; only a comment\n\n"])
def test_review_old24_an_empty_p_file_is_refused_not_imported(tmp_path: Path, text: str) -> None:
    (tmp_path / "Rover.p").write_text(text)
    r = run("aria", "import", str(tmp_path / "Rover.p"), "--to", str(tmp_path))
    assert r.exit_code == 1
    assert r.stderr == (f"p2cfg: error: {tmp_path}/Rover.p: holds no parameters (it is empty, or only "
                        "comments); nothing imported\n  hint: ARIA reads nothing from it: check it is "
                        "the file you meant (a copy cut short?)\n")
    assert not (tmp_path / "Rover.yaml").exists()


def test_review_old24_a_missing_target_directory_is_created_and_said(tmp_path: Path) -> None:
    """Issue 22 / old #24: `--to NEWDIR` (as the README's examples use) is created, once, and said."""
    for name in ("Rover.p", "Scout.p"):
        (tmp_path / name).write_text("Section General settings\nRobotRadius 250\n")
    sources = sorted(str(p) for p in tmp_path.glob("*.p"))
    out = tmp_path / "my-params"
    r = run("aria", "import", *sources, "--to", str(out))
    assert r.exit_code == 0, r.stderr
    assert r.stdout.splitlines()[0] == f"created directory {out}"
    assert sorted(p.name for p in out.iterdir()) == sorted(Path(s).stem + ".yaml" for s in sources)
    again = run("aria", "import", *sources, "--to", str(out))
    assert "created directory" not in again.stdout
    back = tmp_path / "back" / "params"
    r = run("aria", "export", str(out), "--to", str(back), "-o", "json")
    assert r.exit_code == 0 and json.loads(r.stdout)["created"] is True
    assert len(list(back.iterdir())) == len(sources)


def test_review_old24_a_target_that_is_a_file_is_one_error(tmp_path: Path) -> None:
    """Old #24: 'no such directory' was printed once per input file."""
    (tmp_path / "a.p").write_text("Section General settings\nRobotRadius 250\n")
    (tmp_path / "b.p").write_text("Section General settings\nRobotRadius 250\n")
    (tmp_path / "target").write_text("")
    r = run("aria", "import", str(tmp_path / "a.p"), str(tmp_path / "b.p"), "--to", str(tmp_path / "target"))
    assert r.exit_code == 1
    assert r.stderr == f"p2cfg: error: {tmp_path}/target: not a directory\n"
