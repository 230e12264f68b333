"""The write guard (issue 21, class 1): every writing command x what is at its target.

The matrix itself is in write_matrix.py (docs/reliability.md renders it); the review
problems of the class each have a test of their own below.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from . import write_matrix as wm
from .write_matrix import CELLS, invoke, sim

RUN = [c for c in CELLS if c.exit is not None]


@pytest.mark.parametrize("cell", RUN, ids=[c.label for c in RUN])
def test_write_cell(cell: wm.Cell, tmp_path: Path) -> None:
    res = wm.run_cell(cell, tmp_path)
    problems = wm.violations(res)
    assert not problems, f"{cell.label}: {'; '.join(problems)}\n{res.output}"


def test_every_command_has_every_case() -> None:
    for command in wm.COMMANDS:
        assert [c.case for c in CELLS if c.command == command] == list(wm.CASES), command


def _sha(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


@pytest.mark.parametrize("value", ["fleet.yaml", "ci.yml", "params/Rover.yaml"])
@pytest.mark.parametrize("force", [False, True])
def test_review_01_fleet_pull_never_replaces_what_image_names(tmp_path: Path, value: str,
                                                              force: bool) -> None:
    """fleet pull with image: fleet.yaml / ci.yml / params/Rover.yaml leaves them byte-identical."""
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text(wm.FLEET_TEXT % value)
    if value != "fleet.yaml":
        wm.write(tmp_path / value, "on: push\njobs: {}\n" if value == "ci.yml" else wm.NAME_TEXT)
    before = _sha(tmp_path / value)
    code, out = invoke(["fleet", "pull", str(fleet), *(["--force"] if force else [])])
    assert code == 1, out
    assert _sha(tmp_path / value) == before
    if value == "fleet.yaml":
        assert "robots[0].image: the image is this fleet file; a pull would replace it" in out
    else:
        assert "p2cfg never replaces it with a FLASH image, not even with --force" in out


def test_review_01_validate_rejects_an_image_that_is_the_fleet_file(tmp_path: Path) -> None:
    fleet = tmp_path / "fleet.yaml"
    fleet.write_text(wm.FLEET_TEXT % "./fleet.yaml")
    code, out = invoke(["validate", str(fleet)])
    assert code == 1 and f"{fleet}:6:12: robots[0].image: the image is this fleet file" in out


def test_review_02_two_robots_one_image_is_refused_by_validate_and_pull(tmp_path: Path) -> None:
    cell = next(c for c in CELLS if c.command == "fleet pull" and c.case == "duplicate target")
    res = wm.run_cell(cell, tmp_path)
    assert res.before == res.after and res.code == 1
    code, out = invoke(["validate", str(tmp_path / "fleet.yaml")])
    assert code == 1 and "robots[1].image: the image " in out and "is one file with the image of " \
        "the robot on line 4; each robot needs its own" in out


def test_review_02_pull_refuses_two_targets_that_are_one_file_before_writing(tmp_path: Path) -> None:
    """The library check, for fleets built in code (load_fleet already refuses the file)."""
    from p2cfg.fileio import WriteRefused
    from p2cfg.fleet.model import Fleet, FleetRobot
    from p2cfg.fleet.ops import pull

    images = tmp_path / "images"
    robots = [FleetRobot("A", sim(name="A"), images / "x.flash.yaml"),
              FleetRobot("B", sim(name="B"), images / "sub" / ".." / "x.flash.yaml")]
    (images / "sub").mkdir(parents=True)
    with pytest.raises(WriteRefused, match="are one file") as err:
        pull(Fleet(tmp_path / "fleet.yaml", robots, []))
    assert err.value.exit_code == 2 and not (images / "x.flash.yaml").exists()


def test_review_02_fleet_init_gives_two_names_two_files() -> None:
    from p2cfg.fleet.discover import _unique_image

    used: set[str] = set()
    assert [_unique_image(n, used) for n in ("A;B", "A_B", "a_b")] == [
        "A_B.flash.yaml", "A_B-2.flash.yaml", "a_b-3.flash.yaml"]


def test_review_02_fleet_pull_refuses_another_robots_image(tmp_path: Path) -> None:
    cell = next(c for c in CELLS if c.command == "fleet pull" and c.case == "another robot's file")
    res = wm.run_cell(cell, tmp_path)
    assert not wm.violations(res)
    assert "(subclass 'amigo-sh', this robot's is 'p3dx-sh'); not replacing it" in res.output


def test_review_09_calibrate_refuses_another_robots_image_before_anything_moves(tmp_path: Path) -> None:
    image = wm.image(tmp_path / "amigo.flash.yaml", "amigo-sh", "Scout")
    before = _sha(image)
    code, out = invoke(["--port", sim(extra="&clock=virtual"), "calibrate", "ticks", "--allow-motion",
                        "--image", str(image)], "3000\n")
    assert code == 1 and _sha(image) == before
    assert "is another robot's (subclass 'amigo-sh', this robot's is 'p3dx-sh'); nothing was sent " \
        "and nothing moved" in out
    assert "pushed first" not in out and "driving" not in out.lower()


def test_review_33_robot_pull_base_of_another_robot_needs_force(tmp_path: Path) -> None:
    base = wm.ROP_DATA / "p3at-factory.rop"
    out_file = tmp_path / "pc.rop"
    code, out = invoke(["--port", sim(name="Other"), "robot", "pull", str(out_file), "--base", str(base)])
    assert code == 1 and not out_file.exists()
    assert f"the base {base} is another robot's (subclass 'p3at-sh', this robot's is 'p3dx-sh')" in out
    code, out = invoke(["--port", sim(name="Other"), "robot", "pull", str(out_file), "--base", str(base),
                        "--force"])
    assert code == 0 and out_file.exists(), out


def test_review_33_api_pull_base_of_another_robot_is_refused(tmp_path: Path) -> None:
    import p2cfg
    from p2cfg.errors import RefusedCommand

    with p2cfg.connect(sim(name="Other")) as robot, pytest.raises(RefusedCommand, match="another robot"):
        robot.pull(tmp_path / "pc.rop", base=wm.ROP_DATA / "p3at-factory.rop")
    assert not (tmp_path / "pc.rop").exists()


def test_api_pull_never_replaces_a_fleet_file(tmp_path: Path) -> None:
    import p2cfg
    from p2cfg.fileio import WriteRefused

    fleet = wm.fleet(tmp_path, "images/x.flash.yaml")
    before = _sha(fleet)
    with p2cfg.connect(sim()) as robot, pytest.raises(WriteRefused, match="is a fleet file"):
        robot.pull(fleet, force=True)
    assert _sha(fleet) == before


def test_review_36_params_set_on_a_missing_image_creates_nothing(tmp_path: Path) -> None:
    for name in ("new.flash.yaml", "new.rop"):
        code, out = invoke(["params", "set", str(tmp_path / name), "RobotRadius=260"])
        assert code in (1, 2) and "no such file" in out, out
        assert not (tmp_path / name).exists()
    code, out = invoke(["params", "set", str(tmp_path / "new.flash.yaml"), "TicksMM=150", "--dry-run"])
    assert code == 2 and "no such file (the name says a FLASH image" in out
    assert "hint: pull one first: p2cfg robot pull FILE.flash.yaml" in out


def test_review_48_plot_svg_dash_is_stdout(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)
    code, out = invoke(["params", "plot", str(wm.REPO / "params" / "p3dx-sh.yaml"), "--svg", "-"])
    assert code == 0 and out.lstrip().startswith(("<svg", "<?xml")), out[:200]
    assert not (tmp_path / "-").exists()


def test_review_old25_default_names_avoid_windows_reserved_names() -> None:
    from p2cfg.flash import default_image_name
    from p2cfg.fleet.discover import _unique_image

    assert default_image_name("CON") == "CON_.flash.yaml"
    assert default_image_name("lpt1.x") == "lpt1_.x.flash.yaml"
    assert default_image_name("CONSOLE") == "CONSOLE.flash.yaml"
    assert _unique_image("nul", set()) == "nul_.flash.yaml"


def test_review_31_read_only_image_is_read_only_not_invalid(tmp_path: Path) -> None:
    cell = next(c for c in CELLS if c.command == "fleet pull" and c.case == "read-only file")
    res = wm.run_cell(cell, tmp_path)
    assert not wm.violations(res)
    assert "invalid" not in res.output and "is read-only" in res.output


def test_two_targets_that_differ_only_in_case_on_a_case_folding_fs(tmp_path: Path, monkeypatch) -> None:
    from p2cfg import writeguard

    monkeypatch.setattr(writeguard, "_folds_case", lambda d: True)
    assert writeguard.duplicate_targets([("a", tmp_path / "A_B.flash.yaml"),
                                         ("b", tmp_path / "a_b.flash.yaml")])
    monkeypatch.setattr(writeguard, "_folds_case", lambda d: False)
    assert not writeguard.duplicate_targets([("a", tmp_path / "A_B.flash.yaml"),
                                             ("b", tmp_path / "a_b.flash.yaml")])


# -- kill -9 during a write (review #50) -----------------------------------------------------

_SLOW_WRITER = """
import os, sys, time
from p2cfg import fileio, kinds  # kinds: the write guard judges with them
real = os.fsync
def slow(fd):
    print("writing", flush=True)
    time.sleep(60)
os.fsync = slow
fileio.write_text(sys.argv[1], "kind: robot-name\\nname: Rover\\n", kind="robot-name")
"""


def test_review_50_a_killed_write_leaves_a_temporary_file_the_next_run_removes(tmp_path: Path) -> None:
    target = tmp_path / "Rover.yaml"
    target.write_text(wm.NAME_TEXT)
    proc = subprocess.Popen([sys.executable, "-c", _SLOW_WRITER, str(target)], stdout=subprocess.PIPE,
                            text=True)
    try:
        assert proc.stdout is not None and proc.stdout.readline() == "writing\n"
        os.kill(proc.pid, signal.SIGKILL)
    finally:
        proc.wait()
        if proc.stdout is not None:
            proc.stdout.close()
    stray = [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    assert len(stray) == 1 and stray[0].startswith(".Rover.yaml.p2cfg-"), stray
    legacy = tmp_path / ".Rover.yaml.ab_cd123.tmp"  # unmarked: may be the user's, kept (attack #1)
    legacy.write_text("x")
    mine = tmp_path / ".notes.tmp"  # not p2cfg's: kept
    mine.write_text("x")
    code, out = invoke(["params", "set", str(target), "RobotRadius=260"])
    assert code == 0, out
    assert sorted(p.name for p in tmp_path.iterdir()) == [".Rover.yaml.ab_cd123.tmp", ".notes.tmp",
                                                           "Rover.yaml"]
    assert wm.NAME_TEXT != target.read_text() and "RobotRadius: 260" in target.read_text()


# -- one way to write -------------------------------------------------------------------------


def test_every_writer_must_say_the_kind_it_writes() -> None:
    import inspect

    from p2cfg import fileio

    for fn in (fileio.write_text, fileio.update_text, fileio.check_target):
        param = inspect.signature(fn).parameters["kind"]
        assert param.kind is inspect.Parameter.KEYWORD_ONLY and param.default is inspect.Parameter.empty


def test_no_module_writes_a_file_but_through_fileio() -> None:
    """No open(..., 'w'), os.replace, mkstemp or Path.write_* in p2cfg outside fileio.py."""
    import re

    pattern = re.compile(r"open\([^)]*['\"][wax]b?['\"]|os\.replace\(|os\.rename\(|mkstemp\(|"
                         r"\.write_text\(|\.write_bytes\(|shutil\.copy")
    allowed = {"fileio.py": "the writer itself",
               "cli/demo.py": "copies the shipped file into the demo's own scratch directory",
               "sim/robot.py": "appends to the simulator's --truth log, a file it owns"}
    offenders = []
    for path in sorted((wm.REPO / "p2cfg").rglob("*.py")):
        rel = path.relative_to(wm.REPO / "p2cfg").as_posix()
        if rel in allowed:
            continue
        for n, line in enumerate(path.read_text().splitlines(), 1):
            code = line.split("#", 1)[0]
            if pattern.search(code) and '"/dev/tty"' not in code:  # the terminal, not a file
                offenders.append(f"{rel}:{n}: {line.strip()}")
    assert not offenders


def test_review_09_api_calibrate_refuses_another_robots_image(tmp_path: Path) -> None:
    import p2cfg
    from p2cfg.errors import RefusedCommand

    image = wm.image(tmp_path / "amigo.flash.yaml", "amigo-sh", "Scout")
    before = _sha(image)
    asked: list[object] = []

    def measure(request: object) -> float:
        asked.append(request)
        return 3000.0

    with pytest.raises(RefusedCommand, match="is another robot's .subclass 'amigo-sh'"):
        p2cfg.calibrate_robot(sim(extra="&clock=virtual"), "ticks", measure=measure,
                              allow_motion=True, image=image)
    assert not asked and _sha(image) == before
