"""The write guard against the hostile tester's third round (attack #N: /tmp/attack3)."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import pytest

from . import write_matrix as wm
from .write_matrix import invoke

WORKFLOW = b"name: Wf\non: push\njobs: {}\n"  # a GitHub workflow: a name, no kind


def _image(path: Path) -> Path:
    code, out = invoke(["--port", wm.sim(), "robot", "pull", str(path)])
    assert code == 0, out
    return path


def _dead_pid() -> int:
    proc = subprocess.Popen([sys.executable, "-c", "pass"])
    proc.wait()
    return proc.pid


def test_attack_1_a_write_keeps_user_files_named_like_temporaries(tmp_path: Path) -> None:
    image = _image(tmp_path / "r.flash.yaml")
    mine = {".thesis.tex.20261221.tmp": b"mine\n", ".r.flash.yaml.abcdefgh.tmp": b"mine too\n",
            f".r.flash.yaml.p2cfg-{os.getpid()}-abcdefgh.tmp": b"a live run's\n",
            ".r.flash.yaml.p2cfg-12x-abcdefgh.tmp": b"not a pid\n"}
    for name, data in mine.items():
        (tmp_path / name).write_bytes(data)
    stale = tmp_path / f".r.flash.yaml.p2cfg-{_dead_pid()}-abcdefgh.tmp"
    stale.write_bytes(b"a killed run's\n")
    code, out = invoke(["params", "set", str(image), "TicksMM=150"])
    assert code == 0, out
    for name, data in mine.items():
        assert (tmp_path / name).read_bytes() == data, name
    assert not stale.exists()


def test_attack_2_name_refuses_to_rename_a_file_that_is_not_the_robots_name_file(tmp_path: Path) -> None:
    image = _image(tmp_path / "w.flash.yaml")
    code, out = invoke(["name", "Wf", "--image", str(image), "--params-dir", str(tmp_path)])
    assert code == 0, out
    (tmp_path / "Wf.yaml").unlink()
    pd = tmp_path / "pd"
    pd.mkdir()
    workflow = pd / "Wf.yaml"
    workflow.write_bytes(WORKFLOW)
    other = pd / "Wf2.yaml"
    before = image.read_bytes()
    code, out = invoke(["name", "Rover8", "--image", str(image), "--params-dir", str(pd)])
    assert code == 2, out
    assert "is not a robot-name file" in out and "nothing changed" in out
    assert workflow.read_bytes() == WORKFLOW and not (pd / "Rover8.yaml").exists()
    assert image.read_bytes() == before
    workflow.write_bytes(b"kind: robot-name\nname: Other\n")  # another robot's name file
    code, out = invoke(["name", "Rover8", "--image", str(image), "--params-dir", str(pd)])
    assert code == 2 and "is the name file of 'Other'" in out, out
    assert workflow.read_bytes() == b"kind: robot-name\nname: Other\n" and not other.exists()
    assert image.read_bytes() == before


def test_attack_10_a_case_only_rename_on_a_case_folding_system_keeps_the_name_file(
        tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    from p2cfg import writeguard

    monkeypatch.setattr(writeguard, "_folds_case", lambda directory: True)
    image = _image(tmp_path / "r.flash.yaml")
    pd = tmp_path / "pd"
    pd.mkdir()
    code, out = invoke(["name", "Rover", "--image", str(image), "--params-dir", str(pd)])
    assert code == 0, out
    name_file = pd / "Rover.yaml"  # the guard's key says rover.yaml is this file
    code, out = invoke(["name", "rover", "--image", str(image), "--params-dir", str(pd), "--force"])
    assert code == 0, out
    assert name_file.exists() and "name: rover" in name_file.read_text(), out
    assert sorted(p.name for p in pd.iterdir()) == ["Rover.yaml"]


INLINE = b"# Readme\n\nA drawing: <svg width='1'></svg>\n"


@pytest.mark.parametrize("name", ["README.md", "report.html", "notes"])
@pytest.mark.parametrize("force", [[], ["--force"]])
def test_attack_3_plot_never_replaces_a_file_that_only_mentions_svg(tmp_path: Path, name: str,
                                                                   force: list[str]) -> None:
    target = tmp_path / name
    target.write_bytes(INLINE)
    code, out = invoke(["params", "plot", str(wm.REPO / "params" / "p3dx-sh.yaml"), "--svg",
                        str(target), *force])
    assert code == 2 and "is a file p2cfg did not write; p2cfg never replaces it" in out, out
    assert target.read_bytes() == INLINE


def test_attack_3_plot_replaces_a_svg_named_non_drawing_only_with_force(tmp_path: Path) -> None:
    target = tmp_path / "d.svg"
    target.write_bytes(INLINE)
    argv = ["params", "plot", str(wm.REPO / "params" / "p3dx-sh.yaml"), "--svg", str(target)]
    code, out = invoke(argv)
    assert code == 2 and "not an SVG drawing; not replacing it" in out, out
    assert target.read_bytes() == INLINE
    code, out = invoke([*argv, "--force"])
    assert code == 0, out
    assert target.read_bytes().startswith(b"<?xml") and b"<svg" in target.read_bytes()


def test_attack_9_an_image_with_svg_in_a_comment_is_an_image(tmp_path: Path) -> None:
    image = _image(tmp_path / "r.flash.yaml")
    text = b"# see <svg> drawings\n" + image.read_bytes()
    image.write_bytes(text)
    from p2cfg.writeguard import kind_of

    assert kind_of(image, text)[0] == "flash-image"
    code, out = invoke(["--port", wm.sim(), "robot", "pull", str(image), "--force"])  # its own
    assert code == 0 and "SVG" not in out, out


CI = b"name: CI\non: push\njobs:\n  test: {runs-on: ubuntu-latest, steps: []}\n"


@pytest.mark.parametrize("where,data", [(".github/workflows/ci.yml", CI),
                                        ("params/Rover.yaml", wm.NAME_TEXT.encode())])
def test_attack_4_fleet_init_force_never_replaces_a_yaml_file_of_another_kind(
        tmp_path: Path, where: str, data: bytes) -> None:
    target = tmp_path / where
    target.parent.mkdir(parents=True)
    target.write_bytes(data)
    code, out = invoke(["fleet", "init", str(target), "--port", wm.sim(), "--force"])
    assert code == 2 and "p2cfg never replaces it with a fleet file, not even with --force" in out, out
    assert target.read_bytes() == data


def test_attack_4_aria_import_force_never_replaces_a_workflow(tmp_path: Path) -> None:
    import shutil

    src = tmp_path / "src" / "Rover.p"
    src.parent.mkdir()
    shutil.copy(wm.REPO / "tests" / "data" / "aria" / "hand-edited.p", src)
    target = tmp_path / "out" / "Rover.yaml"
    target.parent.mkdir()
    target.write_bytes(CI)
    code, out = invoke(["aria", "import", str(src), "--to", str(target.parent), "--force"])
    assert code == 2 and "not even with --force" in out, out
    assert target.read_bytes() == CI


def _fleet(d: Path, model: str, name: str, image: str) -> Path:
    text = (f"kind: fleet\ndefaults: {{simulator: true}}\nrobots:\n  - name: {name}\n"
            f"    port: \"{wm.sim(model, name)}\"\n    image: {image}\n")
    path = d / "fleet.yaml"
    path.write_text(text)
    return path


def test_attack_5_a_serial_known_on_both_sides_that_differs_is_another_robot(tmp_path: Path) -> None:
    import shutil

    rop = tmp_path / "A.rop"  # Pioneer3AT, p3at-sh, SerNum 3AT0412; the simulator's is SIM0001
    shutil.copy(wm.ROP_DATA / "p3at-factory.rop", rop)
    before = rop.read_bytes()
    code, out = invoke(["fleet", "pull", str(_fleet(tmp_path, "p3at-sh", "Pioneer3AT", "A.rop"))])
    assert code == 1 and "of another robot (robot 'Pioneer3AT', serial '3AT0412'" in out, out
    assert rop.read_bytes() == before


def test_attack_5_same_name_other_serial_is_another_robot_in_the_rule() -> None:
    from p2cfg.writeguard import other_robot

    mine = {"name": "R", "subclass": "p3dx-sh", "serial": "SIM0001"}
    assert other_robot(mine, {"name": "R", "subclass": "p3dx-sh", "serial": "X1"})
    assert other_robot(mine, {"name": "Renamed", "subclass": "p3dx-sh", "serial": "sim0001"}) is None
    assert other_robot(mine, {"name": "R", "subclass": "p3dx-sh"}) is None
    assert other_robot(mine, {"name": "Q", "subclass": "p3dx-sh"})


def test_attack_6_fleet_pull_force_never_replaces_another_robots_image(tmp_path: Path) -> None:
    images = tmp_path / "images"
    images.mkdir()
    image = wm.image(images / "Rover.flash.yaml", "p3at-sh", "Rover")  # a p3at-sh's image
    before = image.read_bytes()
    fleet = _fleet(tmp_path, "p3dx-sh", "Rover", "images/Rover.flash.yaml")
    code, out = invoke(["fleet", "pull", str(fleet), "--force"])
    assert code == 1 and "of another robot (subclass 'p3at-sh'" in out, out
    assert "--force never replaces another robot's image" in out
    assert image.read_bytes() == before


def test_attack_6_fleet_init_never_maps_a_robot_onto_another_robots_image(tmp_path: Path) -> None:
    images = tmp_path / "images"
    images.mkdir()
    theirs = wm.image(images / "Rover.flash.yaml", "p3at-sh", "Rover")
    own = wm.image(images / "Scout.flash.yaml", "p3dx-sh", "Scout")
    before = theirs.read_bytes()
    fleet = tmp_path / "fleet.yaml"
    code, out = invoke(["fleet", "init", str(fleet), "--port", wm.sim("p3dx-sh", "Rover"),
                        "--port", wm.sim("p3dx-sh", "Scout")])
    assert code == 0, out
    text = fleet.read_text()
    assert "image: images/Rover-2.flash.yaml" in text and "image: images/Scout.flash.yaml" in text
    assert theirs.read_bytes() == before and own.exists()


def test_attack_7_fleet_pull_into_a_converted_image_keeps_values_a_rop_cannot_hold(
        tmp_path: Path) -> None:
    conv = tmp_path / "conv.flash.yaml"
    code, out = invoke(["robot", "convert", str(wm.ROP_DATA / "p3at-factory.rop"), str(conv)])
    assert code == 0, out
    conv.write_text(conv.read_text().replace("3AT0412", "SIM0001"))  # the simulator's serial
    code, out = invoke(["fleet", "pull", str(_fleet(tmp_path, "p3at-sh", "Pioneer3AT", conv.name))])
    assert code == 0, out
    text = conv.read_text()
    assert "  GyroCW: 940 " in text and "  GyroCCW: 950 " in text and "rop:" in text
    assert "not the robot's values: GyroCW: 0 is outside range [1, 2000]" in out
    assert "kept 940 from the image there" in out
    code, out = invoke(["robot", "convert", str(conv), str(tmp_path / "back.rop")])
    assert code == 0, out
    assert "gyroCW 940 " in (tmp_path / "back.rop").read_text()


@pytest.mark.parametrize("new,data,said", [("fleet", b"kind: fleet\nrobots: []\n", "is a fleet file"),
                                           ("ci", CI, "is a file p2cfg did not write")])
def test_attack_9_name_says_what_the_file_for_the_new_name_is(tmp_path: Path, new: str, data: bytes,
                                                              said: str) -> None:
    image = _image(tmp_path / "r.flash.yaml")
    pd = tmp_path / "pd"
    pd.mkdir()
    (pd / f"{new}.yaml").write_bytes(data)
    before = image.read_bytes()
    code, out = invoke(["name", new, "--image", str(image), "--params-dir", str(pd), "--force"])
    assert code == 2 and f"{said}, not a robot-name file" in out, out
    assert "type file" not in out and "subclass" not in out
    assert (pd / f"{new}.yaml").read_bytes() == data and image.read_bytes() == before


def test_attack_9_params_set_on_a_comment_only_file_does_not_call_it_empty(tmp_path: Path) -> None:
    readme = tmp_path / "README.md"
    readme.write_bytes(b"# Readme\n")
    code, out = invoke(["params", "set", str(readme), "RobotRadius=260"])
    assert code != 0 and "empty file" not in out and "only comments" in out, out
    assert readme.read_bytes() == b"# Readme\n"


FACTORY_ROBOT = wm.sim("p3at-sh", "Pioneer3AT", "&serial=3AT0412")


def test_attack_8_robot_pull_force_onto_this_robots_rop_drops_nothing(tmp_path: Path) -> None:
    import shutil

    rop = tmp_path / "f.rop"
    shutil.copy(wm.ROP_DATA / "p3at-factory.rop", rop)
    before = rop.read_text()
    code, out = invoke(["--port", FACTORY_ROBOT, "robot", "pull", str(rop), "--force"])
    assert code == 0, out
    assert "65 kept from the file there (this robot's; nothing dropped)" in out
    after = rop.read_text()
    assert after.count("\n") == before.count("\n")
    for key in ("Home1 ", "Sonar1 12345678", "BattConv ", "gyroCW 940 "):
        assert key in after, key


def test_attack_8_robot_pull_force_onto_this_robots_converted_image_keeps_its_rop_section(
        tmp_path: Path) -> None:
    conv = tmp_path / "conv.flash.yaml"
    code, out = invoke(["robot", "convert", str(wm.ROP_DATA / "p3at-factory.rop"), str(conv)])
    assert code == 0, out
    rop_part = conv.read_text()[conv.read_text().index("\nrop:"):]
    code, out = invoke(["--port", FACTORY_ROBOT, "robot", "pull", str(conv), "--force"])
    assert code == 0, out
    assert "kept from the image there: its rop: section" in out
    assert conv.read_text().endswith(rop_part) and "  GyroCW: 940 " in conv.read_text()


def test_attack_8_robot_pull_force_onto_another_robots_rop_keeps_nothing_of_it(tmp_path: Path) -> None:
    import shutil

    rop = tmp_path / "f.rop"
    shutil.copy(wm.ROP_DATA / "p3at-factory.rop", rop)  # serial 3AT0412; the simulator's SIM0001
    code, out = invoke(["--port", wm.sim("p3at-sh", "Pioneer3AT"), "robot", "pull", str(rop), "--force"])
    assert code == 0 and "kept from the file there" not in out, out
    assert "Home1 " not in rop.read_text()


def test_attack_8_robot_convert_force_says_what_it_drops(tmp_path: Path) -> None:
    out_file = tmp_path / "x.flash.yaml"
    code, out = invoke(["robot", "convert", str(wm.ROP_DATA / "p3at-factory.rop"), str(out_file)])
    assert code == 0 and "dropped" not in out, out
    code, out = invoke(["robot", "convert", str(wm.ROP_DATA / "p3at-partial.rop"), str(out_file),
                        "--force"])
    assert code == 0, out
    assert "dropped from the file that was there (--force; 96 keys IN does not have): " in out
    assert "Home1" in out and "SerialNumber" in out


@pytest.mark.parametrize("name", ["w.flash.yaml", "w.rop"])
@pytest.mark.parametrize("argv", [["robot", "pull"], ["robot", "convert"]])
def test_reattack_1_force_never_replaces_a_file_whose_content_says_another_kind(
        tmp_path: Path, name: str, argv: list[str]) -> None:
    """A workflow named like an image (or a .rop): its content says its kind, whatever the
    name; --force replaces only a file that says no kind (re-attack of the guard fixes)."""
    target = tmp_path / name
    data = b"kind: workflow\nsteps: [a]\n"
    target.write_bytes(data)
    if argv[1] == "convert":
        source = wm.image(tmp_path / "src.flash.yaml") if name.endswith(".rop") else \
            tmp_path / "src.rop"
        if name.endswith(".flash.yaml"):
            source.write_bytes((wm.REPO / "tests" / "data" / "rop" / "p3at-factory.rop").read_bytes())
        cmd = [*argv, str(source), str(target), "--force"]
    else:
        cmd = ["--port", wm.sim(), *argv, str(target), "--force"]
    code, out = invoke(cmd)
    assert code == 2 and "not even with --force" in out, out
    assert target.read_bytes() == data


def test_reattack_2_force_says_when_it_replaces_a_file_it_could_not_build_on(tmp_path: Path) -> None:
    """robot pull --force onto this robot's .rop that does not read (one bad value) replaced it
    whole without a word: 65 FLASH-only keys gone; now it says so (text and JSON)."""
    rop = tmp_path / "f.rop"
    text = (wm.REPO / "tests" / "data" / "rop" / "p3at-factory.rop").read_text()
    rop.write_text(text.replace("FreeSpace 0 ", "FreeSpace 99999 ", 1))
    port = "sim://p3at-sh?name=Pioneer3AT&serial=3AT0412&pace=0"
    code, out = invoke(["--port", port, "robot", "pull", str(rop), "--force"])
    assert code == 0, out
    assert ("replaced (--force) the file there, which does not read: nothing of it was kept "
            "(its FLASH-only keys and comments are gone)") in out.splitlines()
    other = tmp_path / "g.rop"
    other.write_text(text)
    code, out = invoke(["--port", "sim://p3at-sh?name=Other&serial=X1&pace=0", "robot", "pull",
                        str(other), "--force", "-o", "json"])
    import json

    assert json.loads(out)["replaced"].startswith("replaced (--force) another robot's file (")
