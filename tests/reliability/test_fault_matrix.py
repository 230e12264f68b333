"""The fault matrix: every simulator fault x every command that talks to a robot.

Each cell runs the real CLI in a subprocess (``python -m p2cfg --port
'sim://p3dx-sh?name=Matrix&pace=0&fault=...' --timeout 3 ...``) with a hard
time limit, and must either recover (exit 0 and correct output) or fail cleanly
(exit 1 or 3, a ``p2cfg: error:`` line naming what happened, no traceback,
within --timeout + 2 s as ``python -m bench.reliability`` measures it; here, in a suite
that runs in parallel beside other work, within --timeout + ``matrix.suite_slack()``: 10 s
plus four start-ups of ``p2cfg --version`` measured at the same moment, a bound that grows
with the load and still catches a hang; a failed pull leaves no partial file, a push never
changes its image file).  What each cell must do is the table
``matrix.EXPECTED``, also rendered into docs/reliability.md.

All cells run once per session (per pytest-xdist worker: the file runs on one), several
at a time (most failing cells just wait for --timeout): the ``matrix_results`` fixture
starts them all in the background, and each test waits for its own cell only.
"""

from __future__ import annotations

from collections.abc import Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import pytest

from p2cfg.sim.faults import FAULTS
from tests.reliability import matrix

CELLS = [(row.label, cmd) for row in matrix.ROWS for cmd in matrix.COMMANDS]

#: long (the cells wait for --timeout): started first (tests/conftest.py); the file runs on one
#: pytest-xdist worker (--dist loadfile), so the session fixture runs once
pytestmark = pytest.mark.slow


def _param(cell: tuple[str, str]) -> object:
    marks = []
    if cell in matrix.KNOWN_BUGS:
        marks.append(pytest.mark.xfail(strict=True, reason=matrix.KNOWN_BUGS[cell]))
    return pytest.param(cell, id=f"{cell[0].split(' ')[0]}-{cell[1].replace(' ', '_')}", marks=marks)


@pytest.fixture(scope="session")
def matrix_results(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[tuple[str, str], Future[matrix.CellResult]]]:
    why = matrix.sim_available()
    if why:
        pytest.skip(why)
    runnable = [c for c in CELLS if not matrix.command_available(c[1])]
    with ThreadPoolExecutor(max_workers=matrix.default_jobs()) as pool:
        futures = matrix.start_cells(runnable, Path(tmp_path_factory.mktemp("matrix")), pool)
        yield futures
        for fut in futures.values():
            fut.cancel()  # a run stopped early (-x) does not wait for cells no test wants


def test_every_fault_has_a_row() -> None:
    covered = {row.fault.split(":")[0] for row in matrix.ROWS if row.fault}
    assert covered == set(FAULTS), f"faults without a matrix row: {set(FAULTS) - covered}"


def test_every_cell_has_an_expectation() -> None:
    assert set(matrix.EXPECTED) == set(CELLS)
    assert set(matrix.KNOWN_BUGS) <= set(CELLS)


@pytest.mark.parametrize("cell", [_param(c) for c in CELLS])
def test_cell(cell: tuple[str, str], matrix_results: dict[tuple[str, str], Future[matrix.CellResult]]) -> None:
    why = matrix.command_available(cell[1])
    if why:
        pytest.skip(why)
    res = matrix_results[cell].result()
    if res.skipped:
        pytest.skip(res.skipped)
    problems = matrix.violations(res, slack=matrix.suite_slack())
    assert not problems, (
        f"{cell}: " + "; ".join(problems)
        + f"\n$ {' '.join(res.argv[1:])}\nexit {res.code} in {res.seconds:.2f} s\n"
        + f"--- stdout\n{res.stdout[-1500:]}\n--- stderr\n{res.stderr[-1500:]}")
