"""The fleet file: its schema through `p2cfg validate`, loading, and `p2cfg fleet init`."""

from __future__ import annotations

import json
import os
from pathlib import Path

import pytest

from p2cfg.errors import ParamFileError
from p2cfg.fleet import load_fleet

GOOD = """\
kind: fleet
defaults: {params: params/}
robots:
  - name: Rover
    port: socket://10.0.0.5:8101
    image: images/Rover.flash.yaml
  - name: Scout
    port: /dev/ttyUSB0
    baud: 9600
    timeout: 2
"""


def test_the_issue_shape_validates_and_loads(tmp_path: Path, run) -> None:
    path = tmp_path / "fleet.yaml"
    path.write_text(GOOD)
    result = run("validate", str(path))
    assert result.exit_code == 0 and result.output == "ok: 1 file valid\n"
    fleet = load_fleet(path)
    rover, scout = fleet.robots
    assert (rover.name, rover.port, rover.image, rover.params) == (
        "Rover", "socket://10.0.0.5:8101", tmp_path / "images/Rover.flash.yaml", tmp_path / "params")
    assert scout.image == tmp_path / "images" / "Scout.flash.yaml"  # the default beside the file
    assert (scout.baud_rates(None), scout.timeout, rover.baud_rates([38400])) == ([9600], 2, [38400])
    assert (rover.line, scout.line) == (4, 7)


def test_duplicates_and_bad_values_are_reported_by_validate(tmp_path: Path, run) -> None:
    path = tmp_path / "fleet.yaml"
    path.write_text("kind: fleet\nrobots:\n  - name: Rover\n    port: socket://h:1\n"
                    "  - name: Rover\n    port: h:1\n  - name: ' x'\n    port: p\n    colour: red\n")
    result = run("validate", str(path))
    assert result.exit_code == 1
    lines = result.output.splitlines()
    assert lines[0] == (f"{path}:5:11: robots[1].name: a second robot with the name 'Rover'; the "
                        "first is on line 3")
    assert lines[1] == (f"{path}:6:11: robots[1].port: a second robot with the port 'h:1'; the first "
                        "is on line 4")
    assert any("robots[2]" in line and "colour" in line for line in lines)
    assert lines[-1].startswith("4 problems in 1 file")
    with pytest.raises(ParamFileError, match=r"fleet.yaml:5:11: robots\[1\].name: a second robot"):
        load_fleet(path)


def test_load_refuses_other_kinds_and_missing_files(tmp_path: Path) -> None:
    other = tmp_path / "x.yaml"
    other.write_text("kind: robot-name\nname: Rover\n")
    with pytest.raises(ParamFileError, match="not a fleet file"):
        load_fleet(other)
    with pytest.raises(ParamFileError, match="no such fleet file"):
        load_fleet(tmp_path / "none.yaml")


def test_fleet_errors_as_one_json_document(tmp_path: Path, run) -> None:
    result = run("fleet", "status", str(tmp_path / "none.yaml"), "-o", "json")
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    assert doc["ok"] is False and "no such fleet file" in doc["error"]["message"]
    assert (doc["error"]["code"], doc["error"]["exit"]) == ("param-file-error", 1)


def test_init_writes_the_fleet_file_and_reports_unreachable_ports(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory({"Rover": ("p3dx-sh", "", None), "Amy": ("amigo-sh", "", None)})
    dead = "socket://127.0.0.1:9"  # discard port: nothing listens
    out = tmp_path / "lab" / "fleet.yaml"
    out.parent.mkdir()
    (tmp_path / "params").mkdir()
    result = run("fleet", "init", str(out), "--port", lab.ports["Rover"], "--port", lab.ports["Amy"],
                 "--port", dead, "--params", str(tmp_path / "params"))
    assert result.exit_code == 3, result.output
    lines = result.stdout.splitlines()
    assert lines[0] == f"{lab.ports['Rover']}: Rover (Pioneer p3dx-sh) simulator"
    assert lines[1] == f"{lab.ports['Amy']}: Amy (Pioneer amigo-sh) simulator"
    assert lines[2].startswith(f"{dead}: unreachable: cannot open {dead}")
    assert lines[3] == "wrote " + str(out) + ": 2 robots"
    assert out.read_text() == f"""\
# p2cfg fleet: the robots 'p2cfg fleet status|pull|audit|push' work on
kind: fleet
version: 1
defaults: {{params: "../params"}}
robots:
  - name: Rover
    port: "{lab.ports['Rover']}"
    class: Pioneer
    subclass: p3dx-sh
    serial: SIM0001
    simulator: true
    image: images/Rover.flash.yaml
  - name: Amy
    port: "{lab.ports['Amy']}"
    class: Pioneer
    subclass: amigo-sh
    serial: SIM0002
    simulator: true
    image: images/Amy.flash.yaml
"""
    assert run("validate", str(out)).exit_code == 0
    again = run("fleet", "init", str(out), "--port", lab.ports["Rover"])
    assert again.exit_code == 1 and "already exists; not overwriting it" in again.stderr


def test_init_port_range_and_name_clash(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory({"A": ("p3dx-sh", "", "Twin"), "B": ("p3dx-sh", "", "Twin")})
    out = tmp_path / "fleet.yaml"
    result = run("fleet", "init", str(out), "--port", lab.ports["A"], "--port", lab.ports["B"],
                 "-o", "json")
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    assert doc["written"] is False and "two robots call themselves 'Twin'" in doc["problems"][0]
    assert not out.exists()
    bad = run("fleet", "init", str(out), "--port-range", "socket://h:9-3")
    assert bad.exit_code == 2 and "is not a port range" not in bad.stderr and "low to high" in bad.stderr


def test_expand_ports() -> None:
    from p2cfg.fleet.ops import expand_ports

    assert expand_ports(["h:1", "socket://h:1"], ["h:2-3", "rfc2217://x:5-5"]) == [
        "socket://h:1", "socket://h:2", "socket://h:3", "rfc2217://x:5"]


def test_pull_refuses_a_read_only_or_odd_target(tmp_path: Path) -> None:
    """write_file writes fleet files (fleet init): the target named as one (the write guard)."""
    from p2cfg.fleet.ops import write_file

    target = tmp_path / "ro.yaml"
    old = "kind: fleet\nrobots: []\n"  # a fleet file (a YAML file of no kind is never replaced)
    target.write_text(old)
    os.chmod(target, 0o444)
    with pytest.raises(ParamFileError, match="read-only"):
        write_file(target, "new\n")
    assert target.read_text() == old
    write_file(target, "new\n", force=True)
    assert target.read_text() == "new\n"
    fifo = tmp_path / "fifo.yaml"
    os.mkfifo(fifo)
    with pytest.raises(ParamFileError, match="not a regular file"):
        write_file(fifo, "x\n")
