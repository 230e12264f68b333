"""The public API type-checks under ``mypy --strict`` (the package is ``py.typed``)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = textwrap.dedent('''\
    import p2cfg

    def main() -> int:
        with p2cfg.connect("sim://p3dx-sh?name=Rover", timeout=5, baud=9600) as robot:
            name: str = robot.identity.name
            serial: str | None = robot.identity.serial
            cfg: dict[str, int | str] = robot.config()
            report: p2cfg.PushResult = robot.push({"TransVelMax": 900})
            changed: tuple[str, ...] = report.changed
            ok: bool = report.ok
            frame: bytes = robot.command("SAY", b"\\x01\\x06\\x02\\x45").frame
            saved: p2cfg.PullResult = robot.pull("Rover.flash.yaml", force=True)
        found: p2cfg.LookupResult = p2cfg.lookup(subclass="p3dx-sh", name="Rover")
        paths: list[str] = [f.path for f in found.files]
        problems: list[p2cfg.Problem] = p2cfg.validate(["params/"])
        lines: list[int] = [p.line for p in problems]
        params: dict[str, object] = p2cfg.load_params("params/p3dx-sh.yaml")
        try:
            p2cfg.connect("sim://p3dx-sh?fault=silent", timeout=0.5)
        except p2cfg.LinkError as exc:
            code: int = exc.exit_code
        audit = p2cfg.fleet.audit(p2cfg.fleet.load_fleet("fleet.yaml"))
        states: list[str] = [r.state for r in audit.robots]
        exit_code: int = audit.exit_code()

        def tracker(request: p2cfg.MeasurementRequest) -> float:
            unit: str = request.unit
            return request.reported if unit == "mm" else 360.0

        cal: p2cfg.CalibrationReport = p2cfg.calibrate_robot(
            "sim://p3dx-sh", ["drift", "ticks"], measure=tracker, allow_motion=True, image="x.yaml")
        new: dict[str, int] = cal.flash_values
        step: p2cfg.CalibrationStep = cal.steps[0]
        old_new: tuple[int, int] = step.values["TicksMM"]
        run: p2cfg.CalibrationRun = step.runs[0]
        measured: float = run.measured
        print(saved.path, name, serial, cfg, changed, ok, frame, paths, lines, params, code, states, exit_code)
        print(new, old_new, measured, cal.as_dict())
        return 0
    ''')


def _mypy(tmp_path: Path, source: str) -> subprocess.CompletedProcess[str]:
    if importlib.util.find_spec("mypy") is None:
        pytest.skip("mypy is not installed (pip install -e '.[test]')")
    script = tmp_path / "uses_api.py"
    script.write_text(source)
    # --follow-imports=silent: the script is checked against p2cfg's real signatures,
    # while the rest of p2cfg is held to the project's own (non-strict) mypy settings
    cmd = [sys.executable, "-m", "mypy", "--strict", "--follow-imports=silent",
           "--no-error-summary", "--cache-dir", str(ROOT / ".mypy_cache" / "strict-api"),
           str(script), "p2cfg/__init__.py", "p2cfg/api.py", "p2cfg/calibrate/api.py",
           "p2cfg/identity.py"]
    return subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=110,
                          check=False)


def test_a_script_using_the_api_is_strict_clean(tmp_path: Path) -> None:
    result = _mypy(tmp_path, SCRIPT)
    assert result.returncode == 0, result.stdout + result.stderr


def test_the_types_are_real_not_any(tmp_path: Path) -> None:
    wrong = SCRIPT.replace("name: str = robot.identity.name", "name: int = robot.identity.name")
    result = _mypy(tmp_path, wrong)
    assert result.returncode == 1
    assert 'expression has type "str", variable has type "int"' in result.stdout
