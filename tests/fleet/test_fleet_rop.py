"""Fleet robots whose image is a vendor .rop file: pull, audit (drift on the .rop lines), push."""

from __future__ import annotations

import json
import re
from pathlib import Path


def test_rop_images_pull_audit_push(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory({"Rover": ("p3dx-sh", "", None)})
    fleet = lab.fleet(tmp_path / "fleet.yaml", extra={"Rover": "image: images/Rover.rop"})
    rop = tmp_path / "images" / "Rover.rop"
    first = run("fleet", "pull", str(fleet), "-o", "json")
    assert first.exit_code == 0, first.stdout
    (robot,) = json.loads(first.stdout)["robots"]
    assert robot["state"] == "written" and rop.is_file()
    assert "keys not written: CONFIG does not carry them" in robot["problems"][0]
    before = rop.read_bytes()
    again = run("fleet", "pull", str(fleet), "-o", "json")
    assert json.loads(again.stdout)["robots"][0]["state"] == "unchanged"
    assert rop.read_bytes() == before
    assert run("fleet", "audit", str(fleet)).stdout.splitlines()[0] == "Rover: ok"
    lines = rop.read_text().splitlines(keepends=True)
    n = next(i for i, line in enumerate(lines) if re.match(r"transVelMax\s", line))
    lines[n] = re.sub(r"\d+", "900", lines[n], count=1)
    rop.write_text("".join(lines))
    gh = run("fleet", "audit", str(fleet), "--format", "github")
    assert gh.exit_code == 1
    assert gh.stdout.splitlines()[0].startswith(f"::error file={rop},line={n + 1},col=")
    assert gh.stdout.splitlines()[0].endswith("::Rover: TransVelMax is 750 on the robot, 900 in the image")
    push = run("fleet", "push", str(fleet), "-o", "json")
    assert push.exit_code == 0, push.stdout
    doc = json.loads(push.stdout)["robots"][0]
    assert doc["state"] == "verified" and doc["sent"] == ["TransVelMax"]
