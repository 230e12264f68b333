"""``p2cfg fleet doctor``: every robot concurrently, one table, the fleet's exit codes."""

from __future__ import annotations

import json
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli


def fleet_file(tmp_path: Path, robots: dict[str, str]) -> Path:
    lines = ["kind: fleet", "defaults: {simulator: true}", "robots:"]
    for name, port in robots.items():
        lines += [f"  - name: {name}", f"    port: \"{port}\""]
    path = tmp_path / "fleet.yaml"
    path.write_text("\n".join(lines) + "\n")
    return path


def sim(name: str, extra: str = "") -> str:
    return f"sim://p3dx-sh?name={name}&clock=virtual{extra}"


def test_one_table_and_exit_1_when_a_check_fails(tmp_path: Path) -> None:
    path = fleet_file(tmp_path, {"Rover": sim("Rover"), "Weak": sim("Weak", "&ShutdownVoltage=140")})
    result = CliRunner().invoke(cli, ["fleet", "doctor", str(path), "--seconds", "1"])
    assert result.exit_code == 1, result.output
    lines = result.stdout.splitlines()
    assert lines[0].split() == ["robot", "state", "link", "battery", "motors", "estop", "stall",
                                "bumpers", "sonar", "gyro", "temperature", "faults", "config"]
    assert lines[1].split() == ["Rover", "ok", "ok", "ok", "ok", "ok", "ok", "ok", "ok", "ok", "-",
                                "ok", "ok"]
    assert lines[2].split()[:4] == ["Weak", "fail", "ok", "FAIL"]
    assert "  battery: fail: 13.0 V: at or below the shutdown voltage 14.0 V" in lines
    assert lines[-1] == "2 robots: 1 ok, 1 fail"


def test_an_unreachable_robot_exits_3_and_the_others_are_checked(tmp_path: Path) -> None:
    path = fleet_file(tmp_path, {"Rover": sim("Rover"), "Gone": "socket://127.0.0.1:1"})
    result = CliRunner().invoke(cli, ["--timeout", "1", "fleet", "doctor", str(path), "-o", "json"])
    assert result.exit_code == 3, result.output
    doc = json.loads(result.stdout)
    assert doc["ok"] is False and doc["error"]["code"] == "unreachable"
    states = {r["name"]: r["state"] for r in doc["robots"]}
    assert states == {"Rover": "ok", "Gone": "unreachable"}
    rover = doc["robots"][0]["doctor"]
    assert rover["ok"] is True and [c["name"] for c in rover["checks"]][0] == "link"


def test_all_healthy_exits_0(tmp_path: Path) -> None:
    path = fleet_file(tmp_path, {f"R{i}": sim(f"R{i}") for i in range(4)})
    result = CliRunner().invoke(cli, ["fleet", "doctor", str(path), "-s", "1"])
    assert result.exit_code == 0, result.output
    assert result.stdout.splitlines()[-1] == "4 robots: 4 ok"
