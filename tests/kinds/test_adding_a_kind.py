"""docs/development.md, "Adding a document kind": its worked example, run as written.

The section's schema, the kind's module and the registry with the new line are taken
from the document; the registry is checked to be the real one plus that line, and the
results the section promises (validate's warning, the walk, the write guard) are checked
with a registry that has the new kind.
"""

from __future__ import annotations

import json
import re
import sys
import types
from pathlib import Path
from typing import Any

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "development.md"


def _section() -> str:
    text = DOC.read_text(encoding="utf-8")
    start = text.index("## Adding a document kind")
    end = text.index("\n## ", start + 3)
    return text[start:end]


def _blocks(lang: str) -> list[str]:
    found = re.findall(rf"^( *)```{lang}\n(.*?)^\1```", _section(), re.S | re.M)
    return ["\n".join(line[len(indent):] for line in body.splitlines()) + "\n"
            for indent, body in found]


@pytest.fixture
def with_checklist(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> dict[str, Any]:
    """The example's kind registered (for this test only) and its schema in a schema dir."""
    import p2cfg.kinds
    from p2cfg import writeguard
    from p2cfg.kinds import check, registry

    module_code, registry_code = _blocks("python")
    module = types.ModuleType("p2cfg.kinds.checklist")
    exec(compile(module_code, "p2cfg/kinds/checklist.py", "exec"), module.__dict__)
    monkeypatch.setitem(sys.modules, "p2cfg.kinds.checklist", module)
    monkeypatch.setattr(p2cfg.kinds, "checklist", module, raising=False)
    space: dict[str, Any] = {}
    exec(compile(registry_code, "registry block", "exec"), space)
    table = registry.Registry(space["KINDS"])
    monkeypatch.setattr(check, "REGISTRY", table)
    monkeypatch.setattr(check, "WALK_SUFFIXES", table.walk_suffixes())
    monkeypatch.setattr(writeguard, "_TABLE", table)
    schemas = tmp_path / "schemas"
    schemas.mkdir()
    (schemas / "checklist.schema.json").write_text(_blocks("json")[0], encoding="utf-8")
    return {"module": module, "schemas": schemas, "dir": tmp_path}


def shown_fits(shown: str, real: str) -> bool:
    """The registry shown is the real one plus the checklist line: its imports are real
    modules of the registry's import line, and its table the real table's lines in order,
    the checklist's last.  A kind added since (at the end, or anywhere) does not make the
    section wrong, so adding a kind needs no edit here."""
    def imported(text: str) -> set[str]:
        line = next(x for x in text.splitlines() if x.startswith("from p2cfg.kinds import "))
        return {n.strip() for n in line.removeprefix("from p2cfg.kinds import ").split(",")}

    def table(text: str) -> list[str]:
        body = text[text.index("KINDS: tuple[Kind, ...] = ("):]
        return [x.strip() for x in body[:body.index("\n)")].splitlines()[1:]]

    rows, real_rows = table(shown), table(real)
    ordered = iter(real_rows)
    return (imported(shown) - {"checklist"} <= imported(real) and rows[-1] == "checklist.KIND,"
            and all(row in ordered for row in rows[:-1]) and "checklist" not in real)


def test_the_registry_shown_is_the_real_one_plus_one_line() -> None:
    shown = _blocks("python")[1]
    real = (ROOT / "p2cfg" / "kinds" / "registry.py").read_text(encoding="utf-8")
    assert shown_fits(shown, real)
    assert shown.count("checklist") == 2


def test_the_schema_is_json() -> None:
    assert json.loads(_blocks("json")[0])["properties"]["kind"] == {"const": "checklist"}


def test_validate_reports_an_item_twice_as_the_section_says(with_checklist: dict[str, Any]) -> None:
    from p2cfg.kinds import validate_paths
    from p2cfg.validation.report import text_lines

    rover = with_checklist["dir"] / "Rover.checklist.yaml"
    rover.write_text(_blocks("yaml")[0])
    report = validate_paths([str(rover)], schema_dir=with_checklist["schemas"], jobs=1)
    lines = [line.replace(str(with_checklist["dir"]) + "/", "") for line in text_lines(report)]
    promised = re.search(r"reports `(Rover\.checklist\.yaml:[^`]*)`", _section().replace("\n", " "))
    assert promised is not None
    assert promised.group(1) in lines
    assert report.ok  # a warning
    # the walk takes it with the other *.yaml files; a schema violation is an error
    (with_checklist["dir"] / "Scout.checklist.yaml").write_text("kind: checklist\nrobot: Scout\n")
    walked = validate_paths([str(with_checklist["dir"])], schema_dir=with_checklist["schemas"], jobs=1)
    assert walked.files_checked == 2 and not walked.ok


def test_without_its_line_the_kind_has_no_check(with_checklist: dict[str, Any],
                                                monkeypatch: pytest.MonkeyPatch) -> None:
    """The registry line is what makes the check run (no other place names the kind)."""
    from p2cfg.kinds import check, registry, validate_paths

    monkeypatch.setattr(check, "REGISTRY", registry.REGISTRY)
    rover = with_checklist["dir"] / "Rover.checklist.yaml"
    rover.write_text("kind: checklist\nrobot: Rover\nitems:\n  - wheels\n  - wheels\n")
    report = validate_paths([str(rover)], schema_dir=with_checklist["schemas"], jobs=1)
    assert report.results == []


def test_the_write_guard_knows_the_new_kind(with_checklist: dict[str, Any]) -> None:
    from p2cfg import fileio
    from p2cfg.kinds import FLASH

    kind = with_checklist["module"].CHECKLIST
    target = with_checklist["dir"] / "Rover.checklist.yaml"
    fileio.write_text(target, "kind: checklist\nrobot: Rover\nitems: [wheels]\n", kind=kind)
    with pytest.raises(fileio.WriteRefused, match="the name says a checklist; p2cfg does not write "
                       "a FLASH image under it"):
        fileio.write_text(target, "kind: flash-image\n", kind=FLASH)
    other = with_checklist["dir"] / "x.yaml"
    other.write_text("kind: checklist\nrobot: Rover\nitems: []\n")
    with pytest.raises(fileio.WriteRefused, match="is a checklist; p2cfg never replaces it"):
        fileio.write_text(other, "kind: robot-name\nname: Rover\n", kind="robot-name", force=True)
