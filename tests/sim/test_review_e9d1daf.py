"""Simulator problems of the hostile review of e9d1daf: the previous review's #23 (baud rates) and
#26 (an image of another model), and #38 (--truth) and #51 (--count names and ports)."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
import serial
from click.testing import CliRunner

from p2cfg.cli import cli
from p2cfg.errors import ArgumentError, SettingError
from p2cfg.protocol import Connection, Role, SendCommand
from p2cfg.sim.robot import SimRobot
from p2cfg.sim.server import ServerThread, SimServer

ROOT = Path(__file__).resolve().parents[2]
TUNED = ROOT / "tests/data/rop/p3at-tuned.rop"  # Name Pioneer3AT, SubType p3atiw-sh


def run(*args: str) -> object:
    return CliRunner().invoke(cli, list(args))


@pytest.mark.parametrize("spec", ["baud:1234", "baud:12345", "baud:230400"])
def test_review_old23_a_baud_fault_the_protocol_never_uses_is_refused(spec: str) -> None:
    rate = spec.split(":")[1]
    with pytest.raises(SettingError, match=f"fault baud: {rate} is not a controller baud rate"):
        SimRobot(faults=spec)
    r = run("sim", "--pty", "--fault", spec)
    assert r.exit_code == 1
    assert r.stderr == (f"p2cfg: error: fault baud: {rate} is not a controller baud rate "
                        "(9600, 19200, 38400, 57600, 115200)\n")
    r = run("--port", f"sim://p3dx-sh?fault={spec}", "identify")
    assert r.exit_code == 2 and "is not a controller baud rate" in r.stderr


def test_review_old23_a_client_at_a_custom_rate_is_not_understood_by_a_pty_sim() -> None:
    """Old #23: `--baud 12345` connected to a pty sim listening at 38400 (a rate without a
    termios B constant read as 'unknown', so nothing was garbled)."""
    robot = SimRobot(faults="baud:38400")
    server = SimServer()
    path = server.add_pty(robot)
    with ServerThread(server):
        with serial.Serial(path, 12345, timeout=0.3) as port:
            conn = Connection(Role.HOST)
            port.write(conn.send(SendCommand(0)))
            assert port.read(6) != b"\xfa\xfb\x03\x00\x00\x00"
            port.baudrate = 38400
            port.reset_input_buffer()
            port.write(conn.send(SendCommand(0)))
            assert port.read(6) == b"\xfa\xfb\x03\x00\x00\x00"


def test_review_old26_an_image_of_another_model_is_refused() -> None:
    with pytest.raises(ArgumentError, match="is a p3atiw-sh image .its SubType., but the model asked "
                                            "for is amigo-sh"):
        SimRobot("amigo-sh", flash=str(TUNED))
    assert SimRobot(flash=str(TUNED)).spec.subclass == "p3atiw-sh"  # no model: the image's
    assert SimRobot("P3ATIW-SH", flash=str(TUNED)).identity.subclass == "p3atiw-sh"


def test_review_old26_cli_and_url_refuse_an_image_of_another_model(tmp_path: Path) -> None:
    rop = tmp_path / "bender.rop"
    shutil.copy(TUNED, rop)
    r = run("sim", "--flash", str(rop), "--model", "amigo-sh")
    assert r.exit_code == 2
    assert r.stderr == (f"p2cfg: error: {rop} is a p3atiw-sh image (its SubType), but the model asked for "
                        "is amigo-sh\n  hint: ask for model p3atiw-sh (sim://p3atiw-sh?flash=FILE, sim "
                        "--model p3atiw-sh), or leave the model out to boot the image's own\n")
    r = run("--port", f"sim://p3dx-sh?flash={rop}", "identify")
    assert r.exit_code == 2 and "is a p3atiw-sh image (its SubType), but the model asked for is p3dx-sh" in r.stderr
    r = run("--port", f"sim://?flash={rop}&pace=0", "identify", "-o", "json")
    assert r.exit_code == 0 and '"subclass": "p3atiw-sh"' in r.stdout


def test_review_old26_show_diff_warns_about_another_subclass(tmp_path: Path) -> None:
    r = run("--port", "sim://p3at-sh?pace=0", "robot", "show", "--diff", str(TUNED), "-o", "json")
    assert r.exit_code == 0
    warning = (f"{TUNED} is for a p3atiw-sh, this robot is a p3at-sh: its values may not suit this robot "
               "(robot push refuses it without --force)")
    assert f"warning: {warning}\n" in r.stderr
    assert f'"warnings": [\n    "{warning}"\n  ]' in r.stdout
    r = run("--port", f"sim://p3atiw-sh?pace=0&flash={TUNED}", "robot", "show", "--diff", str(TUNED))
    assert r.exit_code == 0 and "warning" not in r.stderr


def test_review_38_truth_file_that_cannot_be_written_is_an_error_at_start(tmp_path: Path) -> None:
    where = tmp_path / "nonexistent" / "t.jsonl"
    r = run("sim", "--truth", str(where))
    assert r.exit_code == 1
    assert r.stderr == (f"p2cfg: error: truth file {where} cannot be written: No such file or directory\n"
                        "  hint: give a path in a directory that exists and that you may write\n")
    r = run("--port", f"sim://p3dx-sh?truth={where}", "identify")
    assert r.exit_code == 2 and f"truth file {where} cannot be written" in r.stderr
    fresh = tmp_path / "t.jsonl"
    SimRobot(truth=str(fresh))
    assert not fresh.exists()  # checked, not created: trackers wait for the first pose


def test_review_51_count_names_robots_after_the_flash_file() -> None:
    from p2cfg.cli.sim import _make_robots

    def names(name: str | None, flash: str | None) -> list[str]:
        robots = _make_robots(None, 3, name=name, flash=flash, faults=[], seed=0, trace=None,
                              keep_working=False, physics=None, truth=None)
        return [r.identity.name for r in robots]

    assert names(None, str(TUNED)) == ["Pioneer3AT-1", "Pioneer3AT-2", "Pioneer3AT-3"]
    assert names("Rover", str(TUNED)) == ["Rover-1", "Rover-2", "Rover-3"]
    assert names(None, None) == ["p2cfg-sim-1", "p2cfg-sim-2", "p2cfg-sim-3"]


def test_review_51_count_on_port_0_serves_consecutive_ports() -> None:
    with SimServer() as server:
        bound = server.add_tcp_block([SimRobot(), SimRobot(), SimRobot()], "127.0.0.1", 0)
    ports = [p for _, p in bound]
    assert ports == [ports[0], ports[0] + 1, ports[0] + 2]
