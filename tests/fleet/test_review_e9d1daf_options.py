"""Review e9d1daf, issue 21 classes 6 and 7 for fleets: the option the user typed wins, a fleet
file's paths are relative to it, a bad port is one robot's failure, one meaning per word."""

from __future__ import annotations

import json
import re
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli

SIM = "sim://p3dx-sh?pace=0"


def _fleet(path: Path, robots: list[tuple[str, str]], defaults: str = "simulator: true") -> Path:
    lines = ["kind: fleet", "defaults: {" + defaults + "}", "robots:"]
    for name, port in robots:
        lines += [f"  - name: {name}", f'    port: "{port}"']
    path.write_text("\n".join(lines) + "\n")
    return path


def _invoke(*args: str) -> object:
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


def _states(doc: dict) -> dict[str, str]:
    return {r["name"]: r["state"] for r in doc["robots"]}


def test_review_20_validate_rejects_a_malformed_port_and_the_run_reports_only_that_robot(
        tmp_path: Path) -> None:
    fleet = _fleet(tmp_path / "bad.yaml", [("Rover", f"{SIM}&name=Rover"),
                                           ("Broken", "127.0.0.1:99999"),
                                           ("Nomodel", "sim://nosuchmodel?name=Nomodel")])
    checked = _invoke("validate", str(fleet))
    assert checked.exit_code == 1
    assert (f"{fleet}:7:11: robots[1].port: socket://127.0.0.1:99999: expected socket://HOST:PORT "
            "with a port 1..65535") in checked.stdout
    assert f"{fleet}:9:11: robots[2].port: cannot open sim://nosuchmodel?name=Nomodel: " in checked.stdout
    result = _invoke("fleet", "status", str(fleet), "-o", "json")
    assert result.exit_code == 1, result.output
    doc = json.loads(result.stdout)
    assert _states(doc) == {"Rover": "ok", "Broken": "invalid", "Nomodel": "invalid"}
    assert doc["robots"][1]["error"]["message"] == (
        "socket://127.0.0.1:99999: expected socket://HOST:PORT with a port 1..65535")


def test_review_21_a_sim_flash_file_is_relative_to_the_fleet_file(tmp_path: Path,
                                                                    monkeypatch) -> None:
    lab = tmp_path / "simflash"
    lab.mkdir()
    assert _invoke("--port", f"{SIM}&name=Aflash", "robot", "pull", str(lab / "a.flash.yaml")).exit_code == 0
    _fleet(lab / "fleet.yaml", [("Aflash", "sim://p3dx-sh?pace=0&flash=a.flash.yaml")])
    monkeypatch.chdir(tmp_path)  # not the fleet file's directory
    assert _invoke("validate", "simflash/fleet.yaml").exit_code == 0
    result = _invoke("fleet", "status", "simflash/fleet.yaml", "-o", "json")
    assert result.exit_code == 0, result.output
    doc = json.loads(result.stdout)
    assert _states(doc) == {"Aflash": "ok"}
    assert doc["robots"][0]["port"] == "sim://p3dx-sh?pace=0&flash=a.flash.yaml"  # as written


def test_review_25_the_typed_timeout_beats_the_fleet_files(tmp_path: Path) -> None:
    fleet = _fleet(tmp_path / "to.yaml", [("Quiet", "sim://p3dx-sh?fault=silent&clock=virtual")],
                   defaults="simulator: true, timeout: 15")
    typed = _invoke("--timeout", "1", "fleet", "status", str(fleet), "-o", "json")
    assert typed.exit_code == 3
    assert " in 1 s; " in json.loads(typed.stdout)["robots"][0]["error"]["message"]
    untyped = _invoke("fleet", "status", str(fleet), "-o", "json")
    assert " in 15 s; " in json.loads(untyped.stdout)["robots"][0]["error"]["message"]


def test_review_25_settings_take_the_typed_options_over_the_robots() -> None:
    from p2cfg.fleet.model import FleetRobot
    from p2cfg.fleet.ops import Settings

    robot = FleetRobot("R", "sim://", Path("R.flash.yaml"), timeout=15, baud=19200)
    assert Settings(timeout=5.0).timeout_for(robot) == 15
    assert Settings(timeout=5.0, baud_rates=[9600]).baud_rates_for(robot) == [19200]
    typed = Settings(timeout=2.0, baud_rates=[9600], typed=frozenset({"timeout", "baud"}))
    assert typed.timeout_for(robot) == 2.0 and typed.baud_rates_for(robot) == [9600]


def _flash_only_image(tmp_path: Path) -> Path:
    image = tmp_path / "images" / "Rover.flash.yaml"
    image.parent.mkdir()
    assert _invoke("--port", f"{SIM}&name=Rover", "robot", "pull", str(image)).exit_code == 0
    image.write_text(re.sub(r"(?m)^(  StallVal: *)\d+", r"\g<1>350", image.read_text()))
    return image


def test_review_27_fleet_push_names_a_flash_only_difference(tmp_path: Path) -> None:
    _flash_only_image(tmp_path)
    fleet = _fleet(tmp_path / "fleet.yaml", [("Rover", f"{SIM}&name=Rover")])
    for extra in ([], ["--dry-run"]):
        result = _invoke("fleet", "push", str(fleet), *extra, "-o", "json")
        assert result.exit_code == 1
        doc = json.loads(result.stdout)
        assert _states(doc) == {"Rover": "flash-only"}
        assert doc["error"]["message"] == "1 of 1 robots: Rover flash-only"
        problem = doc["robots"][0]["problems"][-1]
        assert "not verified" not in problem and "StallVal" in problem
        assert problem.startswith("dry run, nothing sent" if extra else "push incomplete: flash-only")


def test_review_32_fleet_init_takes_the_fleet_file_as_argument_and_o_json_as_format(
        tmp_path: Path, monkeypatch) -> None:
    monkeypatch.chdir(tmp_path)
    result = _invoke("fleet", "init", "fleet.yaml", "--port", f"{SIM}&name=Rover", "-o", "json")
    assert result.exit_code == 0, result.output
    assert json.loads(result.stdout)["written"] is True
    assert Path("fleet.yaml").exists() and not Path("json").exists()
    old = _invoke("fleet", "init", "--port", f"{SIM}&name=Rover", "-o", "old.yaml")
    assert old.exit_code == 0
    assert "-o FILE is deprecated" in old.stderr and Path("old.yaml").exists()


def test_review_39_fleet_init_without_ports_or_file_is_a_usage_error(tmp_path: Path) -> None:
    none = _invoke("fleet", "init", str(tmp_path / "f.yaml"), "-o", "json")
    assert none.exit_code == 2
    assert json.loads(none.stdout)["error"]["message"] == "no ports given"
    assert _invoke("fleet", "init", "--port", SIM).exit_code == 2  # no FLEET


def test_review_41_fleet_init_refuses_a_params_dir_that_does_not_exist(tmp_path: Path) -> None:
    out = tmp_path / "f.yaml"
    result = _invoke("fleet", "init", str(out), "--port", f"{SIM}&name=R", "--params",
                     str(tmp_path / "params"))
    assert result.exit_code == 2
    assert "the params directory does not exist" in result.stderr and not out.exists()


def test_review_41_an_empty_params_dir_means_built_in_defaults(tmp_path: Path) -> None:
    (tmp_path / "params").mkdir()
    _invoke("--port", f"{SIM}&name=Rover", "robot", "pull", str(tmp_path / "images" / "Rover.flash.yaml"))
    fleet = _fleet(tmp_path / "fleet.yaml", [("Rover", f"{SIM}&name=Rover")],
                   defaults="simulator: true, params: params")
    result = _invoke("fleet", "audit", str(fleet))
    assert "type file alone" not in result.stdout
    assert "ARIA will use its built-in defaults (there is no type file either)" in result.stdout


def test_review_42_audit_github_annotates_an_invalid_fleet_file(tmp_path: Path) -> None:
    bad = tmp_path / "fleet.yaml"
    bad.write_text("kind: fleet\nrobots:\n  - name: A\n    porrt: x\n")
    result = _invoke("fleet", "audit", str(bad), "--format", "github")
    assert result.exit_code == 1
    assert result.stdout.startswith(f"::error file={bad},line=3,col=5::robots[0]: missing required key port")


def test_review_49_error_codes_keep_acronyms_whole() -> None:
    from p2cfg.errors import LinkTimeout, P2cfgError, PortURLError

    assert [e("x").code for e in (PortURLError, LinkTimeout, P2cfgError)] == [
        "port-url-error", "link-timeout", "p2cfg-error"]


def test_review_52_interrupted_note_names_only_robots_not_reached() -> None:
    from types import SimpleNamespace

    from p2cfg.cli.fleet import interrupted_note

    done = [SimpleNamespace(state="written")] * 8
    assert interrupted_note(done).endswith("; every robot had been reached")
    assert "not-started" not in interrupted_note(done)
    some = done[:6] + [SimpleNamespace(state="not-started")] * 2
    assert interrupted_note(some).endswith("; 2 robots not reached (listed as not-started)")
