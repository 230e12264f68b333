"""Fleet rows of the fault matrix: one faulty robot next to a healthy one, through every fleet command.

Each cell runs ``python -m p2cfg --timeout 3 fleet COMMAND fleet.yaml -o json`` in a
subprocess, on a fleet of two simulated robots: ``Healthy`` and ``Faulty`` (the row's
fault, or another robot answering on its port).  Shared with ``bench/reliability.py``,
which renders :func:`render_table` into docs/reliability.md, and with
``tests/reliability/test_fleet_matrix.py``, which checks every cell with :func:`violations`.

In every cell: exactly one JSON document on stdout, no traceback, the whole run (the
JSON's ``seconds``, start-up not counted) within one robot's --timeout + slack (the
robots are handled at once), the healthy robot's
result as on a fault-free run, the faulty robot's state and the exit code as
:data:`EXPECTED` says, a pull never changes the faulty robot's image unless it wrote a
whole new one, and a push never changes an image.
"""

from __future__ import annotations

import json
import re
import shutil
import tempfile
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from tests.reliability import matrix as _matrix
from tests.reliability.matrix import (
    PUSH_FIELD,
    PUSH_VALUE,
    SLACK,
    TIMEOUT,
    p2cfg_argv,
    run,
)


@dataclass(frozen=True)
class FleetRow:
    label: str
    fault: str = ""  # the sim:// fault= spec of the faulty robot
    name: str = "Faulty"  # the name the faulty robot answers with


ROWS: tuple[FleetRow, ...] = (
    FleetRow("none (baseline)"),
    FleetRow("silent", "silent"),
    FleetRow("garbage:0.3", "garbage:0.3"),
    FleetRow("disconnect:handshake", "disconnect:handshake"),
    FleetRow("disconnect:config", "disconnect:config"),
    FleetRow("disconnect:command", "disconnect:command"),
    FleetRow("ignore:SETV", "ignore:SETV"),
    FleetRow("another robot on the port", name="Intruder"),
)
ROW_BY_LABEL = {r.label: r for r in ROWS}
COMMANDS = ("fleet status", "fleet pull", "fleet audit", "fleet push")
#: the healthy robot's state in each command (images are pulled before the cells run)
HEALTHY = {"fleet status": "ok", "fleet pull": "unchanged", "fleet audit": "ok",
           "fleet push": "verified"}


@dataclass(frozen=True)
class Outcome:
    state: str  # the faulty robot's state
    code: int  # the run's exit code

    @property
    def label(self) -> str:
        return f"{self.state}, exit {self.code}"


def _row(ok: bool = True, **per: tuple[Outcome, ...]) -> dict[str, tuple[Outcome, ...]]:
    out = {}
    for cmd in COMMANDS:
        default = (Outcome(HEALTHY[cmd], 0),) if ok else (Outcome("unreachable", 3),)
        out[cmd] = per.get(cmd.split()[1], default)
    return out


_DIFFERENT = _row(status=(Outcome("different", 1),), pull=(Outcome("different", 1),),
                  audit=(Outcome("different", 1),), push=(Outcome("refused", 1),))
#: (row, command) -> the acceptable outcomes for the faulty robot and the run
EXPECTED: dict[tuple[str, str], tuple[Outcome, ...]] = {}
for _label, _cells in (
    ("none (baseline)", _row()),
    ("silent", _row(ok=False)),
    ("garbage:0.3", _row()),
    ("disconnect:handshake", _row(ok=False)),
    ("disconnect:config", _row(ok=False)),
    # CONFIG is asked for in the handshake; the first command is a push's (robot push: exit 1)
    ("disconnect:command", _row(push=(Outcome("lost", 1), Outcome("unreachable", 3)))),
    ("ignore:SETV", _row(push=(Outcome("refused", 1),))),
    ("another robot on the port", _DIFFERENT),
):
    EXPECTED.update({(_label, cmd): outs for cmd, outs in _cells.items()})


def expect_label(cell: tuple[str, str]) -> str:
    return " or ".join(o.label for o in EXPECTED[cell])


# ----------------------------------------------------------------------------- running


@dataclass
class FleetCell:
    row: str
    command: str
    code: int | None
    stdout: str
    stderr: str
    seconds: float
    doc: Any = None
    images_before: dict[str, bytes] = field(default_factory=dict)
    images_after: dict[str, bytes] = field(default_factory=dict)


def _url(name: str, fault: str = "") -> str:
    return f"sim://p3dx-sh?name={name}&pace=0" + (f"&fault={fault}" if fault else "")


def _fleet_text(faulty_url: str) -> str:
    return ("kind: fleet\ndefaults: {simulator: true}\nrobots:\n"
            f"  - name: Healthy\n    port: \"{_url('Healthy')}\"\n"
            f"  - name: Faulty\n    port: \"{faulty_url}\"\n")


def make_images(workdir: Path) -> tuple[Path | None, str]:
    """Both robots' images from a fault-free ``fleet pull`` (the images every cell starts with)."""
    base = workdir / "base"
    base.mkdir()
    (base / "fleet.yaml").write_text(_fleet_text(_url("Faulty")))
    code, _out, err, _ = run(p2cfg_argv() + ["--timeout", str(TIMEOUT), "fleet", "pull",
                                            str(base / "fleet.yaml")])
    if code != 0:
        return None, f"a healthy `fleet pull` failed (exit {code}): {err.strip()[-300:]}"
    return base / "images", ""


def _images(directory: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(directory.iterdir())} if directory.is_dir() else {}


def _cell(row: FleetRow, command: str, workdir: Path, images: Path) -> FleetCell:
    celldir = Path(tempfile.mkdtemp(prefix="fleet-", dir=workdir))
    shutil.copytree(images, celldir / "images")
    if command == "fleet push":
        for image in (celldir / "images").iterdir():
            text = re.sub(rf"(?m)^(\s*){PUSH_FIELD}:\s*\d+", rf"\g<1>{PUSH_FIELD}: {PUSH_VALUE}",
                          image.read_text(), count=1)
            image.write_text(text)
    (celldir / "fleet.yaml").write_text(_fleet_text(_url(row.name, row.fault)))
    before = _images(celldir / "images")
    argv = p2cfg_argv() + ["--timeout", str(TIMEOUT), *command.split(), str(celldir / "fleet.yaml"),
                           "-o", "json"]
    code, out, err, secs = run(argv)
    res = FleetCell(row.label, command, code, out, err, secs, images_before=before,
                    images_after=_images(celldir / "images"))
    try:
        res.doc = json.loads(out)
    except ValueError:
        res.doc = None
    return res


def start_cells(cells: list[tuple[str, str]], workdir: Path,
                pool: ThreadPoolExecutor) -> dict[tuple[str, str], Future[FleetCell]]:
    """Submit the cells to ``pool`` (the images are pulled first); a future per cell."""
    images, why = make_images(workdir)
    if images is None:
        raise RuntimeError(why)
    return {c: pool.submit(_cell, ROW_BY_LABEL[c[0]], c[1], workdir, images) for c in cells}


def run_cells(cells: list[tuple[str, str]], workdir: Path, *, jobs: int = 6) -> dict[tuple[str, str], FleetCell]:
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = start_cells(cells, workdir, pool)
        return {c: f.result() for c, f in futures.items()}


# ----------------------------------------------------------------------------- judging


def _states(doc: Any) -> dict[str, str]:
    return {r["name"]: r["state"] for r in doc.get("robots", [])} if isinstance(doc, dict) else {}


def violations(res: FleetCell, slack: float = SLACK) -> list[str]:
    """Everything wrong with one cell; ``slack`` as in :func:`matrix.violations`."""
    cell = (res.row, res.command)
    if res.code is None:
        return [f"hung: killed after {_matrix.KILL_LIMIT:g} s"]
    bad = []
    if "Traceback" in res.stderr:
        bad.append("traceback: " + res.stderr.strip().splitlines()[-1][:300])
    if res.doc is None:
        bad.append("stdout is not exactly one JSON document")
    # the run's own time (the JSON's seconds: robots handled at once, start-up not counted)
    ran = res.doc.get("seconds") if isinstance(res.doc, dict) else None
    if isinstance(ran, (int, float)) and ran > TIMEOUT + slack:
        bad.append(f"the run took {ran:.2f} s, over one robot's --timeout {TIMEOUT:g} s + {slack:g} s")
    states = _states(res.doc)
    if states.get("Healthy") != HEALTHY[res.command]:
        bad.append(f"the healthy robot is {states.get('Healthy')!r}, expected {HEALTHY[res.command]!r}")
    if not any(o.state == states.get("Faulty") and o.code == res.code for o in EXPECTED[cell]):
        bad.append(f"expected {expect_label(cell)}, got {states.get('Faulty')}, exit {res.code}")
    if res.doc is not None and res.doc.get("exit_code") != res.code:
        bad.append(f"the JSON says exit_code {res.doc.get('exit_code')}, the process exited {res.code}")
    changed = [n for n in res.images_before if res.images_after.get(n) != res.images_before[n]]
    if res.command == "fleet push" and changed:
        bad.append(f"fleet push changed images: {changed}")
    if res.command == "fleet pull" and changed and states.get("Faulty") not in ("written", "updated"):
        bad.append(f"a pull that wrote nothing changed images: {changed}")
    return bad


def render_table() -> str:
    head = "| fault on one of two robots | " + " | ".join(f"`{c}`" for c in COMMANDS) + " |"
    lines = [head, "|" + "---|" * (len(COMMANDS) + 1)]
    for row in ROWS:
        lines.append(f"| `{row.label}` | " + " | ".join(expect_label((row.label, c)) for c in COMMANDS) + " |")
    return "\n".join(lines)
