"""Imports only point down: the layers of p2cfg, and no cycle between its modules.

Every module of ``p2cfg/`` is parsed with ``ast``; every ``import`` counts, also those
inside functions (the lazy ones), under ``if TYPE_CHECKING:`` and in ``try:``, and so do
``importlib.import_module("p2cfg.x")`` and ``__import__("p2cfg.x")``, and, in a module
that calls ``import_module``, every string that names a module of p2cfg (a lazy table).  A module
belongs to the layer of the longest prefix below that names it.  A module may import a
lower layer, or its own layer without a cycle; an upward import, or a cycle between
modules (of any layers), fails the test, named as ``file:line``.

``from p2cfg.pkg import name`` is an import of ``p2cfg.pkg.name`` when that is a module,
else of ``p2cfg.pkg`` (the package's ``__init__``): so ``from p2cfg import argcheck`` is an
import of ``p2cfg.argcheck``, and ``from p2cfg import __version__`` one of the root package.
"""

from __future__ import annotations

import ast
from collections.abc import Iterator
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "p2cfg"

#: the layers, lowest first: (name, module prefixes, why)
LAYERS: list[tuple[str, tuple[str, ...], str]] = [
    ("base", ("p2cfg.errors", "p2cfg.text", "p2cfg.memo", "p2cfg.resources", "p2cfg.argcheck",
              "p2cfg.version"),
     # the exception root, safe(), a memo decorator, where the shipped data is, and the
     # checks of API arguments (argcheck imports only errors: every layer may check an argument)
     "leaves that every layer uses"),
    ("protocol", ("p2cfg.protocol",),
     "the pure sans-I/O P2OS core (tests/protocol/test_purity.py keeps it pure)"),
    ("link and files", (
        "p2cfg.link", "p2cfg.commandtable", "p2cfg.replies", "p2cfg.sim",
        "p2cfg.fileio", "p2cfg.writeguard", "p2cfg.yamlio", "p2cfg.validation",
        "p2cfg.flash.fields", "p2cfg.flash.keys", "p2cfg.flash.rop", "p2cfg.identity"),
     # link: the client over a port; replies: the reply packets commands wait for; commandtable: every client command as data (the
     # console's and push's vocabulary, over the protocol; it holds a command to the FLASH
     # field's safe range from flash.fields); sim: the controller at the other end of a
     # link (link opens sim:// ports), which reads a FLASH image or a .rop as its FLASH
     # through the formats, never the domain.  fileio writes, writeguard judges a target
     # (the kinds it knows are injected by p2cfg.kinds), yamlio reads YAML, validation is
     # the engine (schemas, the fast path, messages, reports; no kind).  flash.fields,
     # flash.keys and flash.rop are formats: the CONFIG field table and the .rop key table
     # from the schema, and the pure .rop reader/writer (Python loads the flash package's
     # __init__ with them; its own imports are judged as the domain's).  identity: who a
     # robot on a link is, as the API says it (p2cfg.Identity: Robot.identity, and the
     # calibration report's, which calibrate.api builds below the API)
     "what talks to a robot, and what reads, checks and writes files"),
    ("document kinds", ("p2cfg.kinds",),
     # one module per kind and the registry (p2cfg/kinds/registry.py)
     "how each document kind is recognised, read, checked beyond its schema and written"),
    ("domain", (
        "p2cfg.params", "p2cfg.flash", "p2cfg.fleet", "p2cfg.calibrate", "p2cfg.editing", "p2cfg.layering",
        "p2cfg.addressing", "p2cfg.scalars", "p2cfg.reading", "p2cfg.doctor", "p2cfg.ros"),
     # editing: byte-preserving edits of parameter files and .rop files, layered as
     # params.model merges them (it imports params): a domain module; addressing: Section.Key
     # and List[index].field to data paths; scalars: values typed from the command line and
     # written as YAML (floats as params.model writes them); reading: values and files read
     # (.rop through flash), which imports neither editing nor layering; layering: parameter
     # sets as wholes, layered and compared.  doctor and ros are the coming packages
     "what p2cfg does with robots and their files"),
    ("api", ("p2cfg.api", "p2cfg"),
     # "p2cfg" is the root package only (exactly): its lazy names are the public API
     "the Python API (docs/api.md)"),
    ("cli", ("p2cfg.cli", "p2cfg.__main__"), "click lives here only"),
]


def _modules() -> dict[str, Path]:
    mods = {}
    for path in sorted(PACKAGE.rglob("*.py")):
        parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
        name = ".".join(parts[:-1] if parts[-1] == "__init__" else parts)
        mods[name] = path
    return mods


MODULES = _modules()


def layer_of(module: str) -> int:
    """The index in LAYERS of the longest prefix that names ``module`` ("p2cfg": exactly)."""
    best, length = -1, -1
    for i, (_name, prefixes, _why) in enumerate(LAYERS):
        for prefix in prefixes:
            hit = module == prefix or (prefix != "p2cfg" and module.startswith(prefix + "."))
            if hit and len(prefix) > length:
                best, length = i, len(prefix)
    return best


def _nearest(name: str) -> str | None:
    while name and name not in MODULES:
        name = name.rpartition(".")[0]
    return name or None


def _tree(module: str) -> ast.Module:
    path = MODULES[module]
    return ast.parse(path.read_text(encoding="utf-8"), str(path))


def imports_of(module: str) -> list[tuple[str, int]]:
    """(imported p2cfg module, line) for every import in ``module``."""
    tree = _tree(module)
    return _resolved(module, ast.walk(tree), tree)


def eager_imports_of(module: str) -> list[tuple[str, int]]:
    """(imported p2cfg module, line) for the imports that run when ``module`` is loaded: at
    its top level, in a top-level ``try:``, ``with`` or class body, or an ``if`` that is not
    ``if TYPE_CHECKING:`` -- not those inside a function."""
    tree = _tree(module)
    found: list[ast.AST] = []
    todo: list[ast.stmt] = list(tree.body)
    while todo:
        node = todo.pop()
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            continue
        if isinstance(node, ast.If) and "TYPE_CHECKING" in ast.unparse(node.test):
            todo.extend(node.orelse)
            continue
        found.extend(ast.walk(node) if isinstance(node, (ast.Import, ast.ImportFrom, ast.Expr,
                                                          ast.Assign, ast.AnnAssign)) else [node])
        for field in ("body", "orelse", "finalbody", "handlers"):
            todo.extend(getattr(node, field, []))
    return _resolved(module, iter(found), tree, by_name=False)


def _resolved(module: str, nodes: Iterator[ast.AST], tree: ast.Module,
              by_name: bool = True) -> list[tuple[str, int]]:
    """The p2cfg modules that ``nodes`` import; ``by_name``: with a lazy table's strings."""
    path = MODULES[module]
    package = module if path.name == "__init__.py" else module.rpartition(".")[0]
    out = []
    lazy_table = by_name and any(isinstance(n, ast.Call) and _called(n) == "import_module"
                                 for n in ast.walk(tree))
    for node in nodes:
        targets: list[str] = []
        if isinstance(node, ast.Call) and _called(node) in ("import_module", "__import__") and node.args:
            first = node.args[0]
            if isinstance(first, ast.Constant) and isinstance(first.value, str):
                targets = [first.value]
        elif lazy_table and isinstance(node, ast.Constant) and node.value in MODULES:
            # a lazy table (``{"name": "p2cfg.pkg.mod"}`` fed to ``import_module``)
            targets = [node.value]
        elif isinstance(node, ast.Import):
            targets = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                parts = package.split(".")[: len(package.split(".")) - (node.level - 1)]
                base = ".".join(parts + ([base] if base else []))
            targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in MODULES else base for a in node.names]
        for target in targets:
            if target == "p2cfg" or target.startswith("p2cfg."):
                found = _nearest(target)
                if found is not None and found != module:
                    out.append((found, node.lineno))
    return out


def _called(call: ast.Call) -> str | None:
    """The name a call calls: ``import_module`` for ``importlib.import_module(...)``."""
    func = call.func
    return func.id if isinstance(func, ast.Name) else func.attr if isinstance(func, ast.Attribute) else None


def _where(module: str, line: int) -> str:
    return f"{MODULES[module].relative_to(PACKAGE.parent)}:{line}"


def test_every_module_has_a_layer() -> None:
    assert [m for m in MODULES if layer_of(m) < 0] == []


def test_no_module_imports_a_higher_layer() -> None:
    upward = []
    for module in MODULES:
        mine = layer_of(module)
        for target, line in imports_of(module):
            theirs = layer_of(target)
            if theirs > mine:
                upward.append(f"{_where(module, line)}: {module} ({LAYERS[mine][0]}) imports "
                              f"{target} ({LAYERS[theirs][0]})")
    assert upward == []


def test_loading_a_module_loads_nothing_above_it() -> None:
    """Python runs a package's ``__init__`` before any module in it: what a package imports
    when it is loaded lies no higher than the lowest module under it (``p2cfg.flash.fields``
    is a format, in "link and files"; loading it must not load the domain's ``flash.push``)."""
    upward = []
    for package, path in MODULES.items():
        if path.name != "__init__.py":
            continue
        under = [m for m in MODULES if m.startswith(package + ".")]
        low = min([layer_of(m) for m in under] + [layer_of(package)])
        for target, line in eager_imports_of(package):
            if layer_of(target) > low:
                lowest = min(under, key=layer_of)
                upward.append(f"{_where(package, line)}: {package} loads {target} "
                              f"({LAYERS[layer_of(target)][0]}) whenever {lowest} "
                              f"({LAYERS[low][0]}) is imported")
    assert sorted(set(upward)) == []


def _cycles() -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan, iterative)."""
    graph = {m: sorted({t for t, _ in imports_of(m)}) for m in MODULES}
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on: set[str] = set()
    found: list[list[str]] = []
    for root in graph:
        if root in index:
            continue
        work = [(root, 0)]
        while work:
            node, i = work.pop()
            if i == 0:
                index[node] = low[node] = len(index)
                stack.append(node)
                on.add(node)
            if i < len(graph[node]):
                work.append((node, i + 1))
                nxt = graph[node][i]
                if nxt not in index:
                    work.append((nxt, 0))
                elif nxt in on:
                    low[node] = min(low[node], index[nxt])
                continue
            if low[node] == index[node]:
                comp = []
                while True:
                    top = stack.pop()
                    on.discard(top)
                    comp.append(top)
                    if top == node:
                        break
                if len(comp) > 1:
                    found.append(sorted(comp))
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
    return found


def test_no_import_cycle_between_modules() -> None:
    described = []
    for comp in _cycles():
        members = set(comp)
        edges = sorted({f"{_where(m, line)}: {m} imports {t}" for m in comp
                        for t, line in imports_of(m) if t in members})
        described.append(" ; ".join(edges))
    assert described == []


@pytest.mark.parametrize(("module", "source", "target"), [
    ("p2cfg.kinds.check", "from p2cfg.cli import cli\n", "p2cfg.cli"),
    ("p2cfg.validation.runner", "def f():\n    from p2cfg.kinds import check_doc\n", "p2cfg.kinds"),
    ("p2cfg.fileio", "from p2cfg import kinds\n", "p2cfg.kinds"),
    ("p2cfg.protocol.framing", "import p2cfg.link\n", "p2cfg.link"),
])
def test_the_check_sees_an_upward_import_also_a_lazy_one(module: str, source: str, target: str,
                                                         monkeypatch: pytest.MonkeyPatch,
                                                         tmp_path: Path) -> None:
    """The test is not blind: a planted upward import (at the top, or inside a function) is
    found, and named with its file and line."""
    planted = tmp_path / MODULES[module].name
    planted.write_text(MODULES[module].read_text(encoding="utf-8") + "\n" + source, encoding="utf-8")
    monkeypatch.setitem(MODULES, module, planted)
    assert target in {t for t, _ in imports_of(module)}
    assert layer_of(target) > layer_of(module)


@pytest.mark.parametrize(("module", "source", "target"), [
    ("p2cfg.fleet.audit", "import importlib\n_CLI = importlib.import_module('p2cfg.cli')\n", "p2cfg.cli"),
    ("p2cfg.fleet.audit", "_CLI = __import__('p2cfg.cli')\n", "p2cfg.cli"),
    ("p2cfg.validation.runner",
     "import importlib\n_T = {'x': 'p2cfg.kinds.check'}\n\n\ndef f(n):\n"
     "    return importlib.import_module(_T[n])\n", "p2cfg.kinds.check"),
])
def test_the_check_sees_an_import_by_name(module: str, source: str, target: str,
                                          monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """An import spelled as a string (``import_module``, ``__import__``, a lazy table) counts."""
    planted = tmp_path / MODULES[module].name
    planted.write_text(MODULES[module].read_text(encoding="utf-8") + "\n" + source, encoding="utf-8")
    monkeypatch.setitem(MODULES, module, planted)
    assert target in {t for t, _ in imports_of(module)}
    assert layer_of(target) > layer_of(module)


def test_the_check_sees_a_package_that_loads_a_higher_layer(monkeypatch: pytest.MonkeyPatch,
                                                            tmp_path: Path) -> None:
    """``p2cfg/flash/__init__.py`` importing ``.push`` at its top level is seen (flash.fields
    lies lower); the same import inside a function or under TYPE_CHECKING is not eager."""
    module = "p2cfg.flash"
    planted = tmp_path / "__init__.py"
    text = MODULES[module].read_text(encoding="utf-8")
    planted.write_text(text + "\nfrom .push import Plan as _P\n", encoding="utf-8")
    monkeypatch.setitem(MODULES, module, planted)
    assert ("p2cfg.flash.push", text.count("\n") + 2) in eager_imports_of(module)
    planted.write_text(text + "\n\ndef _f():\n    from .push import Plan\n", encoding="utf-8")
    assert "p2cfg.flash.push" not in {t for t, _ in eager_imports_of(module)}


def test_the_check_sees_a_cycle(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    """A planted lazy import that closes a loop (writeguard -> fileio -> writeguard) is a cycle."""
    module = "p2cfg.writeguard"
    planted = tmp_path / "writeguard.py"
    planted.write_text(MODULES[module].read_text(encoding="utf-8")
                       + "\n\ndef _late():\n    from p2cfg.fileio import locked\n", encoding="utf-8")
    monkeypatch.setitem(MODULES, module, planted)
    assert ["p2cfg.fileio", "p2cfg.writeguard"] in _cycles()


def test_the_coming_packages_have_their_layer() -> None:
    """doctor and ros (being written) land in the domain layer, above the kinds."""
    domain = [name for name, _, _ in LAYERS].index("domain")
    assert layer_of("p2cfg.doctor") == layer_of("p2cfg.ros.bridge") == domain
    assert layer_of("p2cfg.kinds.fleet") < domain < layer_of("p2cfg.api") < layer_of("p2cfg.cli.validate")
