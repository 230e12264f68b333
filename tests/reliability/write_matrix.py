"""The write matrix: every writing command x what is at its target (issue 21, class 1).

Each cell sets up a directory, runs one CLI command in-process (click's CliRunner, on
``sim://`` where a robot is needed), and is checked for its exit code, a fragment of its
output, and the target's bytes (sha256): unchanged where the command refuses, changed
where it writes.  ``tests/reliability/test_write_matrix.py`` runs the cells;
``bench/reliability.py`` renders :func:`render_table` into docs/reliability.md.
"""

from __future__ import annotations

import hashlib
import os
import shutil
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
ROP_DATA = REPO / "tests" / "data" / "rop"

CASES = ("own file", "another kind", "another robot's file", "read-only file",
         "unreadable file of its kind", "duplicate target")

FLEET_TEXT = ("kind: fleet\ndefaults: {simulator: true}\nrobots:\n  - name: Rover\n"
              "    port: \"sim://p3dx-sh?name=Rover&pace=0\"\n    image: %s\n")
NAME_TEXT = "kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 250\n"
GARBAGE = "kind: flash-image\nflash: [unclosed\n"


def sim(model: str = "p3dx-sh", name: str = "Rover", extra: str = "") -> str:
    return f"sim://{model}?name={name}&pace=0{extra}"


@dataclass
class Setup:
    """What a cell runs: argv (after ``p2cfg``), the target, stdin."""

    argv: list[str]
    target: Path
    stdin: str = ""


@dataclass(frozen=True)
class Cell:
    command: str
    case: str
    #: the exit code, or None: the case does not arise for this command (``text`` says why)
    exit: int | None
    text: str
    setup: Callable[[Path], Setup] | None = None
    #: the target's bytes change (the command writes it)
    changed: bool = False
    #: also in the target's new content (``changed`` cells)
    content: str = ""

    @property
    def label(self) -> str:
        return f"{self.command} x {self.case}"


@dataclass
class CellResult:
    cell: Cell
    code: int
    output: str
    before: str
    after: str
    content: str


def sha(path: Path) -> str:
    try:
        return hashlib.sha256(path.read_bytes()).hexdigest()
    except FileNotFoundError:
        return "absent"


# -- fixtures ---------------------------------------------------------------------------


def invoke(argv: list[str], stdin: str = "") -> tuple[int, str]:
    from click.testing import CliRunner

    from p2cfg.cli import cli

    result = CliRunner().invoke(cli, argv, input=stdin)
    return result.exit_code, result.output


def image(path: Path, model: str = "p3dx-sh", name: str = "Rover") -> Path:
    """A FLASH image pulled from a simulated robot."""
    path.parent.mkdir(parents=True, exist_ok=True)
    code, out = invoke(["--port", sim(model, name), "robot", "pull", str(path), "--force"])
    assert code == 0, out
    return path


def rop(path: Path, model: str = "p3dx-sh", name: str = "Rover") -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    code, out = invoke(["--port", sim(model, name), "robot", "pull", str(path), "--force"])
    assert code == 0, out
    return path


def write(path: Path, text: str, mode: int | None = None) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    if mode is not None:
        os.chmod(path, mode)
    return path


def fleet(d: Path, image_value: str) -> Path:
    return write(d / "fleet.yaml", FLEET_TEXT % image_value)


def tweak(path: Path) -> Path:
    """The image with TicksMM changed (so a pull from its robot changes it back)."""
    code, out = invoke(["params", "set", str(path), "TicksMM=120"])
    assert code == 0, out
    return path


# -- the cells, command by command ----------------------------------------------------------


def _params_set() -> list[Cell]:
    def run(target: Path) -> Setup:
        return Setup(["params", "set", str(target), "RobotRadius=260"], target)

    return [
        Cell("params set", CASES[0], 0, "", lambda d: run(write(d / "Rover.yaml", NAME_TEXT)),
             changed=True, content="RobotRadius: 260"),
        Cell("params set", CASES[1], 2, "no such file (the name says a FLASH image",
             lambda d: run(d / "new.flash.yaml")),
        Cell("params set", CASES[2], None, "n/a: it edits the file that is there"),
        Cell("params set", CASES[3], 2, "is read-only",
             lambda d: run(write(d / "Rover.yaml", NAME_TEXT, 0o444))),
        Cell("params set", CASES[4], 1, "cannot edit",
             lambda d: run(write(d / "Rover.yaml", "kind: robot-name\nname: [x\n"))),
        Cell("params set", CASES[5], None, "n/a: one target"),
    ]


def _name() -> list[Cell]:
    def run(target: Path, d: Path) -> Setup:
        (d / "params").mkdir(exist_ok=True)
        return Setup(["name", "Rover2", "--image", str(target), "--params-dir", str(d / "params")],
                     target)

    def duplicate(d: Path) -> Setup:
        target = image(d / "params" / "Rover2.yaml")
        return run(target, d)

    return [
        Cell("name", CASES[0], 0, "", lambda d: run(image(d / "Rover.flash.yaml"), d), changed=True,
             content="Name: Rover2"),
        Cell("name", CASES[1], 1, "not a valid FLASH image",
             lambda d: run(fleet(d, "images/Rover.flash.yaml"), d)),
        Cell("name", CASES[2], None, "n/a: it renames the image it is given"),
        Cell("name", CASES[3], 2, "is read-only",
             lambda d: run(_ro(image(d / "Rover.flash.yaml")), d)),
        Cell("name", CASES[4], 1, "Rover.flash.yaml",
             lambda d: run(write(d / "Rover.flash.yaml", GARBAGE), d)),
        Cell("name", CASES[5], 2, "are one file", duplicate),
    ]


def _ro(path: Path) -> Path:
    os.chmod(path, 0o444)
    return path


def _robot_pull() -> list[Cell]:
    def run(target: Path, *more: str) -> Setup:
        return Setup(["--port", sim(), "robot", "pull", str(target), *more], target)

    return [
        Cell("robot pull", CASES[0], 0, "wrote", lambda d: run(tweak(image(d / "Rover.flash.yaml")),
                                                                "--force"),
             changed=True, content="TicksMM: 128"),
        Cell("robot pull", CASES[1], 2, "is a fleet file; p2cfg never replaces it",
             lambda d: run(fleet(d, "images/x.flash.yaml"), "--force")),
        Cell("robot pull", CASES[2], 1, "already exists",
             lambda d: run(image(d / "Rover.flash.yaml", "amigo-sh", "Scout"))),
        Cell("robot pull", CASES[3], 2, "is read-only", lambda d: run(_ro(image(d / "Rover.flash.yaml")))),
        Cell("robot pull", CASES[4], 1, "already exists", lambda d: run(write(d / "Rover.flash.yaml", GARBAGE))),
        Cell("robot pull", CASES[5], None, "n/a: one target"),
    ]


def _robot_pull_rop() -> list[Cell]:
    def run(target: Path, *more: str) -> Setup:
        return Setup(["--port", sim(), "robot", "pull", str(target), *more], target)

    def refresh(d: Path) -> Setup:
        target = rop(d / "Rover.rop")
        invoke(["params", "set", str(target), "Ticks/mm=120"])
        return run(target, "--base", str(target), "--force")

    bad = "Type Pioneer\nSubType p3dx-sh\nName Rover \xe9\n"
    return [
        Cell("robot pull FILE.rop --base", CASES[0], 0, "wrote", refresh, changed=True,
             content="Ticks/mm 128"),
        Cell("robot pull FILE.rop --base", CASES[1], 2, "is a FLASH image; p2cfg never replaces it",
             lambda d: run(write(d / "Rover.rop", image(d / "Rover.flash.yaml").read_text()))),
        Cell("robot pull FILE.rop --base", CASES[2], 1, "is another robot's (subclass 'p3at-sh'",
             lambda d: run(d / "new.rop", "--base", str(ROP_DATA / "p3at-factory.rop"))),
        Cell("robot pull FILE.rop --base", CASES[3], 2, "is read-only",
             lambda d: run(_ro(rop(d / "Rover.rop")))),
        Cell("robot pull FILE.rop --base", CASES[4], 1, "already exists",
             lambda d: run(write(d / "Rover.rop", bad))),
        Cell("robot pull FILE.rop --base", CASES[5], None, "n/a: one target (the base may be it)"),
    ]


def _convert() -> list[Cell]:
    def run(target: Path, d: Path, *more: str) -> Setup:
        src = rop(d / "in" / "Rover.rop")
        return Setup(["robot", "convert", str(src), str(target), *more], target)

    return [
        Cell("robot convert", CASES[0], 0, "wrote",
             lambda d: run(tweak(image(d / "Rover.flash.yaml")), d, "--force"), changed=True,
             content="TicksMM: 128"),
        Cell("robot convert", CASES[1], 2, "is a fleet file; p2cfg never replaces it",
             lambda d: run(fleet(d, "images/x.flash.yaml"), d, "--force")),
        Cell("robot convert", CASES[2], 1, "already exists",
             lambda d: run(image(d / "Rover.flash.yaml", "amigo-sh", "Scout"), d)),
        Cell("robot convert", CASES[3], 2, "is read-only",
             lambda d: run(_ro(image(d / "Rover.flash.yaml")), d)),
        Cell("robot convert", CASES[4], 1, "already exists",
             lambda d: run(write(d / "Rover.flash.yaml", GARBAGE), d)),
        Cell("robot convert", CASES[5], None, "n/a: one target"),
    ]


def _fleet_init() -> list[Cell]:
    def run(target: Path, *more: str, ports: tuple[str, ...] = (sim(),)) -> Setup:
        argv = ["fleet", "init"]
        for port in ports:
            argv += ["--port", port]
        return Setup([*argv, "-o", str(target), *more], target)

    return [
        Cell("fleet init", CASES[0], 0, "", lambda d: run(fleet(d, "x.flash.yaml"), "--force"),
             changed=True, content="images/Rover.flash.yaml"),
        Cell("fleet init", CASES[1], 2, "is a robot-type parameter file; p2cfg never replaces it",
             lambda d: run(write(d / "p3dx-sh.yaml", (REPO / "params" / "p3dx-sh.yaml").read_text()),
                           "--force")),
        Cell("fleet init", CASES[2], None, "n/a: a fleet file is no robot's"),
        Cell("fleet init", CASES[3], 2, "is read-only", lambda d: run(_ro(fleet(d, "x.flash.yaml")))),
        # a YAML file whose content does not say its kind is never replaced (attack #4)
        Cell("fleet init", CASES[4], 2, "is a file p2cfg did not write; p2cfg never replaces it",
             lambda d: run(write(d / "fleet.yaml", "kind: [\n"), "--force")),
        Cell("fleet init", CASES[5], 0, "", lambda d: run(
            d / "fleet.yaml", ports=(sim(name="A%3BB"), sim(name="A_B"))), changed=True,
            content="images/A_B-2.flash.yaml"),
    ]


def _fleet_pull() -> list[Cell]:
    def run(d: Path, value: str, *more: str) -> Setup:
        return Setup(["fleet", "pull", str(fleet(d, value)), *more], d / value)

    def duplicate(d: Path) -> Setup:
        text = (FLEET_TEXT % "images/shared.flash.yaml") + (
            "  - name: Scout\n    port: \"sim://amigo-sh?name=Scout&pace=0\"\n"
            "    image: images/./shared.flash.yaml\n")
        image(d / "images" / "shared.flash.yaml")
        return Setup(["fleet", "pull", str(write(d / "fleet.yaml", text))],
                     d / "images" / "shared.flash.yaml")

    def setup(make: Callable[[Path], object], value: str, *more: str) -> Callable[[Path], Setup]:
        def go(d: Path) -> Setup:
            make(d / value)
            return run(d, value, *more)
        return go

    return [
        Cell("fleet pull", CASES[0], 0, "updated", setup(lambda p: tweak(image(p)), "images/Rover.flash.yaml"),
             changed=True, content="TicksMM: 128"),
        Cell("fleet pull", CASES[1], 1, "is a robot-name parameter file; p2cfg never replaces it",
             setup(lambda p: write(p, NAME_TEXT), "params/Rover.yaml", "--force")),
        Cell("fleet pull", CASES[2], 1, "is a FLASH image of another robot",
             setup(lambda p: image(p, "amigo-sh", "Scout"), "images/Rover.flash.yaml")),
        Cell("fleet pull", CASES[3], 1, "Rover: read-only: not written",
             setup(lambda p: _ro(tweak(image(p))), "images/Rover.flash.yaml")),
        Cell("fleet pull", CASES[4], 1, "the image there does not read; the file was left as it is",
             setup(lambda p: write(p, GARBAGE), "images/Rover.flash.yaml")),
        Cell("fleet pull", CASES[5], 1, "is one file with the image of the robot on line", duplicate),
    ]


def _calibrate() -> list[Cell]:
    def run(target: Path) -> Setup:
        return Setup(["--port", sim(extra="&clock=virtual"), "calibrate", "ticks", "--allow-motion",
                      "--image", str(target)], target, "3090\n")

    return [
        Cell("calibrate --image", CASES[0], 0, "", lambda d: run(image(d / "Rover.flash.yaml")),
             changed=True, content="TicksMM: 124"),
        Cell("calibrate --image", CASES[1], 1, "not a valid FLASH image",
             lambda d: run(fleet(d, "x.flash.yaml"))),
        Cell("calibrate --image", CASES[2], 1, "is another robot's (subclass 'amigo-sh'",
             lambda d: run(image(d / "Rover.flash.yaml", "amigo-sh", "Scout"))),
        Cell("calibrate --image", CASES[3], 2, "is read-only", lambda d: run(_ro(image(d / "Rover.flash.yaml")))),
        Cell("calibrate --image", CASES[4], 1, "Rover.flash.yaml", lambda d: run(write(d / "Rover.flash.yaml", GARBAGE))),
        Cell("calibrate --image", CASES[5], None, "n/a: one target"),
    ]


def _aria_import() -> list[Cell]:
    def run(d: Path, *more: str, sources: tuple[str, ...] = ("Rover.p",)) -> Setup:
        srcs = []
        for i, name in enumerate(sources):
            src = d / f"src{i}" / name
            src.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy(REPO / "tests" / "data" / "aria" / "hand-edited.p", src)
            srcs.append(str(src))
        (d / "out").mkdir(exist_ok=True)
        return Setup(["aria", "import", *srcs, "--to", str(d / "out"), *more], d / "out" / "Rover.yaml")

    def at(make: Callable[[Path], object], *more: str, **kw: tuple[str, ...]) -> Callable[[Path], Setup]:
        def go(d: Path) -> Setup:
            make(d / "out" / "Rover.yaml")
            return run(d, *more, **kw)
        return go

    return [
        Cell("aria import", CASES[0], 0, "", at(lambda p: write(p, NAME_TEXT), "--force"), changed=True,
             content="kind: robot-name"),
        Cell("aria import", CASES[1], 2, "is a fleet file; p2cfg never replaces it",
             at(lambda p: write(p, FLEET_TEXT % "x.flash.yaml"), "--force")),
        Cell("aria import", CASES[2], None, "n/a: parameter files are no robot's image"),
        Cell("aria import", CASES[3], 1, "exists and differs", at(lambda p: write(p, NAME_TEXT, 0o444))),
        Cell("aria import", CASES[4], 2, "is a file p2cfg did not write; p2cfg never replaces it",
             at(lambda p: write(p, "kind: [\n"), "--force")),
        Cell("aria import", CASES[5], 2, "are one file", at(lambda p: None, sources=("Rover.p", "Rover.p"))),
    ]


def _aria_export() -> list[Cell]:
    def run(d: Path, *more: str, copies: int = 1) -> Setup:
        srcs = [str(write(d / f"src{i}" / "Rover.yaml", NAME_TEXT)) for i in range(copies)]
        (d / "out").mkdir(exist_ok=True)
        return Setup(["aria", "export", *srcs, "--to", str(d / "out"), *more], d / "out" / "Rover.p")

    def at(text: str | None, *more: str, mode: int | None = None, copies: int = 1) -> Callable[[Path], Setup]:
        def go(d: Path) -> Setup:
            if text is not None:
                write(d / "out" / "Rover.p", text, mode)
            return run(d, *more, copies=copies)
        return go

    return [
        Cell("aria export", CASES[0], 0, "", at("RobotRadius 300\n", "--force"), changed=True,
             content="RobotRadius 250"),
        Cell("aria export", CASES[1], None, "n/a: a .p name holds an ARIA file"),
        Cell("aria export", CASES[2], None, "n/a: parameter files are no robot's image"),
        Cell("aria export", CASES[3], 1, "exists and differs", at("RobotRadius 300\n", mode=0o444)),
        Cell("aria export", CASES[4], None, "n/a: p2cfg reads no .p it replaces"),
        Cell("aria export", CASES[5], 2, "are one file", at(None, copies=2)),
    ]


#: p2cfg's own drawing: its mark first in <svg> (an SVG without it is someone's: attackpolish #5)
OWN_SVG = "<svg x='1'>\n<!-- drawn by p2cfg params plot -->\n</svg>\n"


def _plot() -> list[Cell]:
    def run(target: Path) -> Setup:
        return Setup(["params", "plot", str(REPO / "params" / "p3dx-sh.yaml"), "--svg", str(target)], target)

    return [
        Cell("params plot --svg", CASES[0], 0, "", lambda d: run(write(d / "r.svg", OWN_SVG)),
             changed=True, content="<svg"),
        Cell("params plot --svg", CASES[1], 2, "the name says a YAML file",
             lambda d: run(fleet(d, "x.flash.yaml"))),
        Cell("params plot --svg", CASES[2], None, "n/a: a drawing is no robot's"),
        Cell("params plot --svg", CASES[3], 2, "is read-only",
             lambda d: run(write(d / "r.svg", OWN_SVG, 0o444))),
        Cell("params plot --svg", CASES[4], 2, "is a file p2cfg did not write, not an SVG drawing",
             lambda d: run(write(d / "r.svg", "my notes\n"))),
        Cell("params plot --svg", CASES[5], None, "n/a: one target"),
    ]


CELLS: list[Cell] = [*_params_set(), *_name(), *_robot_pull(), *_robot_pull_rop(), *_convert(),
                     *_fleet_init(), *_fleet_pull(), *_calibrate(), *_aria_import(), *_aria_export(),
                     *_plot()]
COMMANDS = list(dict.fromkeys(c.command for c in CELLS))


# -- running and judging ------------------------------------------------------------------


def run_cell(cell: Cell, d: Path) -> CellResult:
    assert cell.setup is not None
    d.mkdir(parents=True, exist_ok=True)
    cwd = os.getcwd()
    os.chdir(d)  # default file names (fleet init's images/) land in the cell's directory
    try:
        s = cell.setup(d)
        before = sha(s.target)
        code, out = invoke(s.argv, s.stdin)
        after = sha(s.target)
        content = s.target.read_text(errors="replace") if s.target.is_file() else ""
    finally:
        os.chdir(cwd)
    return CellResult(cell, code, out, before, after, content)


def violations(res: CellResult) -> list[str]:
    cell, bad = res.cell, []
    if res.code != cell.exit:
        bad.append(f"exit {res.code}, expected {cell.exit}")
    if cell.text and cell.text not in res.output:
        bad.append(f"output lacks {cell.text!r}")
    if cell.changed and res.after == res.before:
        bad.append("the target was not written")
    if not cell.changed and res.after != res.before:
        bad.append("the target's bytes changed")
    if cell.content and cell.content not in res.content:
        bad.append(f"the target lacks {cell.content!r}")
    if "Traceback" in res.output:
        bad.append("a traceback")
    return bad


def cell_text(cell: Cell) -> str:
    if cell.exit is None:
        return cell.text
    said = f" `{cell.text}`" if cell.text else ""
    kept = (f"written (with `{cell.content}`)" if cell.content else "written") if cell.changed \
        else "bytes kept"
    return f"exit {cell.exit}{said}, {kept}"


def render_table(unexpected: dict[str, str] | None = None) -> str:
    """The matrix as a markdown table; ``unexpected``: label -> what was seen instead."""
    unexpected = unexpected or {}
    lines = ["| command | " + " | ".join(CASES) + " |", "|" + "---|" * (len(CASES) + 1)]
    for command in COMMANDS:
        cells = []
        for case in CASES:
            cell = next(c for c in CELLS if c.command == command and c.case == case)
            text = cell_text(cell).replace("|", "\\|")
            cells.append(f"UNEXPECTED: {unexpected[cell.label]}" if cell.label in unexpected else text)
        lines.append(f"| `{command}` | " + " | ".join(cells) + " |")
    return "\n".join(lines)
