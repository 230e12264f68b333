"""docs/reliability.md matches what the tests check.

The doc's tables are rendered from the same expectations the matrix and hostile-input
tests assert (tests/reliability/matrix.py, tests/data/hostile/*.yaml), so comparing the
rendering with the doc -- without running the matrix a second time -- proves the doc
states what the suite verifies.  Timings below the marker are not compared.
"""

from __future__ import annotations

import pytest

from bench import reliability


def test_doc_tables_match_the_expectations() -> None:
    missing = reliability.missing_commands()
    if missing:
        pytest.skip("commands missing, the doc is written for the full set: " + "; ".join(missing.values()))
    assert reliability.DOC.exists(), "run python -m bench.reliability --write"
    have = reliability.split(reliability.DOC.read_text())
    want = reliability.render_expected()
    assert have.rstrip() == want.rstrip(), (
        "docs/reliability.md is stale: run python -m bench.reliability --write")


def test_check_no_run_agrees() -> None:
    if reliability.missing_commands():
        pytest.skip("commands missing")
    assert reliability.main(["--check", "--no-run"]) == 0


def test_doc_lists_no_bug_that_the_tests_show_fixed() -> None:
    from tests.reliability import matrix

    have = reliability.split(reliability.DOC.read_text())
    if not matrix.KNOWN_BUGS:
        assert "**BUG**" not in have
    # tests/reliability/test_hostile_files.py::test_params_set_through_symlink asserts the refusal
    assert "the link is replaced by a regular file" not in have
    # exit 2 as in the permissions table (review #44: one table said 1, the other 2)
    assert "| `params set` on a file that is a symlink | exit 2 `symbolic link`" in have
    assert "| `aria import` onto a target that is a symlink | exit 2 `symbolic link`" in have


def test_concurrency_section_is_measured() -> None:
    """The section's figures come from a run (--write), and say lost updates: 0."""
    doc = reliability.DOC.read_text()
    assert "## Concurrency and permissions" in reliability.split(doc)
    measured = doc.split(reliability.MARKER, 1)[1]
    # a whole --write dates the section once, --keep-matrix dates its own line
    line = next(x for x in measured.splitlines() if x.startswith(("Concurrency:", "Concurrency (")))
    from tests.fileio import concurrency

    runs = concurrency.BENCH_ROUNDS * concurrency.WRITERS
    assert f": {concurrency.BENCH_ROUNDS} rounds of {concurrency.WRITERS} concurrent" in line
    assert f"{runs} runs, {runs} exited 0, {runs} keys in the files, lost updates: 0;" in line


def test_a_lost_update_or_failed_case_is_written_as_unexpected(monkeypatch) -> None:
    from tests.fileio import concurrency

    def lossy(directory):
        return concurrency.Round([0] * concurrency.WRITERS, concurrency.WRITERS - 2, [], 0.1)

    def failed(case, directory):
        return concurrency.CaseResult(case, 0, "", "file changed", 0.1)

    monkeypatch.setattr(concurrency, "concurrent_round", lossy)
    monkeypatch.setattr(concurrency, "run_case", failed)
    section, measured = reliability.run_concurrency()
    assert "**lost updates: 0**" not in section
    assert f"UNEXPECTED: 0 of {concurrency.BENCH_ROUNDS * concurrency.WRITERS} runs failed, lost updates: " \
           f"{2 * concurrency.BENCH_ROUNDS}" in section
    assert section.count("UNEXPECTED: exit 0, file changed") == len(concurrency.CASES)
    assert f"lost updates: {2 * concurrency.BENCH_ROUNDS};" in measured[1]


def test_safety_classes_name_test_files_that_exist() -> None:
    """Every test file the doc's safety table names is there (the doc cannot point at nothing)."""
    import re
    from pathlib import Path

    root = Path(reliability.__file__).resolve().parents[1]
    named = {m for _, _, tests in reliability.SAFETY_CLASSES
             for m in re.findall(r"tests/[\w/]+\.py", tests)}
    assert len(named) >= 10
    assert [n for n in sorted(named) if not (root / n).is_file()] == []
