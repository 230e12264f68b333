"""The registry of document kinds, and the layers below it that know no kind."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from p2cfg import writeguard
from p2cfg.kinds import KINDS, REGISTRY
from p2cfg.kinds.base import Kind, Registry

PACKAGE = Path(__file__).resolve().parents[2] / "p2cfg"
#: the engine and the files layer: they must not name a kind (the registry tells them)
KIND_FREE = [*sorted((PACKAGE / "validation").glob("*.py")), PACKAGE / "writeguard.py",
             PACKAGE / "fileio.py"]


@pytest.mark.parametrize("path", KIND_FREE, ids=lambda p: p.name)
def test_the_engine_and_the_write_guard_name_no_kind(path: Path) -> None:
    said = {k.name for k in KINDS} | {s for k in KINDS for s in k.suffixes}
    found = [f"{path.name}:{node.lineno}: {node.value!r}" for node in ast.walk(ast.parse(path.read_text()))
             if isinstance(node, ast.Constant) and isinstance(node.value, str) and node.value in said]
    assert found == []


def test_every_yaml_kind_has_its_schema_and_every_schema_its_kind() -> None:
    from p2cfg.validation.schema import known_kinds

    assert set(known_kinds()) == {k.name for k in KINDS if k.yaml}


@pytest.mark.parametrize(("name", "kind"), [
    ("Rover.flash.yaml", "flash-image"), ("ROVER.FLASH.YML", "flash-image"), ("Rover.rop", "rop"),
    ("robot.svg", "svg"), ("Rover.p", "aria-p"), ("Rover.yaml", "yaml"), ("ci.yml", "yaml"),
    ("README", None), ("x.yaml.bak", None), ("flash.yaml", "yaml"),
])
def test_the_name_says_the_kind(name: str, kind: str | None) -> None:
    assert REGISTRY.name_kind(name) == kind
    assert writeguard.name_kind(name) == kind


@pytest.mark.parametrize(("raw", "name", "kind", "identity"), [
    (b"", "x.rop", "empty", {}),
    (b"kind: robot-name\nname: Rover\n", "Rover.yaml", "robot-name", {}),
    (b"kind: flash-image\nflash: {Name: Rover, SubType: p3dx-sh, SerialNumber: 7}\n", "a.yaml",
     "flash-image", {"name": "Rover", "subclass": "p3dx-sh", "serial": "7"}),
    (b"kind: flash-image\nflash: [\n", "a.yaml", "other", {}),  # says no kind it can be read for
    (b"kind: flash-image\nflash: {}\nflash: {}\n", "a.yaml", "unreadable", {}),
    (b"name: Rover\n", "a.flash.yaml", "unreadable", {}),
    (b"kind: workflow\n", "ci.yml", "workflow", {}),
    (b"kind: fleet\nrobots: []\n", "x.rop", "fleet", {}),  # a YAML kind under a .rop name
    (b"<svg xmlns='http://www.w3.org/2000/svg'/>", "a.svg", "svg", {}),
    (b"# <svg> in a comment\n", "a.svg", "other", {}),
    (b'<?xml version="1.0"?>\n<svg width="1">\n<!-- drawn by p2cfg params plot -->', "a.png", "svg", {}),
    (b'<svg width="1"><!-- drawn by p2cfg params plot -->', "a", "svg", {}),
    (b"<svg xmlns='http://www.w3.org/2000/svg'/>", "a.png", "other", {}),
    (b'<svg><title/><!-- drawn by p2cfg params plot -->', "a.png", "other", {}),
    (b"anything", "Rover.p", "aria-p", {}),
    (b"just: text\n", "notes.yaml", "other", {}),
])
def test_what_is_there_is_the_registry_s_verdict(raw: bytes, name: str, kind: str,
                                                 identity: dict[str, str]) -> None:
    found, ident, why = writeguard.kind_of(name, raw)
    assert (found, ident) == (kind, identity)
    assert bool(why) == (kind == "unreadable")


def test_a_rop_that_does_not_read_is_unreadable_with_its_first_error() -> None:
    found, _, why = writeguard.kind_of("Rover.rop", b"NoSuchKey 3\n")
    assert found == "unreadable" and "NoSuchKey" in why


def test_the_write_guard_without_kinds_says_so(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(writeguard, "_TABLE", None)
    with pytest.raises(RuntimeError, match="import p2cfg.kinds"):
        writeguard.kind_of("a.yaml", b"kind: fleet\n")


def test_one_name_one_kind() -> None:
    assert len({k.name for k in KINDS}) == len(KINDS)
    with pytest.raises(ValueError, match="two document kinds"):
        Registry([*KINDS, Kind("fleet", "another fleet")])


def test_validate_walks_yaml_and_the_kinds_that_read_themselves() -> None:
    from p2cfg.kinds import WALK_SUFFIXES

    assert WALK_SUFFIXES == (".yaml", ".yml", ".rop")


def _writers() -> list[str]:
    """Domain modules that write through p2cfg.fileio or ask p2cfg.writeguard (the api and
    the CLI write through the domain, or name a kind from p2cfg.kinds where they ask)."""
    import sys

    sys.path.insert(0, str(PACKAGE.parent / "tests"))
    try:
        import test_layers as layers
    finally:
        sys.path.pop(0)
    domain = [name for name, _, _ in layers.LAYERS].index("domain")
    # only modules whose text names either are parsed (this runs at collection, in every worker)
    named = [m for m in layers.MODULES if layers.layer_of(m) == domain
             and re.search(r"\bfileio\b|\bwriteguard\b", layers.MODULES[m].read_text(encoding="utf-8"))]
    return sorted(m for m in named
                  if any(t in ("p2cfg.fileio", "p2cfg.writeguard") for t, _ in layers.imports_of(m)))


@pytest.mark.parametrize("module", _writers())
def test_every_writer_gives_the_write_guard_its_kinds(module: str) -> None:
    """Importing any module that writes (and nothing else, in a fresh interpreter) installs
    the kinds: the domain's packages and modules import p2cfg.kinds (review: an ``aria import``
    in a process that had not imported the kinds stopped with "the write guard has no
    document kinds")."""
    import subprocess
    import sys

    code = f"import {module}, p2cfg.writeguard as w; assert w._TABLE is not None, {module!r}"
    subprocess.run([sys.executable, "-c", code], check=True, timeout=60, cwd=PACKAGE.parent)
