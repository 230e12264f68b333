"""Every example in docs/api.md runs, and prints what the page says it prints.

The page's ``yaml`` blocks whose first line is ``# file: PATH`` are written to a
scratch directory (which also has the shipped ``params/``); each ``python``
block then runs there, and when a ``text`` block follows it, the block's output
must be exactly that text.
"""

from __future__ import annotations

import contextlib
import io
import os
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "api.md"
FENCE = re.compile(r"^```(\w+)\n(.*?)^```\n", re.S | re.M)


def blocks() -> list[tuple[str, str]]:
    return [(m.group(1), m.group(2)) for m in FENCE.finditer(DOC.read_text(encoding="utf-8"))]


def examples() -> list[tuple[str, str | None]]:
    found = blocks()
    out = []
    for i, (lang, body) in enumerate(found):
        if lang != "python":
            continue
        after = found[i + 1] if i + 1 < len(found) else None
        out.append((body, after[1] if after and after[0] == "text" else None))
    return out


def files() -> dict[str, str]:
    out = {}
    for lang, body in blocks():
        first, _, rest = body.partition("\n")
        if lang == "yaml" and first.startswith("# file: "):
            out[first[len("# file: "):]] = rest
    return out


@pytest.fixture
def workdir(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    (tmp_path / "params").symlink_to(ROOT / "params", target_is_directory=True)
    for name, text in files().items():
        path = tmp_path / name
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("P2CFG_PARAMS", raising=False)
    return tmp_path


def test_the_page_has_examples_with_output() -> None:
    found = examples()
    assert len(found) >= 10
    assert sum(1 for _code, out in found if out is not None) == len(found)
    assert set(files()) == {"my-robots/Rover.yaml", "my-robots/Scout.yaml", "lab/fleet.yaml"}


@pytest.mark.parametrize("index", range(len(examples())))
def test_example_runs_as_documented(index: int, workdir: Path) -> None:
    code, expected = examples()[index]
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(code, f"{DOC}:example-{index + 1}", "exec"), {"__name__": "__docs__"})
    if expected is not None:
        assert out.getvalue() == expected
    assert os.getcwd() == str(workdir)


def p2cfg_validate(path: Path) -> bool:
    import p2cfg

    return p2cfg.validate(path).ok and path.is_file()


def test_readme_from_python_example_runs(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index("## From Python"):text.index("## In CI")]
    codes = [m.group(2) for m in FENCE.finditer(section) if m.group(1) == "python"]
    assert len(codes) == 1
    (tmp_path / "params").symlink_to(ROOT / "params", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("P2CFG_PARAMS", raising=False)
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        exec(compile(codes[0], "README.md:From Python", "exec"), {"__name__": "__docs__"})
    assert out.getvalue() == "Rover p3dx-sh True\n('TransVelMax',) () ()\n"
    assert p2cfg_validate(tmp_path / "Rover.flash.yaml")


def test_the_error_table_names_every_exception_with_its_exit_code() -> None:
    import p2cfg

    text = DOC.read_text(encoding="utf-8")
    table = text[text.index("| exception |"):text.index("```python", text.index("| exception |"))]
    named: set[str] = set()
    for row in table.splitlines()[2:]:
        cells = [c.strip() for c in row.strip("|").split("|")]
        if len(cells) != 3:
            continue
        names = re.findall(r"`(\w+)`", cells[0])
        codes = [int(c) for c in re.findall(r"\d+", cells[2])]
        for name in names:
            assert getattr(p2cfg, name).exit_code in codes, (name, codes)
        named |= set(names)
    exported = {n for n in p2cfg.__all__ if isinstance(getattr(p2cfg, n), type)
                and issubclass(getattr(p2cfg, n), BaseException)}
    # the root, and errors a script does not see from these functions (the link translates them)
    not_in_table = {"P2cfgError", "ProtocolError", "LocalProtocolError", "RemoteProtocolError"}
    assert named == exported - not_in_table


def test_the_examples_run_in_order_in_one_directory(workdir: Path) -> None:
    """issue 22: a reader runs the page top to bottom in one directory; no example may trip on
    a file an earlier one left (Rover.flash.yaml from the pull example, say)."""
    for index, (code, expected) in enumerate(examples()):
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            exec(compile(code, f"{DOC}:example-{index + 1}", "exec"), {"__name__": "__docs__"})
        if expected is not None:
            assert out.getvalue() == expected, f"example {index + 1}"
