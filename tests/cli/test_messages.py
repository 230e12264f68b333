"""Messages that used to mislead, each with its exact text now."""

from __future__ import annotations

import shutil
import socket
import threading
from collections.abc import Iterator
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

ROOT = Path(__file__).resolve().parents[2]
SIM_HINT = ("  hint: check the sim:// URL: sim://MODEL?name=NAME&flash=FILE&fault=SPEC... "
            "('p2cfg sim --help' and the README list models, options and faults)\n")


def run(*args: str) -> object:
    return CliRunner().invoke(cli, list(args))


def test_a_port_out_of_range_is_a_usage_error_without_pyserial_internals() -> None:
    r = run("--port", "127.0.0.1:99999", "identify")
    assert r.exit_code == 2
    assert r.stderr == ("p2cfg: error: socket://127.0.0.1:99999: expected socket://HOST:PORT with a "
                        "port 1..65535\n  hint: for example socket://127.0.0.1:8101 (or just "
                        "127.0.0.1:8101)\n")


def test_dns_failure_is_not_a_missing_adapter() -> None:
    r = run("--port", "socket://no-such-host.invalid:8101", "--timeout", "2", "identify")
    assert r.exit_code == 3
    assert "adapter" not in r.stderr
    assert r.stderr.endswith("  hint: the host name cannot be resolved: check its spelling, or give "
                             "its IP address\n")


def test_a_directory_is_not_a_missing_adapter(tmp_path: Path) -> None:
    r = run("--port", str(tmp_path), "identify")
    assert r.exit_code == 3
    assert r.stderr == (f"p2cfg: error: cannot open {tmp_path}: Is a directory\n  hint: that is a "
                        "directory: give the robot's serial device (/dev/ttyUSB0, /dev/ttyS0, COM3)\n")


@pytest.mark.parametrize("url,message", [
    ("sim://p3dx-sh?flash=/nonexistent/R.flash.yaml",
     "cannot open sim://p3dx-sh?flash=/nonexistent/R.flash.yaml: /nonexistent/R.flash.yaml: cannot "
     "read: No such file or directory"),
    ("sim://p3dx-sh?bogus=1", "cannot open sim://p3dx-sh?bogus=1: unknown CONFIG field 'bogus'"),
])
def test_a_malformed_sim_url_is_a_usage_error(url: str, message: str) -> None:
    r = run("--port", url, "identify")
    assert r.exit_code == 2
    assert r.stderr == f"p2cfg: error: {message}\n" + SIM_HINT


@pytest.fixture
def chatter() -> Iterator[int]:
    """A TCP server that answers every connection with bytes that are not P2OS packets."""
    sock = socket.socket()
    sock.bind(("127.0.0.1", 0))
    sock.listen(4)
    sock.settimeout(0.1)
    stop = threading.Event()

    def serve() -> None:
        while not stop.is_set():
            try:
                conn, _ = sock.accept()
            except TimeoutError:
                continue
            with conn:
                conn.settimeout(0.05)
                while not stop.is_set():
                    try:
                        if conn.recv(100) == b"":
                            break
                        conn.sendall(b"HTTP/1.0 400 Bad Request\r\n\r\n")
                    except TimeoutError:
                        continue
                    except OSError:
                        break

    t = threading.Thread(target=serve, daemon=True)
    t.start()
    yield sock.getsockname()[1]
    stop.set()
    t.join(5)
    sock.close()


def test_tcp_garbage_gets_no_baud_rate_hint(chatter: int) -> None:
    r = run("--port", f"127.0.0.1:{chatter}", "--timeout", "1", "identify")
    assert r.exit_code == 3
    assert "baud-rate mismatch" not in r.stderr and "--baud" not in r.stderr
    assert r.stderr.endswith(
        "  hint: bytes arrived but no P2OS packets: a TCP link has no baud rate, so something other "
        "than a robot answers there; check the host and port (MobileSim/AMRISim listen on 8101)\n")


def test_push_with_nothing_to_send_says_so(tmp_path: Path) -> None:
    f = tmp_path / "Rover.yaml"
    f.write_text("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 260.0\n")
    r = run("--port", "sim://p3dx-sh?name=Rover&pace=0", "robot", "push", str(f))
    assert r.exit_code == 0
    assert r.stdout.splitlines()[-1] == ("nothing to push: the file sets none of the CONFIG values "
                                         "this robot reports.")


def test_validation_explains_what_aria_strings_may_hold(tmp_path: Path) -> None:
    f = tmp_path / "Rover.yaml"
    f.write_text("kind: robot-name\nname: Rover\nLaser parameters:\n  LaserPort: 'a;b'\n")
    r = run("validate", str(f))
    assert r.exit_code == 1
    assert r.stdout.splitlines()[0] == (
        f"{f}:4:14: Laser parameters.LaserPort: 'a;b' is not allowed here: an ARIA string holds "
        "printable ASCII only, without ';', '#' or line breaks (ARIA reads them as the start of a "
        "comment or the end of the line), leading, trailing or doubled spaces, or a backslash "
        "before a space (ARIA's reader would change them)")
    assert "(?!" not in r.stdout


@pytest.mark.parametrize("assignment,message", [
    ("RobotRadius=abc", "General settings.RobotRadius: 'abc' is not a number"),
    ("SonarNum=abc", "Sonar parameters.SonarNum: 'abc' is not an integer"),
])
def test_params_set_names_the_type_in_words(tmp_path: Path, assignment: str, message: str) -> None:
    f = tmp_path / "p3dx-sh.yaml"
    shutil.copy(ROOT / "params" / "p3dx-sh.yaml", f)
    r = run("params", "set", str(f), assignment)
    assert r.exit_code == 1
    assert r.stderr == f"p2cfg: error: {message}\n"


@pytest.mark.parametrize("argv,option,sub", [
    (["identify", "--port", "X"], "--port", "identify"),
    (["robot", "push", "F", "--timeout", "3"], "--timeout", "robot push"),
])
def test_a_global_option_after_the_command_says_where_it_goes(argv: list[str], option: str,
                                                              sub: str) -> None:
    r = run(*argv)
    assert r.exit_code == 2
    assert r.stderr.endswith(
        f"Error: No such option '{option}' for '{sub}': {option} is a global option and goes "
        f"before the command: p2cfg {option} ... {sub} ...\n")
