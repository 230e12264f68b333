"""The modules of p2cfg.params build on each other in one direction: no import cycle."""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
PARAMS = REPO / "p2cfg" / "params"


def _imports(path: Path) -> set[str]:
    """Every p2cfg.params module a file imports, at module level or inside functions."""
    out: set[str] = set()
    for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            names = [node.module] + [f"{node.module}.{a.name}" for a in node.names]
        elif isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        else:
            continue
        out.update(n for n in names if n.startswith("p2cfg.params."))
    return out


def _graph() -> dict[str, set[str]]:
    mods = {f"p2cfg.params.{f.stem}": f for f in PARAMS.glob("*.py") if f.stem != "__init__"}
    return {m: {d for d in _imports(f) if d in mods and d != m} for m, f in mods.items()}


def _cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle in ``graph``, or None."""
    state: dict[str, int] = {}  # 1 on the stack, 2 done
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        stack.append(m)
        for d in sorted(graph[m]):
            if state.get(d) == 1:
                return stack[stack.index(d) :] + [d]
            if d not in state:
                found = visit(d)
                if found:
                    return found
        stack.pop()
        state[m] = 2
        return None

    for m in sorted(graph):
        if m not in state:
            found = visit(m)
            if found:
                return found
    return None


def test_no_import_cycle_in_params():
    graph = _graph()
    assert {"p2cfg.params.aria", "p2cfg.params.lookup", "p2cfg.params.subtypes"} <= set(graph)
    assert _cycle(graph) is None, " -> ".join(_cycle(graph) or [])
    assert "p2cfg.params.lookup" not in graph["p2cfg.params.aria"]
    assert graph["p2cfg.params.subtypes"] <= {
        "p2cfg.params.model",
        "p2cfg.params.io",
        "p2cfg.params.names",
    }


def test_cycle_finder_finds_a_cycle():
    assert _cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _cycle({"a": {"b"}, "b": set()}) is None


@pytest.mark.parametrize("module", ["p2cfg.params.aria", "p2cfg.params.lookup", "p2cfg.params.subtypes"])
def test_each_module_imports_alone(module):
    code = (
        f"import sys, {module} as m\n"
        "from p2cfg.params.aria import read_p\n"
        "r = read_p(b'Section General settings\\nRobotRadius 300\\n', path='Rover.p')\n"
        "assert r.data['General settings'] == {'RobotRadius': 300.0}, r.data\n"
        "print(sorted(n for n in sys.modules if n.startswith('p2cfg.params.')))\n"
    )
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    if module != "p2cfg.params.lookup":
        assert "p2cfg.params.lookup" not in r.stdout
