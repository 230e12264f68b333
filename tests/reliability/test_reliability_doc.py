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
    assert "| `params set` on a file that is a symlink | exit 1 `symbolic link`" in have
