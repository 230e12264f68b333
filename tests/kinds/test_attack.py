"""Hostile review of issue 25's restructuring: what following the documents literally breaks.

* docs/development.md "Adding a document kind": the kind module it shows, saved as
  ``p2cfg/kinds/checklist.py`` as the section says, must pass ``tests/test_lint.py``'s
  mypy (it did not: ``enumerate`` of ``Any | list | None``).
* tools/same_outputs.py: two runs of an unchanged tree must leave ``diff -r`` empty, as
  its docstring says (the raw work directory it left behind held unmasked timestamps).
"""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(Path(__file__).resolve().parent))

from test_adding_a_kind import _blocks  # noqa: E402


def test_the_documented_kind_module_is_type_clean(tmp_path: Path) -> None:
    """Saved where the section says, with the project's mypy settings, mypy exits 0."""
    pkg = tmp_path / "p2cfg"
    shutil.copytree(ROOT / "p2cfg", pkg, ignore=shutil.ignore_patterns("__pycache__"))
    (pkg / "kinds" / "checklist.py").write_text(_blocks("python")[0], encoding="utf-8")
    shutil.copy(ROOT / "pyproject.toml", tmp_path / "pyproject.toml")
    run = subprocess.run([sys.executable, "-m", "mypy", "--cache-dir", str(tmp_path / ".mypy"),
                          "p2cfg/kinds/checklist.py"], cwd=tmp_path, capture_output=True, text=True,
                         timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr


def test_same_outputs_leaves_no_unmasked_work_directory(tmp_path: Path) -> None:
    """What the cases wrote is recorded, masked, in the case files; the raw work
    directory (timestamps inside the files) is not left for ``diff -r`` to trip on."""
    out = tmp_path / "out"
    run = subprocess.run([sys.executable, str(ROOT / "tools" / "same_outputs.py"), str(out),
                          "--only", "params"], capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr
    assert sorted(p.name for p in out.iterdir() if p.is_dir()) == []
    assert any(out.glob("*.txt"))


def test_every_name_of_the_flash_package_is_its_modules_own() -> None:
    """``p2cfg.flash`` loads its domain modules on first use (tests/test_layers.py): with every
    submodule loaded, each name it exports is still the object its module defines (a name
    that is also a submodule's, as ``rename`` was, would turn into the module)."""
    import importlib
    import pkgutil

    import p2cfg.flash as flash

    for info in pkgutil.iter_modules(flash.__path__):
        importlib.import_module(f"p2cfg.flash.{info.name}")
    for name in flash.__all__:
        module = flash._LAZY.get(name, "fields")
        assert getattr(flash, name) is getattr(importlib.import_module(f"p2cfg.flash.{module}"), name), name


def test_adding_a_kind_needs_no_edit_of_the_section() -> None:
    """"Adding a document kind" says a kind is its module and its registry line: a real kind
    added to the registry (here ``foo``) leaves the section's own test passing, so the
    section need not be edited; a shown line the registry does not have is still caught."""
    from test_adding_a_kind import shown_fits

    shown = _blocks("python")[1]
    real = (ROOT / "p2cfg" / "kinds" / "registry.py").read_text(encoding="utf-8")
    grown = real.replace("from p2cfg.kinds import aria_p,", "from p2cfg.kinds import aria_p, foo,")
    grown = grown.replace("    ros.NAV2_KIND,\n)", "    ros.NAV2_KIND,\n    foo.KIND,\n)")
    assert grown != real and shown_fits(shown, grown)
    assert not shown_fits(shown.replace("    svg.KIND,\n", "    svg.KIND,\n    bar.KIND,\n"), real)
    assert not shown_fits(shown.replace("aria_p, checklist,", "aria_p, bar, checklist,"), real)


def test_nothing_in_p2cfg_reaches_layering_through_editing() -> None:
    """editing.py was split (issue 25): layering is ``p2cfg.layering``; ``p2cfg.editing``
    keeps its old names importable for others, but p2cfg itself calls the module that has
    them (api.py and cli/params.py called ``editing.layer``, ``editing.semantic_diff``)."""
    import re

    via_editing = re.compile(r"\bediting\.(layer|layering_warnings|semantic_diff|merge)\b")
    found = [f"{path.relative_to(ROOT)}:{n}" for path in sorted((ROOT / "p2cfg").rglob("*.py"))
             for n, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1)
             if via_editing.search(line)]
    assert found == []
