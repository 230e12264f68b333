"""Positions of problems in shapes other than the shipped files: a key missing inside a
section or a list entry, a value not in column 1.  Each position is worked out by hand
from the text (1-based line and column)."""

from __future__ import annotations

from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.yamlio import load_yaml

TEXT = "kind: fleet\nrobots:\n  - name: A\n    port: \"sim://p3dx-sh\"\n  - name: B\n"


def test_a_missing_key_falls_back_to_its_nearest_ancestor() -> None:
    doc = load_yaml("x: 0\nsection:\n    present: 1\n")
    assert doc.position(("section", "present")) == (3, 14)
    assert doc.position(("section", "present"), key=True) == (3, 5)
    # 'absent' is not there: the section's own mapping, line 3 column 5 (not 1:1)
    assert doc.position(("section", "absent"), key=True) == (3, 5)
    assert doc.position(("section", "absent")) == (3, 5)
    assert doc.position(("nowhere", "deeper")) == (1, 1)


def test_a_key_missing_in_a_list_entry_is_reported_at_the_entry(tmp_path: Path) -> None:
    f = tmp_path / "fleet.yaml"
    f.write_text(TEXT)
    r = CliRunner().invoke(cli, ["validate", str(f)])
    assert r.exit_code == 1
    assert r.output.splitlines()[0] == f"{f}:5:5: robots[1]: missing required key port"


def test_a_problem_in_a_nested_value_has_its_own_line_and_column(tmp_path: Path) -> None:
    f = tmp_path / "fleet.yaml"
    f.write_text("kind: fleet\nrobots:\n  - name: A\n    port: 17\n")
    r = CliRunner().invoke(cli, ["validate", str(f)])
    assert r.exit_code == 1
    assert r.output.splitlines()[0].startswith(f"{f}:4:11: robots[0].port: ")
