"""Lists in the docs that the code defines are checked against it (as docs/cli.md is)."""

from __future__ import annotations

import re
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.sim.faults import FAULTS

ROOT = Path(__file__).resolve().parents[2]


def test_readme_fault_table_lists_every_simulator_fault() -> None:
    readme = (ROOT / "README.md").read_text()
    table = readme[readme.index("| fault | effect |"):]
    table = table[: table.index("\n\n")]
    named = set(re.findall(r"^\| `([a-z]+)", table, re.M)) | set(re.findall(r"/ `([a-z]+):", table))
    assert named == set(FAULTS)


def test_sim_help_lists_every_simulator_fault() -> None:
    text = CliRunner().invoke(cli, ["sim", "--help"]).stdout
    block = text[text.index("Faults"): text.index("\n\n", text.index("Faults"))]
    named = set(re.findall(r"\b([a-z]+)(?::|\s|$)", block.split("\n", 1)[1]))
    assert set(FAULTS) <= named
