"""The doctor package points down: it never imports the CLI or the API (they import it)."""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[2] / "p2cfg" / "doctor"


def imported(path: Path) -> set[str]:
    names: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.Import):
            names |= {a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom) and node.module:
            names.add(node.module)
    return names


def test_doctor_imports_neither_cli_nor_api() -> None:
    files = sorted(PACKAGE.glob("*.py"))
    assert len(files) >= 6
    bad = {f.name: sorted(n for n in imported(f) if n.startswith(("p2cfg.cli", "p2cfg.api",
                                                                  "p2cfg.validation")))
           for f in files}
    assert {k: v for k, v in bad.items() if v} == {}


def test_the_checks_are_pure() -> None:
    """checks.py and model.py read no clock, file or port: only the model and the standard types."""
    for name in ("checks.py", "model.py"):
        mods = imported(PACKAGE / name)
        assert mods <= {"__future__", "collections.abc", "typing", "dataclasses",
                        "p2cfg.doctor.model"}, (name, mods)
