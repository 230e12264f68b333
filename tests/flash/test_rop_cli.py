"""`.rop` files through the commands: validate, params get/set, name, sim, robot show/push."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli

DATA = Path(__file__).resolve().parents[1] / "data" / "rop"


def run(*args: str, port: str | None = None):
    argv = (["--port", port] if port else []) + ["--timeout", "3"] + list(args)
    return CliRunner().invoke(cli, argv, catch_exceptions=False)


def copy(tmp_path: Path, name: str = "p3at-factory.rop") -> Path:
    target = tmp_path / name
    shutil.copy(DATA / name, target)
    return target


def test_validate_mixes_rop_yaml_and_directories(tmp_path):
    bad = tmp_path / "bad.rop"
    bad.write_text("Name Rover\nTicks/mm 300             ; range [0, 200],  x\nRevCont 1\n")
    result = run("validate", str(DATA), str(bad), "params/p3at-sh.yaml")
    assert result.exit_code == 1
    lines = result.output.splitlines()
    assert f"{bad}:2:10: Ticks/mm: 300 is outside range [0, 200]" in lines
    assert f"{bad}:3:1: RevCont: unknown key; did you mean RevCount?" in lines
    assert any(x.startswith(f"{DATA / 'p3at-partial.rop'}:1:1: warning: partial .rop: 96 of 109")
               for x in lines)
    ok = run("validate", str(DATA / "p3at-factory.rop"), str(DATA / "p3at-partial.rop"))
    assert ok.exit_code == 0
    doc = json.loads(run("validate", "-o", "json", str(bad)).output)
    assert doc["valid"] is False and doc["problems"][1]["path"] == "Ticks/mm"
    gh = run("validate", "--format", "github", str(bad)).output
    assert f"file={bad},line=2,col=10" in gh


def test_params_get_and_set_on_a_rop(tmp_path):
    rop = copy(tmp_path)
    got = run("params", "get", str(rop), "ticksmm", "transVelMax", "-o", "json")
    assert got.exit_code == 0, got.output
    before = rop.read_bytes()
    result = run("params", "set", str(rop), "TicksMM=150", "DriftFactor=-8")
    assert result.exit_code == 0, result.output
    after = rop.read_bytes()
    changed = [(a, b) for a, b in zip(before.split(b"\n"), after.split(b"\n"), strict=True) if a != b]
    assert changed == [
        (b"Ticks/mm 164             ; range [0, 200],  Ticks/mm (max 200)",
         b"Ticks/mm 150             ; range [0, 200],  Ticks/mm (max 200)"),
        (b"DriftFactor 30           ; range [-32768, 32767],  Left wheel drift, 1/8192 steps",
         b"DriftFactor -8           ; range [-32768, 32767],  Left wheel drift, 1/8192 steps"),
    ]
    refused = run("params", "set", str(rop), "RevCount=70000")
    assert refused.exit_code != 0 and "outside range [0, 65535]" in refused.output
    assert rop.read_bytes() == after


def test_name_renames_in_the_rop_name_line_only(tmp_path):
    rop = copy(tmp_path)
    pdir = tmp_path / "params"
    pdir.mkdir()
    before = rop.read_text()
    result = run("name", "Scout", "--image", str(rop), "--params-dir", str(pdir))
    assert result.exit_code == 0, result.output
    assert "ARCOScf -rp PORT -r" in result.output
    after = rop.read_text()
    assert after == before.replace("Name Pioneer3AT          ;", "Name Scout               ;")
    assert (pdir / "Scout.yaml").exists()


def test_the_simulator_boots_from_a_rop(tmp_path):
    rop = copy(tmp_path, "p3at-tuned.rop")
    port = f"sim://p3atiw-sh?flash={rop}&pace=0"  # its SubType (another model is refused)
    assert run("name", port=port).output == "Pioneer3AT\n"
    shown = json.loads(run("robot", "show", "-o", "json", port=port).output)
    cfg = shown["config"]
    assert (cfg["TicksMM"], cfg["RevCount"], cfg["TransVelMax"], cfg["SubType"]) == (164, 29500, 600, "p3atiw-sh")
    diff = json.loads(run("robot", "show", "--diff", str(rop), "-o", "json", port=port).output)
    assert diff["differences"] == []
    assert "FreeSpace" in diff["flash_only"] and "Ticks/mm" not in diff["flash_only"]


def test_push_of_a_rop_is_verified_by_read_back(tmp_path):
    rop = copy(tmp_path, "p3at-tuned.rop")
    refused = run("robot", "push", str(rop), port="sim://p3at-sh?pace=0")
    assert refused.exit_code == 1 and "the .rop file is for a 'p3atiw-sh' robot" in refused.output
    port = "sim://p3atiw-sh?pace=0"
    result = run("robot", "push", str(rop), "-o", "json", port=port)
    data = json.loads(result.stdout)
    statuses = {s["name"]: s["status"] for s in data["fields"]}
    assert statuses["RevCount"] == "changed" and statuses["TransVelMax"] == "changed"
    assert statuses["SerialNumber"] == "not-settable"  # FLASH only: the vendor step sets it
    assert result.exit_code == 1 and "read-only (fixed at the factory or by the firmware): SerialNumber" \
        in result.stderr
    assert "FreeSpace" in data["flash_only"]


def test_params_set_refuses_a_read_only_rop_unless_forced(tmp_path):
    rop = copy(tmp_path, "p3at-partial.rop")
    rop.chmod(0o444)
    before = rop.read_bytes()
    refused = run("params", "set", str(rop), "RevCount=1")
    assert refused.exit_code != 0 and "is read-only" in refused.output
    assert rop.read_bytes() == before
    forced = run("params", "set", str(rop), "RevCount=1", "--force")
    assert forced.exit_code == 0, forced.output
    assert b"RevCount 1               ; range [0, 65535]," in rop.read_bytes()
