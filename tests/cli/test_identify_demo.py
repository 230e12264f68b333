"""``p2cfg identify`` over every transport, and ``p2cfg demo``, as a user runs them."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli
from tests.loadsafe import LOADED

ROOT = Path(__file__).resolve().parents[2]


def run_cli(*args: str) -> subprocess.CompletedProcess[str]:
    env = dict(os.environ)
    env.pop("P2CFG_PORT", None)
    return subprocess.run([sys.executable, "-m", "p2cfg", *args], capture_output=True, text=True,
                          timeout=60, cwd=ROOT, env=env)


def test_identify_sim_url_exact_text() -> None:
    result = CliRunner().invoke(cli, ["--port", "sim://p3dx-sh?name=Rover&pace=0", "identify"])
    assert result.exit_code == 0, result.output
    assert result.output.splitlines() == [
        "name:      Rover",
        "class:     Pioneer",
        "subclass:  p3dx-sh",
        "serial:    SIM0001",
        "firmware:  SIM-1.0",
        "port:      sim://p3dx-sh?name=Rover&pace=0 at 9600 baud",
        "simulator: yes (p2cfg's embedded simulator (sim:// port))",
    ]


def test_identify_json_keys() -> None:
    result = CliRunner().invoke(cli, ["--port", "sim://amigo-sh?name=Amy&pace=0", "identify", "-o", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert {"name", "class", "subclass", "serial", "firmware", "port"} <= set(data)
    assert (data["name"], data["subclass"]) == ("Amy", "amigo-sh")


def _start_sim(*extra: str) -> tuple[subprocess.Popen[str], str]:
    proc = subprocess.Popen([sys.executable, "-m", "p2cfg", "sim", *extra], cwd=ROOT,
                            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    assert proc.stdout is not None
    line = proc.stdout.readline().strip()
    assert line, "p2cfg sim printed no address"
    return proc, line


def _stop(proc: subprocess.Popen[str]) -> None:
    proc.terminate()
    try:
        assert proc.wait(10) == 0
    finally:
        if proc.stdout is not None:
            proc.stdout.close()


def test_identify_over_tcp_against_p2cfg_sim() -> None:
    proc, address = _start_sim("--listen", "127.0.0.1:0", "--name", "TcpBot")
    try:
        result = run_cli("--port", f"socket://{address}", "identify", "-o", "json")
        assert result.returncode == 0, result.stderr
        data = json.loads(result.stdout)
        assert data["name"] == "TcpBot" and data["baud"] is None
    finally:
        _stop(proc)


def test_host_port_shorthand_means_tcp() -> None:
    from p2cfg.link import normalize_url

    assert normalize_url("localhost:8101") == "socket://localhost:8101"
    assert normalize_url("[::1]:8101") == "socket://[::1]:8101"
    assert normalize_url("/dev/ttyUSB0") == "/dev/ttyUSB0" and normalize_url("COM3") == "COM3"
    proc, address = _start_sim("--listen", "127.0.0.1:0", "--name", "Short")
    try:
        result = run_cli("--port", address, "identify", "-o", "json")
        assert result.returncode == 0, result.stderr
        assert json.loads(result.stdout)["port"] == f"socket://{address}"
    finally:
        _stop(proc)


@pytest.mark.skipif(os.name != "posix", reason="pseudo-terminals are POSIX only")
def test_identify_through_a_real_pty() -> None:
    proc, device = _start_sim("--pty", "--name", "PtyBot")
    try:
        assert device.startswith("/dev/")
        result = run_cli("--port", device, "--baud", "9600", "identify", "-o", "json")
        assert result.returncode == 0, result.stderr
        data = json.loads(result.stdout)
        assert data["name"] == "PtyBot" and data["port"] == device
    finally:
        _stop(proc)


def test_silent_robot_fails_with_exit_3_within_timeout() -> None:
    t0 = time.monotonic()
    result = run_cli("--port", "sim://p3dx-sh?fault=silent&pace=0", "--timeout", "1.5", "identify")
    elapsed = time.monotonic() - t0
    assert result.returncode == 3
    assert result.stdout == ""
    first = result.stderr.splitlines()[0]
    assert first.startswith("p2cfg: error: no robot connection on port sim://p3dx-sh?fault=silent&pace=0")
    assert "no answer" in first and "hint:" in result.stderr
    assert "Traceback" not in result.stderr
    assert 1.5 <= elapsed < 1.5 + LOADED  # waited for the --timeout, did not hang


def test_nothing_listening_is_exit_3_with_hint() -> None:
    result = run_cli("--port", "socket://127.0.0.1:9", "--timeout", "1", "identify")
    assert result.returncode == 3
    assert "nothing listens there" in result.stderr and "Traceback" not in result.stderr


def test_bad_port_url_is_a_usage_error() -> None:
    result = run_cli("--port", "nosuch://x", "identify")
    assert result.returncode == 2 and "cannot open" in result.stderr


def test_terminal_escapes_in_robot_strings_are_escaped() -> None:
    result = CliRunner().invoke(cli, ["--port", "sim://p3dx-sh?name=%1B%5B2J%07Evil&pace=0", "identify"])
    assert result.exit_code == 0, result.output
    assert "\x1b" not in result.output and "\x07" not in result.output
    assert "name:      \\x1b[2J\\x07Evil" in result.output


def test_trace_shows_both_directions_in_hex() -> None:
    result = run_cli("--port", "sim://p3dx-sh?pace=0", "--trace", "identify")
    assert result.returncode == 0
    assert "> SYNC0  [FA FB 03 00 00 00]" in result.stderr
    assert "< SYNC0 echo  [FA FB 03 00 00 00]" in result.stderr
    assert "< CONFIG " in result.stderr and "> CLOSE 1" in result.stderr


@pytest.mark.parametrize("extra", [[], ["--no-pty"]], ids=["pty", "sim-url"])
def test_demo_runs_the_main_job(extra: list[str]) -> None:
    result = run_cli("demo", *extra)
    assert result.returncode == 0, result.stdout + result.stderr
    out = result.stdout
    for step in range(1, 11):
        assert f"[{step}/10]" in out
    assert "name:      DemoBot" in out
    assert '"RobotRadius": 260.0' in out
    assert "TransVelMax              750 -> 900             changed (SETV 6 900)" in out
    assert "ok: 2 files valid" in out
    assert "keys from DemoBot (Pioneer p3dx-sh)" in out and "ARCOScf -rp" in out
    assert "partial .rop: 65 of 109 keys missing" in out
    assert "Traceback" not in result.stderr
    # issue 22: no dangling "missing (65 keys, ...):" heading without its reasons, and the
    # vendor step is not aimed at the simulator's pty: ARCOScf writes no simulator's FLASH
    assert "missing (65 keys" not in out
    assert "ARCOScf -rp /dev/" not in out and "ARCOScf -rp PORT" in out
    assert "This robot is p2cfg's simulator: no vendor tool writes its FLASH. Boot it with " \
           "these values: p2cfg sim --model p3dx-sh --flash " in out


@pytest.mark.parametrize("port", ["sim://p3dx-sh?name=Rover&pace=0", "tcp"])
def test_rop_pull_from_p2cfg_sim_names_no_vendor_step_on_its_port(port: str, tmp_path: Path) -> None:
    """The simulator's pty or TCP port is no controller's: the step says how to boot it from
    the file, and gives ARCOScf's with PORT for a real robot."""
    server = None
    if port == "tcp":
        server = subprocess.Popen([sys.executable, "-m", "p2cfg", "sim", "--listen", "127.0.0.1:0"],
                                  stdout=subprocess.PIPE, text=True)
        assert server.stdout is not None
        port = "socket://" + server.stdout.readline().strip()
    try:
        result = run_cli("--port", port, "robot", "pull", str(tmp_path / "r.rop"))
    finally:
        if server is not None:
            server.terminate()
            server.communicate(timeout=10)
    assert result.returncode == 0, result.stderr
    lines = result.stdout.splitlines()
    at = lines.index("On a real robot:")
    assert lines[at - 1].startswith("This robot is p2cfg's simulator: no vendor tool writes its FLASH.")
    assert lines[at + 2].startswith("  ARCOScf -rp PORT    then")
    assert "Then verify: p2cfg --port URL robot show --diff" in result.stdout


def test_params_show_robot_merges_the_files_lookup_finds(tmp_path: Path) -> None:
    import shutil

    from p2cfg.resources import default_params_dir

    shutil.copy(default_params_dir() / "p3dx-sh.yaml", tmp_path / "p3dx-sh.yaml")
    (tmp_path / "Rover.yaml").write_text(
        "kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 261.0\n")
    result = CliRunner().invoke(cli, ["--port", "sim://p3dx-sh?name=Rover&pace=0", "params", "show",
                                      "--robot", "--params-dir", str(tmp_path), "-o", "json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output[result.output.index("{"):])
    assert [f["role"] for f in data["files"]] == ["subclass", "name"]
    assert all(f["exists"] for f in data["files"])
    assert data["effective"]["General settings"]["RobotRadius"] == 261.0


@pytest.mark.skipif(os.name != "posix", reason="needs POSIX signals")
def test_ctrl_c_mid_session_sends_close_and_exits_130() -> None:
    import signal

    sim = subprocess.Popen([sys.executable, "-m", "p2cfg", "sim", "--listen", "127.0.0.1:0", "--trace"],
                           cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        assert sim.stdout is not None
        address = sim.stdout.readline().strip()
        client = subprocess.Popen(
            [sys.executable, "-m", "p2cfg", "--port", f"socket://{address}", "command", "--sips", "10000",
             "--wait", "60", "PULSE"],
            cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        deadline = time.monotonic() + 20
        assert client.stderr is not None
        # wait until the client is connected (stderr is line-buffered), then a little longer
        while time.monotonic() < deadline:
            line = client.stderr.readline()
            if "connected to" in line or not line:
                break
        time.sleep(0.3)  # let it watch a few SIPs; the assertion does not depend on this
        client.send_signal(signal.SIGINT)
        out, err = client.communicate(timeout=20)
        assert client.returncode == 130, err
        assert "interrupted" in err and "Traceback" not in err
    finally:
        sim.terminate()
        _, sim_err = sim.communicate(timeout=20)
        if sim.stdout is not None:
            sim.stdout.close()
    # the robot saw the session end with CLOSE: the last command it received
    received = [line for line in sim_err.splitlines() if "] > " in line]
    assert received and "] > CLOSE 1  [fa fb 06 02 3b 01 00 03 3b]" in received[-1]
