"""Every ``-o json`` prints exactly one JSON document on stdout, also when the command fails.

The document of a failed or refused run is ``{"ok": false, "error": {"code", "message",
"exit"[, "hint"]}}`` with ``exit`` equal to the process's exit status.  The list of commands
is taken from click, so a new command with ``-o`` must be added here.
"""

from __future__ import annotations

import json
import re
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

ROOT = Path(__file__).resolve().parents[2]
SIM = "sim://p3dx-sh?name=Rover&pace=0"


def _json_commands() -> list[str]:
    """Every command path ("robot push", "identify", ...) that has a ``-o/--output`` option."""
    found: list[str] = []

    def walk(cmd: click.Command, path: list[str]) -> None:
        if isinstance(cmd, click.Group):
            ctx = click.Context(cmd)
            for name in cmd.list_commands(ctx):
                sub = cmd.get_command(ctx, name)
                assert sub is not None
                walk(sub, [*path, name])
        elif any("-o" in p.opts for p in cmd.params if isinstance(p, click.Option)):
            found.append(" ".join(path))

    walk(cli, [])
    return sorted(found)


@pytest.fixture
def image(tmp_path: Path) -> Path:
    """A FLASH image pulled from the simulator, with RotVelMax above the robot's RotVelTop."""
    target = tmp_path / "Rover.flash.yaml"
    r = CliRunner().invoke(cli, ["--port", SIM, "robot", "pull", str(target)])
    assert r.exit_code == 0, r.output
    text = re.sub(r"(?m)^(  RotVelMax: *)\d+", r"\g<1>501", target.read_text())
    target.write_text(text)
    return target


def _failing(command: str, tmp: Path, image: Path) -> tuple[list[str], int, str]:
    """Arguments that make ``command`` fail, the exit status and the error code."""
    bad = tmp / "bad.yaml"
    bad.write_text("kind: robot-name\nname: [unclosed\n")
    garbage = tmp / "garbage.p"
    garbage.write_bytes(b"\x00\xff" * 20)
    refused = ["--port", "socket://127.0.0.1:1", "--timeout", "0.2"]
    cases: dict[str, tuple[list[str], int, str]] = {
        "identify": ([*refused, "identify"], 3, "port-open-error"),
        "lookup": (["lookup", "--class", "Pioneer", "--subclass", "no-such-subclass",
                    "--params-dir", str(tmp)], 1, "lookup-failed"),
        "params show": (["params", "show", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "params get": (["params", "get", str(ROOT / "params" / "p3dx-sh.yaml"), "NoSuchKey"], 1,
                       "setting-error"),
        "params diff": (["params", "diff", str(bad), str(tmp / "missing.yaml")], 1,
                        "param-file-error"),
        "params plot": (["params", "plot", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "validate": (["validate", str(bad)], 1, "invalid"),
        "aria import": (["aria", "import", str(garbage), "--to", str(tmp)], 1, "param-file-error"),
        "aria export": (["aria", "export", str(tmp / "missing.yaml"), "--to", str(tmp)], 1,
                        "param-file-error"),
        "robot show": ([*refused, "robot", "show"], 3, "port-open-error"),
        "robot pull": (["--port", SIM, "robot", "pull", str(image)], 1, "param-file-error"),
        "robot push": (["--port", SIM, "robot", "push", str(image)], 1, "refused-command"),
        "robot convert": (["robot", "convert", str(image), str(tmp / "x.flash.yaml")], 2,
                          "setting-error"),
        "name": (["name", "x" * 25, "--image", str(image), "--params-dir", str(tmp)], 1,
                 "setting-error"),
        "command": (["--port", SIM, "command", "TICKSMM", "0"], 1, "refused-command"),
        "fleet init": (["fleet", "init", str(tmp / "fleet.yaml")], 2, "setting-error"),
        "fleet status": (["fleet", "status", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "fleet pull": (["fleet", "pull", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "fleet audit": (["fleet", "audit", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "fleet push": (["fleet", "push", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "ros urdf": (["ros", "urdf", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "ros nav2": (["ros", "nav2", "p3dx-sh", "--out", str(bad)], 2, "write-refused"),
        "ros check": (["ros", "check", str(tmp / "missing.urdf"), "--params", "p3dx-sh"], 2,
                      "description-error"),
        "fleet doctor": (["fleet", "doctor", str(tmp / "missing.yaml")], 1, "param-file-error"),
        "doctor": (["--port", SIM + "&battery=10.4", "doctor"], 1, "unhealthy"),
        "calibrate": (["--port", SIM, "calibrate", "ticks", "--allow-motion", "--distance", "50"], 2,
                      "motion-setting-error"),  # review e9d1daf #39: a usage error
    }
    assert command in cases, f"add a failing case for 'p2cfg {command} -o json' to this test"
    return cases[command]


def _one_document(stdout: str) -> dict:
    doc = json.loads(stdout)  # raises on a second document or any other text
    assert isinstance(doc, dict)
    return doc


@pytest.mark.parametrize("command", _json_commands())
def test_failure_is_one_json_document(command: str, tmp_path: Path, image: Path) -> None:
    args, status, code = _failing(command, tmp_path, image)
    r = CliRunner().invoke(cli, [*args, "-o", "json"])
    assert r.exit_code == status, (r.stdout, r.stderr)
    doc = _one_document(r.stdout)
    assert doc["ok"] is False
    assert set(doc["error"]) - {"hint"} == {"code", "message", "exit"}
    assert (doc["error"]["code"], doc["error"]["exit"]) == (code, status), doc
    assert doc["error"]["message"]


@pytest.mark.parametrize("command", _json_commands())
def test_usage_error_is_one_json_document(command: str) -> None:
    r = CliRunner().invoke(cli, [*command.split(), "-o", "json", "--no-such-option"])
    assert r.exit_code == 2
    doc = _one_document(r.stdout)
    assert doc["ok"] is False
    assert (doc["error"]["code"], doc["error"]["exit"]) == ("usage", 2)
    assert "'--no-such-option'" in doc["error"]["message"]
    assert "Usage: p2cfg" in r.stderr


def test_usage_error_of_a_global_option_with_json() -> None:
    r = CliRunner().invoke(cli, ["--timeout", "x", "identify", "-o", "json"])
    assert r.exit_code == 2
    assert _one_document(r.stdout)["error"]["code"] == "usage"


def test_text_output_prints_no_json_on_failure() -> None:
    r = CliRunner().invoke(cli, ["params", "show", "/nonexistent/x.yaml"])
    assert r.exit_code == 1 and r.stdout == ""


def test_unverified_push_is_one_document_with_an_error_object(tmp_path: Path) -> None:
    target = tmp_path / "r.flash.yaml"
    assert CliRunner().invoke(cli, ["--port", SIM, "robot", "pull", str(target)]).exit_code == 0
    target.write_text(re.sub(r"(?m)^(  TransVelMax: *)\d+", r"\g<1>900", target.read_text()))
    r = CliRunner().invoke(cli, ["--port", SIM + "&fault=ignore:6", "robot", "push", str(target),
                                 "-o", "json"])
    assert r.exit_code == 1
    doc = _one_document(r.stdout)
    assert doc["ok"] is False
    assert doc["error"] == {"code": "refused", "message": "push incomplete: refused by the robot "
                            "(the read-back differs): TransVelMax", "exit": 1}


def test_pull_to_stdout_with_json_is_a_usage_error() -> None:
    r = CliRunner().invoke(cli, ["--port", SIM, "robot", "pull", "-", "-o", "json"])
    assert r.exit_code == 2
    assert _one_document(r.stdout)["error"]["code"] == "usage"


def test_each_failed_file_of_aria_import_has_the_same_error_object(tmp_path: Path) -> None:
    garbage = tmp_path / "garbage.p"
    garbage.write_bytes(b"\x00\xff" * 20)
    r = CliRunner().invoke(cli, ["aria", "import", str(garbage), "--to", str(tmp_path), "-o", "json"])
    doc = _one_document(r.stdout)
    (entry,) = doc["files"]
    assert set(entry["error"]) - {"hint"} == {"code", "message", "exit"}
    assert entry["error"]["code"] == doc["error"]["code"] == "param-file-error"
