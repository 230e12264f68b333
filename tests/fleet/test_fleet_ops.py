"""status, pull, audit and push against simulated robots on TCP, some of them faulty."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

from p2cfg.resources import default_params_dir

#: the lab of most tests: two healthy robots, one silent, one sending line garbage (it recovers),
#: one dropping the link in the handshake, and a port where another robot answers
FAULTY = {
    "Rover": ("p3dx-sh", "", None),
    "Scout": ("p3at-sh", "", None),
    "Mute": ("p3dx-sh", "silent", None),
    "Noisy": ("p3dx-sh", "garbage:0.3", None),
    "Gone": ("p3dx-sh", "disconnect:handshake", None),
    "Swap": ("p3dx-sh", "", "Intruder"),
}


def _states(doc: dict) -> dict[str, str]:
    return {r["name"]: r["state"] for r in doc["robots"]}


def test_status_of_a_faulty_lab(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory(FAULTY)
    fleet = lab.fleet(tmp_path / "fleet.yaml", extra={"Scout": "subclass: p3at-sh\nserial: SIM0002"})
    result = run("fleet", "status", str(fleet), "-o", "json", timeout=1.5)
    assert result.exit_code == 3
    doc = json.loads(result.stdout)
    assert _states(doc) == {"Rover": "ok", "Scout": "ok", "Mute": "unreachable", "Noisy": "ok",
                            "Gone": "unreachable", "Swap": "different"}
    assert doc["ok"] is False and doc["exit_code"] == 3
    swap = doc["robots"][5]
    assert swap["actual"]["name"] == "Intruder"
    assert swap["problems"] == ["the robot on this port is 'Intruder', not 'Swap'"]
    mute = doc["robots"][2]
    assert "no robot connection" in mute["error"]["message"]
    # the silent robot waits for its own --timeout; the others never wait for it: each is
    # done before the silent one (ordering, not speed: it holds on a loaded machine)
    assert mute["seconds"] >= 1.5, mute
    for r in doc["robots"]:
        if r["state"] == "ok":
            assert r["seconds"] < mute["seconds"], r


def test_status_text_table(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory({"Rover": ("p3dx-sh", "", None), "Scout": ("p3at-sh", "", None)})
    fleet = lab.fleet(tmp_path / "fleet.yaml", extra={"Scout": "subclass: p3dx-sh"})
    result = run("fleet", "status", str(fleet))
    assert result.exit_code == 1
    rover, scout = lab.ports["Rover"], lab.ports["Scout"]
    w = len(rover)
    sub = len("p3at-sh (expected p3dx-sh)")
    assert result.stdout.splitlines() == [
        f"robot  answered as  {'subclass':<{sub}}  serial   firmware  {'port':<{w}}  state",
        f"Rover  Rover        {'p3dx-sh':<{sub}}  SIM0001  SIM-1.0   {rover}  ok",
        f"Scout  Scout        p3at-sh (expected p3dx-sh)  SIM0002  SIM-1.0   {scout}  different",
        "Scout: different",
        "  subclass 'p3at-sh', expected 'p3dx-sh'",
        "2 robots: 1 ok, 1 different",
    ]


def test_a_simulator_where_a_robot_is_expected(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory({"Rover": ("p3dx-sh", "", None)})
    fleet = lab.fleet(tmp_path / "fleet.yaml", simulator=False)
    result = run("fleet", "status", str(fleet), "-o", "json")
    assert result.exit_code == 1
    (robot,) = json.loads(result.stdout)["robots"]
    assert robot["state"] == "simulator" and "a simulator answered" in robot["problems"][0]


def test_pull_writes_whole_images_only_for_the_right_robots(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory(FAULTY)
    fleet = lab.fleet(tmp_path / "fleet.yaml")
    images = tmp_path / "images"
    images.mkdir()
    (images / "Gone.flash.yaml").write_text("kept\n")
    result = run("fleet", "pull", str(fleet), "-o", "json", timeout=1.5)
    assert result.exit_code == 3
    doc = json.loads(result.stdout)
    assert _states(doc) == {"Rover": "written", "Scout": "written", "Mute": "unreachable",
                            "Noisy": "written", "Gone": "unreachable", "Swap": "different"}
    assert sorted(p.name for p in images.iterdir()) == [
        "Gone.flash.yaml", "Noisy.flash.yaml", "Rover.flash.yaml", "Scout.flash.yaml"]
    assert (images / "Gone.flash.yaml").read_text() == "kept\n"  # a failed pull changes nothing
    assert run("validate", str(images / "Rover.flash.yaml")).exit_code == 0
    before = (images / "Rover.flash.yaml").read_bytes()
    again = run("fleet", "pull", str(fleet), timeout=1.5)
    assert "Rover: unchanged: " in again.stdout
    assert (images / "Rover.flash.yaml").read_bytes() == before  # no rewrite, no new date


def test_a_pull_never_replaces_an_image_with_fewer_fields(tmp_path: Path) -> None:
    from p2cfg.flash import Image
    from p2cfg.fleet.model import FleetRobot
    from p2cfg.fleet.pull import _store_pull
    from p2cfg.fleet.results import PullResult

    path = tmp_path / "R.flash.yaml"
    path.write_text("kind: flash-image\nflash: {Name: R, TransVelMax: 750, RotVelMax: 100}\n")
    res = PullResult(FleetRobot("R", "p", path))
    _store_pull(res, "new text\n", Image({"Name": "R", "TransVelMax": 750}), force=False)
    assert res.state == "partial" and "the robot sent no RotVelMax" in res.problems[0]
    assert path.read_text().startswith("kind: flash-image")
    res = PullResult(FleetRobot("R", "p", path))
    _store_pull(res, "new text\n", Image({"Name": "R", "TransVelMax": 750}), force=True)
    text = path.read_text()  # the pulled values, rendered over what the old image held
    assert res.state == "updated" and "TransVelMax: 750" in text and "RotVelMax" not in text


def _healthy_lab(tmp_path: Path, lab_factory, run, spec: dict) -> tuple:
    lab = lab_factory(spec)
    params = tmp_path / "params"
    params.mkdir()
    shutil.copy(default_params_dir() / "p3dx-sh.yaml", params)
    for name in spec:
        (params / f"{name}.yaml").write_text(f"kind: robot-name\nname: {name}\n")
    fleet = lab.fleet(tmp_path / "fleet.yaml", params="params")
    assert run("fleet", "pull", str(fleet)).exit_code in (0, 3)
    return lab, fleet


def _drift(image: Path, field: str, value: int) -> int:
    """Change ``field`` in an image; the line it is on."""
    lines = image.read_text().splitlines(keepends=True)
    for i, line in enumerate(lines):
        if re.match(rf"  {field}:", line):
            lines[i] = re.sub(r"-?\d+", str(value), line, count=1)
            image.write_text("".join(lines))
            return i + 1
    raise AssertionError(field)


def test_audit_reports_drift_on_the_image_lines(tmp_path: Path, lab_factory, run) -> None:
    lab, fleet = _healthy_lab(tmp_path, lab_factory, run,
                              {"Rover": ("p3dx-sh", "", None), "Scout": ("p3dx-sh", "", None)})
    clean = run("fleet", "audit", str(fleet))
    assert clean.exit_code == 0 and clean.stdout == "Rover: ok\nScout: ok\n2 robots: 2 ok\n"
    image = tmp_path / "images" / "Scout.flash.yaml"
    line = _drift(image, "TransVelMax", 1000)
    text = run("fleet", "audit", str(fleet))
    assert text.exit_code == 1
    assert text.stdout.splitlines() == [
        "Rover: ok", f"Scout: drift: 1 field differs from {image}",
        f"  {image}:{line}:16: TransVelMax: robot 750, image 1000 mm/s", "2 robots: 1 ok, 1 drift"]
    gh = run("fleet", "audit", str(fleet), "--format", "github")
    assert gh.exit_code == 1
    assert gh.stdout.splitlines()[0] == (
        f"::error file={image},line={line},col=16::Scout: TransVelMax is 750 on the robot, 1000 in "
        "the image")
    doc = json.loads(run("fleet", "audit", str(fleet), "-o", "json").stdout)
    assert doc["robots"][1]["drift"] == [{"name": "TransVelMax", "live": 750, "image": 1000,
                                          "unit": "mm/s", "settable": True, "absent": False,
                                          "line": line, "column": 16}]


def test_audit_unreachable_robot_is_exit_3_and_the_others_are_audited(tmp_path: Path, lab_factory, run) -> None:
    lab, fleet = _healthy_lab(tmp_path, lab_factory, run,
                              {"Rover": ("p3dx-sh", "", None), "Mute": ("p3dx-sh", "silent", None)})
    _drift(tmp_path / "images" / "Rover.flash.yaml", "RotVelMax", 200)
    result = run("fleet", "audit", str(fleet), "-o", "json", timeout=1.0)
    assert result.exit_code == 3
    doc = json.loads(result.stdout)
    assert _states(doc) == {"Rover": "drift", "Mute": "unreachable"}
    # the silent robot's files are still checked: it has no image (it never answered a pull)
    assert doc["robots"][1]["file_problems"][0]["message"] == "no such image; 'p2cfg fleet pull' writes it"


def test_audit_missing_and_disagreeing_params_files(tmp_path: Path, lab_factory, run) -> None:
    lab, fleet = _healthy_lab(tmp_path, lab_factory, run,
                              {"Rover": ("p3dx-sh", "", None), "Scout": ("p3dx-sh", "", None)})
    params = tmp_path / "params"
    (params / "Rover.yaml").unlink()  # no name file: normal in ARIA, information (issue 22)
    (params / "Scout.yaml").write_text("kind: robot-name\nname: Other\n")
    result = run("fleet", "audit", str(fleet))
    assert result.exit_code == 1
    out = result.stdout.splitlines()
    assert out[0] == "Rover: ok"
    assert out[1] == "Scout: invalid"
    assert out[2] == (f"  {params / 'Scout.yaml'}:2:7: name: the name file says 'Other', the fleet "
                      "file and image 'Scout'")
    assert "no name (override) file" not in result.stdout
    verbose = run("-v", "fleet", "audit", str(fleet)).stdout.splitlines()
    assert "info: name: no name (override) file for robot 'Rover'" in verbose[1]
    doc = json.loads(run("fleet", "audit", str(fleet), "-o", "json").stdout)
    (note,) = doc["robots"][0]["file_problems"]
    assert note["severity"] == "info" and note["message"].startswith("no name (override) file")
    github = run("fleet", "audit", str(fleet), "--format", "github").stdout
    assert "no name (override) file" not in github
    shutil.rmtree(params)
    gone = run("fleet", "audit", str(fleet), "-o", "json")
    assert gone.exit_code == 1
    first = json.loads(gone.stdout)["robots"][0]
    assert first["state"] == "invalid"
    assert first["file_problems"] == [{"file": str(params), "line": 1, "column": 1, "path": "",
                                       "severity": "error",
                                       "message": "the params directory does not exist"}]


def test_audit_warns_where_aria_would_not_load_the_files_shown(tmp_path: Path, lab_factory,
                                                                run) -> None:
    lab, fleet = _healthy_lab(tmp_path, lab_factory, run, {"Rover": ("p3dx-sh", "", None)})
    params = tmp_path / "params"
    (params / "p3dx-sh.yaml").rename(params / "P3DX-SH.yaml")  # found only by case
    result = run("fleet", "audit", str(fleet), "-o", "json")
    assert result.exit_code == 0  # a warning, not drift: p2cfg can still read the file
    rover = json.loads(result.stdout)["robots"][0]
    assert rover["state"] == "ok"
    warning = [f for f in rover["file_problems"] if f["file"] == str(params / "P3DX-SH.yaml")]
    assert len(warning) == 1 and warning[0]["severity"] == "warning"
    assert warning[0]["message"].startswith("P3DX-SH.yaml: ARIA looks for params/p3dx-sh.p "
                                            "(lower-cased); on Linux it would not find")


def test_push_sends_only_to_the_right_robots_and_verifies(tmp_path: Path, lab_factory, run) -> None:
    lab, fleet = _healthy_lab(tmp_path, lab_factory, run,
                              {"Rover": ("p3dx-sh", "", None), "Scout": ("p3dx-sh", "", None)})
    images = tmp_path / "images"
    _drift(images / "Rover.flash.yaml", "TransVelMax", 900)
    _drift(images / "Scout.flash.yaml", "TransVelMax", 901)
    before = {p.name: p.read_bytes() for p in images.iterdir()}
    dry = run("fleet", "push", str(fleet), "--dry-run")
    assert dry.exit_code == 0
    assert dry.stdout.splitlines() == [
        "Rover: would-send (66 unchanged, 1 would-send)", "  TransVelMax: 750 -> 900 would-send",
        "Scout: would-send (66 unchanged, 1 would-send)", "  TransVelMax: 750 -> 901 would-send",
        "2 robots: 2 would-send"]
    assert not any(c == 6 for c, _ in lab.robots["Rover"].commands())  # SETV never sent
    only = run("fleet", "push", str(fleet), "--only", "Scout", "-o", "json")
    assert only.exit_code == 0
    doc = json.loads(only.stdout)
    assert _states(doc) == {"Scout": "verified"} and doc["robots"][0]["sent"] == ["TransVelMax"]
    assert (6, 901) in lab.robots["Scout"].commands()
    assert not any(c == 6 for c, _ in lab.robots["Rover"].commands())
    assert {p.name: p.read_bytes() for p in images.iterdir()} == before  # images never modified
    unknown = run("fleet", "push", str(fleet), "--only", "Nobody")
    assert unknown.exit_code == 1 and "no robot named 'Nobody'" in unknown.stderr


def test_push_refuses_a_different_robot(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory({"Rover": ("p3dx-sh", "", None), "Swap": ("p3dx-sh", "", "Intruder")})
    fleet = lab.fleet(tmp_path / "fleet.yaml", ["Rover"])
    assert run("fleet", "pull", str(fleet)).exit_code == 0
    _drift(tmp_path / "images" / "Rover.flash.yaml", "TransVelMax", 900)
    lab.ports["Rover"] = lab.ports["Swap"]  # another robot now answers on Rover's port
    lab.fleet(fleet, ["Rover"])
    result = run("fleet", "push", str(fleet), "-o", "json")
    assert result.exit_code == 1
    (robot,) = json.loads(result.stdout)["robots"]
    assert robot["state"] == "refused" and robot["problems"] == [
        "the robot on this port is 'Intruder', not 'Rover'", "nothing was sent"]
    assert not any(c == 6 for c, _ in lab.robots["Swap"].commands())


def test_push_of_a_missing_or_invalid_image_sends_nothing(tmp_path: Path, lab_factory, run) -> None:
    lab = lab_factory({"Rover": ("p3dx-sh", "", None), "Scout": ("p3dx-sh", "", None)})
    fleet = lab.fleet(tmp_path / "fleet.yaml")
    images = tmp_path / "images"
    images.mkdir()
    (images / "Scout.flash.yaml").write_text("kind: flash-image\nflash: {TransVelMax: yes}\n")
    result = run("fleet", "push", str(fleet), "-o", "json")
    assert result.exit_code == 1
    doc = json.loads(result.stdout)
    assert _states(doc) == {"Rover": "invalid", "Scout": "invalid"}
    assert doc["robots"][0]["error"]["message"] == (
        f"{images / 'Rover.flash.yaml'}:1:1: no such image; 'p2cfg fleet pull' writes it; nothing was sent")
    assert doc["robots"][1]["error"]["message"].startswith(f"{images / 'Scout.flash.yaml'}:2:22: ")
    assert lab.robots["Rover"].commands() == [] and lab.robots["Scout"].commands() == []
