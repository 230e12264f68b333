"""Problems of the hostile review of e9d1daf (the previous review's residue, and #38/#44/#51)
that belong to the command-line surface: help examples, usage exit codes, messages."""

from __future__ import annotations

import re
import shlex
import shutil
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

ROOT = Path(__file__).resolve().parents[2]


def run(*args: str, stdin: str | None = None) -> object:
    return CliRunner().invoke(cli, list(args), input=stdin)


def _examples(*command: str) -> list[str]:
    """The command lines under 'Examples:' in ``p2cfg COMMAND --help`` (comments cut off)."""
    text = CliRunner().invoke(cli, [*command, "--help"]).stdout
    block = text[text.index("Examples:"):].split("\n\n")[0]
    lines = [line.strip() for line in block.splitlines()[1:]]
    return [re.sub(r"\s+#.*$", "", line) for line in lines if line.startswith("p2cfg ")]


@pytest.fixture
def scratch(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A scratch directory as a user has it: a copy of the shipped params/, an empty my/, a
    vendor rover.rop."""
    shutil.copytree(ROOT / "params", tmp_path / "params")
    (tmp_path / "my").mkdir()
    shutil.copy(ROOT / "tests/data/rop/p3at-tuned.rop", tmp_path / "rover.rop")
    monkeypatch.chdir(tmp_path)
    return tmp_path


def test_review_old15_params_set_help_examples_run_as_written(scratch: Path) -> None:
    """Old #15: every example of `params set --help` (so of docs/cli.md) runs, in order, rc 0."""
    examples = _examples("params", "set")
    assert len(examples) >= 4
    for line in examples:
        r = run(*shlex.split(line)[1:])
        assert r.exit_code == 0, (line, r.stderr)


@pytest.mark.parametrize("command", [("params", "get"), ("params", "show"), ("params", "diff")])
def test_review_old15_other_params_help_examples_run_as_written(scratch: Path, command: tuple[str, ...]) -> None:
    """Old #15, the same class: the file examples of the other `params` commands run too."""
    run("params", "set", "my/Rover.yaml", "RobotRadius=260")
    (scratch / "old").mkdir()
    (scratch / "new").mkdir()
    shutil.copy(scratch / "my/Rover.yaml", scratch / "old/Rover.yaml")
    shutil.copy(scratch / "my/Rover.yaml", scratch / "new/Rover.yaml")
    shutil.copy(scratch / "rover.rop", scratch / "tuned.rop")
    shutil.copy(ROOT / "tests/data/rop/p3at-factory.rop", scratch / "factory.rop")
    for line in _examples(*command):
        if "--port" in line:
            continue
        r = run(*shlex.split(line)[1:])
        assert r.exit_code == 0, (line, r.stderr)


@pytest.mark.parametrize("argv", [
    ["params", "set", "my/Rover.yaml", "RobotRadius"],
    ["params", "show"],
    ["params", "show", "params/p3dx-sh.yaml", "params/p3at-sh.yaml"],
    ["validate", "-"],
])
def test_review_old27_argument_mistakes_are_usage_errors(scratch: Path, argv: list[str]) -> None:
    """Old #27: a KEY without =VALUE, no FILE, and `validate -` are usage errors (exit 2)."""
    r = run(*argv, stdin="kind: robot-name\n")
    assert r.exit_code == 2, r.stderr
    assert r.stderr.startswith("p2cfg: error: ")
    assert "Traceback" not in r.stderr


def test_review_old27_validate_stdin_says_what_it_reads(scratch: Path) -> None:
    """Old #27: `validate -` said '-:1:1: no such file or directory'."""
    r = run("validate", "-", stdin="kind: robot-name\n")
    assert r.stderr == ("p2cfg: error: '-': validate checks files and directories, not standard input\n"
                        "  hint: save the input to a file first (... > robot.yaml); a file named '-' is ./-\n")


def test_review_old27_params_show_without_file_json_exit_is_2(scratch: Path) -> None:
    r = run("params", "show", "-o", "json")
    assert r.exit_code == 2
    assert '"exit": 2' in r.stdout and '"code": "argument-error"' in r.stdout


def test_review_old27_params_get_missing_index_gives_no_editing_hint(scratch: Path) -> None:
    """Old #27: `params get SonarUnit[99].x` told the user how to edit the file."""
    r = run("params", "get", "params/p3dx-sh.yaml", "SonarUnit[99].x")
    assert r.exit_code == 1
    assert r.stderr == ("p2cfg: error: Sonar parameters.SonarUnit has no entry with index 99 (indexes: "
                        + ", ".join(str(i) for i in range(16)) + ")\n")
    run("params", "set", "my/Rover.yaml", "RobotRadius=260")
    r = run("params", "get", "my/Rover.yaml", "SonarUnit[3].x")
    assert "edit" not in r.stderr and "to change" not in r.stderr
    assert r.stderr.startswith("p2cfg: error: Sonar parameters.SonarUnit has no entries in this file")


def test_review_44_flash_images_doc_says_name_refuses_without_a_params_dir(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """#44: docs/flash-images.md said `name` uses the shipped params directory; it refuses."""
    monkeypatch.delenv("P2CFG_PARAMS", raising=False)
    rop = tmp_path / "x.rop"
    shutil.copy(ROOT / "tests/data/rop/p3at-tuned.rop", rop)
    r = run("name", "New1", "--image", str(rop))
    assert r.exit_code == 1 and "the shipped one belongs to p2cfg and is not written to" in r.stderr
    doc = " ".join((ROOT / "docs/flash-images.md").read_text().split())
    assert "else the shipped params directory" not in doc
    assert ("DIR is `--params-dir`, else `$P2CFG_PARAMS`; with neither, `name` refuses (exit 1): the "
            "shipped params directory belongs to p2cfg and is never written to.") in doc
