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
    """Module to the modules it imports; a subpackage (``aria/``) is one module, its files' imports together."""
    mods = {f"p2cfg.params.{f.stem}": [f] for f in PARAMS.glob("*.py") if f.stem != "__init__"}
    mods |= {f"p2cfg.params.{d.name}": sorted(d.glob("*.py")) for d in PARAMS.iterdir()
             if (d / "__init__.py").is_file()}

    def node(name: str) -> str:
        return ".".join(name.split(".")[:3])

    return {m: {node(d) for f in files for d in _imports(f) if node(d) in mods and node(d) != m}
            for m, files in mods.items()}


def _cycles(graph: dict[str, set[str]]) -> list[set[str]]:
    """The import cycles of ``graph``: its strongly connected parts of more than one module."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    found: list[set[str]] = []

    def visit(m: str) -> None:
        index[m] = low[m] = len(index)
        stack.append(m)
        for d in sorted(graph[m]):
            if d not in index:
                visit(d)
                low[m] = min(low[m], low[d])
            elif d in stack:
                low[m] = min(low[m], index[d])
        if low[m] == index[m]:
            part = set()
            while True:
                top = stack.pop()
                part.add(top)
                if top == m:
                    break
            if len(part) > 1:
                found.append(part)

    for m in sorted(graph):
        if m not in index:
            visit(m)
    return found


#: the reader/writer, the lookup and what they share
CORE = {"p2cfg.params.aria", "p2cfg.params.lookup", "p2cfg.params.subtypes",
        "p2cfg.params.model", "p2cfg.params.io", "p2cfg.params.names"}


def test_no_import_cycle_through_the_reader_or_the_lookup():
    graph = _graph()
    assert CORE <= set(graph)
    assert [c for c in _cycles(graph) if c & CORE] == []
    assert "p2cfg.params.lookup" not in graph["p2cfg.params.aria"]
    assert graph["p2cfg.params.subtypes"] <= {
        "p2cfg.params.model",
        "p2cfg.params.io",
        "p2cfg.params.names",
    }


def test_cycle_finder_finds_cycles():
    assert _cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [{"a", "b", "c"}]
    assert _cycles({"a": {"b"}, "b": set()}) == []
    # the cycle this module exists for: aria and lookup importing each other
    graph = _graph()
    graph["p2cfg.params.aria"] = graph["p2cfg.params.aria"] | {"p2cfg.params.lookup"}
    assert any({"p2cfg.params.aria", "p2cfg.params.lookup"} <= c for c in _cycles(graph))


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
