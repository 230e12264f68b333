"""``command --sips N`` and ``--expect`` print as things happen: a process killed half-way
has already printed the "sent" line and every SIP it received."""

from __future__ import annotations

import os
import select
import subprocess
import sys
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]


def _lines_before_kill(args: list[str], want: int, limit: float = 20.0) -> tuple[list[str], int | None]:
    env = dict(os.environ, PYTHONPATH=str(REPO) + os.pathsep + os.environ.get("PYTHONPATH", ""))
    proc = subprocess.Popen([sys.executable, "-m", "p2cfg", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.DEVNULL, env=env, cwd=str(REPO))
    assert proc.stdout is not None
    lines: list[str] = []
    buf = b""
    deadline = time.monotonic() + limit
    try:
        while len(lines) < want and time.monotonic() < deadline and proc.poll() is None:
            ready, _, _ = select.select([proc.stdout], [], [], 0.1)
            if ready:
                chunk = os.read(proc.stdout.fileno(), 4096)
                if not chunk:
                    break
                buf += chunk
                *done, buf = buf.split(b"\n")
                lines += [d.decode() for d in done]
        still_running = proc.poll()
    finally:
        proc.kill()
        proc.wait(10)
        proc.stdout.close()
    return lines, still_running


def test_sips_are_printed_as_they_arrive() -> None:
    # 1000 SIPs at the simulator's real 100 ms cycle take 100 s; kill it after the third
    lines, status = _lines_before_kill(
        ["--port", "sim://p3dx-sh?name=Rover", "--timeout", "5", "command", "--sips", "1000",
         "PULSE"], want=4, limit=15.0)
    assert status is None, "the command ended before it was killed"
    assert len(lines) >= 4, f"within 15 s of a 100 s run only {lines} were printed"
    assert lines[0] == "sent PULSE: FA FB 03 00 00 00"
    assert all(line.startswith("SIP") for line in lines[1:4]), lines
