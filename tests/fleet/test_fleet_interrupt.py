"""Ctrl-C: every running link is stopped through its clock and closed with CLOSE; the rest never start."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import threading
import time
from pathlib import Path

from p2cfg.errors import Interrupted
from p2cfg.fleet.run import run_all
from p2cfg.link import Link
from p2cfg.protocol import Command
from tests.loadsafe import LOADED
from tests.sim.helpers import wait_until

REPO = Path(__file__).resolve().parents[2]


def test_ctrl_c_closes_connected_links_and_skips_the_rest(lab_factory) -> None:
    lab = lab_factory({"Busy": ("p3dx-sh", "", None)})
    busy, busy_url = lab.robots["Busy"], lab.ports["Busy"]
    connected = threading.Event()

    def work(item: str, clock) -> str:
        if item == "quick":
            connected.wait(5)
            return "done"
        if item == "busy":
            try:
                with Link(busy_url, timeout=3, clock=clock) as link:
                    link.connect()
                    connected.set()
                    for _ in link.events(30):  # a long session, until stopped
                        pass
            except Interrupted:
                return "stopped"
            return "ran out"
        try:  # a job a worker picked up just before the stop: stopped through its clock
            wait_until(lambda: clock() < 0, 5, "the stop")
        except Interrupted:
            return "stopped"
        return "ran out"

    def progress(done: int, total: int) -> None:
        raise KeyboardInterrupt  # Ctrl-C arrives while the waiting thread shows progress

    t0 = time.monotonic()
    outcomes, interrupted = run_all(["quick", "busy", "late"], work, jobs=2, progress=progress)
    assert interrupted
    assert [o.result for o in outcomes][:2] == ["done", "stopped"]
    assert outcomes[2].result in (None, "stopped")  # not started, or stopped at once
    assert time.monotonic() - t0 < 3 + LOADED  # stopped at once, not after the busy job's 30 s
    wait_until(lambda: busy.commands() and busy.commands()[-1][0] == Command.CLOSE, 5,
               "CLOSE from the stopped link")


def test_sigint_to_fleet_status_prints_what_was_done(tmp_path: Path, lab_factory) -> None:
    lab = lab_factory({"Rover": ("p3dx-sh", "", None), "Mute": ("p3dx-sh", "silent", None)})
    fleet = lab.fleet(tmp_path / "fleet.yaml")
    env = dict(os.environ, PYTHONPATH=str(REPO))
    proc = subprocess.Popen([sys.executable, "-m", "p2cfg", "--timeout", "60", "fleet", "status",
                             str(fleet), "-o", "json"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=env, cwd=str(tmp_path))
    try:
        # the silent robot has a client once the fleet run has opened its port
        wait_until(lambda: any(c[0] == 0 for c in lab.robots["Mute"].commands(include_sync=True))
                   or lab.robots["Mute"].received, 20, "the fleet run to reach the silent robot")
        rover = lab.robots["Rover"]
        wait_until(lambda: rover.commands() and rover.commands()[-1][0] == Command.CLOSE, 20,
                   "the healthy robot to be done")
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=20)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    assert proc.returncode == 130, err
    doc = json.loads(out)
    assert doc["interrupted"] is True and doc["ok"] is False and doc["exit_code"] == 130
    assert {r["name"]: r["state"] for r in doc["robots"]} == {"Rover": "ok", "Mute": "interrupted"}
    assert b"Traceback" not in err


class _Terminal:
    """A stderr that says it is a terminal and keeps what is written."""

    def __init__(self, tty: bool) -> None:
        self.tty, self.text = tty, ""

    def isatty(self) -> bool:
        return self.tty

    def write(self, text: str) -> None:
        self.text += text

    def flush(self) -> None:
        pass


def test_progress_line_only_on_a_terminal(monkeypatch) -> None:
    from p2cfg.cli._context import AppContext
    from p2cfg.cli.fleet import Progress

    for tty, want in ((True, "\rp2cfg fleet audit: 1/3 robots done\rp2cfg fleet audit: 3/3 robots done"
                       "\r" + " " * 34 + "\r"), (False, "")):
        err = _Terminal(tty)
        monkeypatch.setattr(sys, "stderr", err)
        progress = Progress(AppContext(), "audit")
        progress(1, 3)
        progress(3, 3)
        progress.clear()
        assert err.text == want
    quiet = _Terminal(True)
    monkeypatch.setattr(sys, "stderr", quiet)
    Progress(AppContext(verbosity=-1), "audit")(1, 3)
    assert quiet.text == ""
