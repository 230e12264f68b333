"""The fleet rows of the fault matrix: one faulty robot next to a healthy one (see fleet_matrix.py)."""

from __future__ import annotations

from collections.abc import Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path

import pytest

from tests.reliability import fleet_matrix, matrix

CELLS = [(row.label, cmd) for row in fleet_matrix.ROWS for cmd in fleet_matrix.COMMANDS]

#: long (the cells wait for --timeout): started first (tests/conftest.py); the file runs on one
#: pytest-xdist worker (--dist loadfile), so the session fixture runs once
pytestmark = pytest.mark.slow


@pytest.fixture(scope="session")
def fleet_results(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[tuple[str, str], Future[fleet_matrix.FleetCell]]]:
    """Every cell started in the background; each test waits for its own (as in the fault matrix)."""
    why = matrix.sim_available() or matrix.command_available("fleet")
    if why:
        pytest.skip(why)
    with ThreadPoolExecutor(max_workers=6) as pool:
        futures = fleet_matrix.start_cells(CELLS, Path(tmp_path_factory.mktemp("fleet-matrix")), pool)
        yield futures
        for fut in futures.values():
            fut.cancel()


def test_every_cell_has_an_expectation() -> None:
    assert set(fleet_matrix.EXPECTED) == set(CELLS)


@pytest.mark.parametrize("cell", CELLS, ids=[f"{r.split(' ')[0]}-{c.split()[1]}" for r, c in CELLS])
def test_fleet_cell(cell: tuple[str, str], fleet_results: dict[tuple[str, str], Future[fleet_matrix.FleetCell]]) -> None:
    res = fleet_results[cell].result()
    problems = fleet_matrix.violations(res, slack=matrix.suite_slack())
    assert not problems, (f"{cell}: " + "; ".join(problems) + f"\nexit {res.code} in {res.seconds:.2f} s\n"
                          f"--- stdout\n{res.stdout[-2000:]}\n--- stderr\n{res.stderr[-1500:]}")
