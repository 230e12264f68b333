"""Review e9d1daf: fleet pull keeps what the old image held, or refuses and leaves it alone."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli

DATA = Path(__file__).resolve().parents[1] / "data" / "rop"


def run(*args: str):
    return CliRunner().invoke(cli, ["--timeout", "3", *args], catch_exceptions=False)


def _fleet(tmp_path: Path, image: str, port: str = "sim://p3at-sh?name=Rover&pace=0") -> Path:
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("kind: fleet\ndefaults: {simulator: true}\nrobots:\n  - name: Rover\n"
                     f"    port: \"{port}\"\n    image: {image}\n")
    return fleet


def _rover_rop(tmp_path: Path, name: str = "p3at-factory.rop") -> Path:
    rop = tmp_path / "images" / "Rover.rop"
    rop.parent.mkdir(exist_ok=True)
    # the simulator's name and serial: this robot's file (a serial that differs is another's)
    rop.write_text((DATA / name).read_text().replace("Name Pioneer3AT ", "Name Rover      ")
                   .replace("SerNum 3AT0412 ", "SerNum SIM0001 "))
    return rop


def _pull(fleet: Path) -> tuple[int, dict]:
    result = run("fleet", "pull", str(fleet), "-o", "json")
    return result.exit_code, json.loads(result.output)["robots"][0]


def test_review_03_a_rop_with_one_bad_byte_is_refused_and_left_alone(tmp_path):
    rop = _rover_rop(tmp_path)
    rop.write_bytes(rop.read_bytes().replace(b"FreeSpace 0 ", "FreeSpace 0 é".encode()))
    before = rop.read_bytes()
    code, robot = _pull(_fleet(tmp_path, "images/Rover.rop"))
    assert code == 1 and robot["state"] == "invalid"
    assert ".rop files are printable ASCII: the .rop there does not read" in robot["error"]["message"]
    assert "left as it is" in robot["error"]["message"]
    assert rop.read_bytes() == before


def test_review_03_a_rop_keeps_its_flash_only_keys_and_crlf(tmp_path):
    rop = _rover_rop(tmp_path)
    raw = rop.read_bytes().replace(b"\n", b"\r\n").replace(b"Ticks/mm 164 ", b"Ticks/mm 99  ")
    rop.write_bytes(b"; our lab's P3-AT\r\n" + raw)  # a comment line (a warning, kept)
    before = rop.read_bytes()
    code, robot = _pull(_fleet(tmp_path, "images/Rover.rop"))
    assert code == 0 and robot["state"] == "updated", robot
    after = rop.read_bytes()
    assert after.count(b"\n") == after.count(b"\r\n") == before.count(b"\n")
    changed = [(a, b) for a, b in zip(before.split(b"\n"), after.split(b"\n"), strict=True) if a != b]
    tail = b"; range [0, 200],  Ticks/mm (max 200)\r"  # the ';' stays in column 26
    assert (b"Ticks/mm 99".ljust(25) + tail, b"Ticks/mm 128".ljust(25) + tail) in changed
    assert all(not a.startswith((b"Home1", b"Sonar1", b"BattConv")) for a, _b in changed)
    assert after.startswith(b"; our lab's P3-AT\r\n")


def test_review_16_fleet_pull_says_which_robot_values_a_rop_cannot_hold(tmp_path):
    _rover_rop(tmp_path)
    code, robot = _pull(_fleet(tmp_path, "images/Rover.rop"))
    assert code == 0 and robot["state"] == "updated"
    assert ("not the robot's values: gyroCW: the robot reported GyroCW 0: 0 is outside range "
            "[1, 2000]; the file keeps 940 (fleet audit will report it)") in robot["problems"]


def test_review_04_fleet_pull_keeps_the_rop_section_of_a_converted_image(tmp_path):
    factory = _rover_rop(tmp_path)
    image = tmp_path / "images" / "Rover.flash.yaml"
    assert run("robot", "convert", str(factory), str(image)).exit_code == 0
    factory.unlink()
    before = image.read_text()
    code, robot = _pull(_fleet(tmp_path, "images/Rover.flash.yaml"))
    assert code == 0 and robot["state"] == "updated", robot
    after = image.read_text()
    rop_part = before[before.index("rop:"):]
    assert after.endswith(rop_part) and "Home1" in rop_part
    assert any(p.startswith("kept from the image there: its rop: section") for p in robot["problems"])
    back = tmp_path / "back.rop"
    assert run("robot", "convert", str(image), str(back)).exit_code == 0
    assert "Home1 " in back.read_text() and "Ticks/mm 128 " in back.read_text()
    # re-attack: a second pull of the same robot changes nothing, so it writes nothing (it
    # rewrote the date every time: every pull showed in git)
    pulled = image.read_bytes()
    code, robot = _pull(_fleet(tmp_path, "images/Rover.flash.yaml"))
    assert code == 0 and robot["state"] == "unchanged", robot
    assert image.read_bytes() == pulled


def test_review_04_an_image_that_does_not_read_is_refused_and_left_alone(tmp_path):
    image = tmp_path / "images" / "Rover.flash.yaml"
    image.parent.mkdir()
    image.write_text("kind: flash-image\nversion: 1\nflash:\n  Name: Rover\n  TicksMM: [\n")
    before = image.read_bytes()
    code, robot = _pull(_fleet(tmp_path, "images/Rover.flash.yaml"))
    assert code == 1 and robot["state"] == "invalid"
    assert "left as it is" in robot["error"]["message"]
    assert image.read_bytes() == before


def test_review_31_audit_of_a_robot_under_another_name_says_why_no_params_were_checked(tmp_path):
    shutil.copytree(Path(__file__).resolve().parents[2] / "params", tmp_path / "params")
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("kind: fleet\ndefaults: {simulator: true, params: params}\nrobots:\n"
                     "  - name: Rover\n    port: \"sim://p3dx-sh?name=Other&pace=0\"\n")
    result = run("fleet", "audit", str(fleet))
    assert result.exit_code == 1
    assert "(no answer, no image)" not in result.output
    assert ("  the robot that answered is another one and there is no valid image: the parameter files "
            "were not checked") in result.output.splitlines()


def test_review_31_a_late_config_gives_the_serial_to_the_identity_check(tmp_path, monkeypatch):
    """A handshake without CONFIG: the CONFIG read afterwards is the one identity_state judges."""
    import dataclasses

    from p2cfg.link import Link

    connect = Link.connect

    def no_config(self, *args, **kwargs):
        return dataclasses.replace(connect(self, *args, **kwargs), config=None)

    monkeypatch.setattr(Link, "connect", no_config)
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text("kind: fleet\ndefaults: {simulator: true}\nrobots:\n  - name: Rover\n"
                     "    port: \"sim://p3dx-sh?name=Rover&pace=0\"\n    serial: SIM0001\n")
    result = run("fleet", "status", str(fleet), "-o", "json")
    robot = json.loads(result.output)["robots"][0]
    assert result.exit_code == 0 and robot["state"] == "ok", robot["problems"]
    assert robot["actual"]["serial"] == "SIM0001"


def test_review_04_an_image_with_a_users_comments_is_kept_unless_forced(tmp_path):
    """A pull writes an image anew: comments p2cfg did not write refuse it (--force drops them);
    a CRLF image stays CRLF."""
    image = tmp_path / "images" / "Rover.flash.yaml"
    image.parent.mkdir()
    pulled = run("--port", "sim://p3at-sh?name=Rover&pace=0", "robot", "pull", str(image))
    assert pulled.exit_code == 0, pulled.output
    text = image.read_text().replace("  TicksMM: 128", "  TicksMM: 120").replace("\n", "\r\n")
    image.write_bytes(("# tuned by Bob\r\n" + text).encode())
    before = image.read_bytes()
    fleet = _fleet(tmp_path, "images/Rover.flash.yaml")
    code, robot = _pull(fleet)
    assert code == 1 and robot["state"] == "invalid"
    assert robot["error"]["message"] == (
        f"{image}:1: has comments p2cfg did not write ('# tuned by Bob'); a pull writes the image "
        "anew and would drop them; the file was left as it is (nothing written)")
    assert image.read_bytes() == before
    forced = json.loads(run("fleet", "pull", str(fleet), "--force", "-o", "json").output)["robots"][0]
    assert forced["state"] == "updated"
    assert "dropped 1 comment lines p2cfg did not write (--force)" in forced["problems"]
    after = image.read_bytes()
    assert b"Bob" not in after and b"  TicksMM: 128" in after
    assert after.count(b"\n") == after.count(b"\r\n")
