"""p2cfg lookup / p2cfg aria import|export, through click."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from click.testing import CliRunner

from p2cfg.cli import cli

REPO = Path(__file__).resolve().parents[2]
SHIPPED = REPO / "params"


def run(*args: str, env: dict | None = None):
    runner = CliRunner()
    return runner.invoke(cli, list(args), env=env or {}, catch_exceptions=False)


def _stderr(result) -> str:
    try:
        return result.stderr
    except ValueError:  # click < 8.2 with mixed output
        return result.output


def test_lookup_text(params_dir):
    shutil.copy(SHIPPED / "p3dx-sh.yaml", params_dir)
    r = run("lookup", "--class", "Pioneer", "--subclass", "P3DX-SH", "--name", "Rover")
    assert r.exit_code == 0
    assert r.stdout.splitlines() == [
        "robot: class Pioneer, subclass P3DX-SH, name Rover",
        f"params directory: {params_dir}",
        f"1. subclass found   {params_dir}/p3dx-sh.yaml",
        "   ARIA loads params/p3dx-sh.p for subclass 'P3DX-SH' (lower-cased, as ARIA does)",
        f"2. name     missing {params_dir}/Rover.yaml",
        "   no file for robot name 'Rover'; ARIA tries params/Rover.p (exact case)",
        f"defaults: built-in, as in {SHIPPED}/p3dx-sh.yaml",
    ]


def test_lookup_json(params_dir):
    r = run(
        "lookup",
        "--class",
        "Pioneer",
        "--subclass",
        "researchPB",
        "--params-dir",
        str(SHIPPED),
        "-o",
        "json",
    )
    assert r.exit_code == 0
    d = json.loads(r.stdout)
    assert list(d) == ["robot", "files", "warnings", "effective"]
    assert d["files"] == [
        {
            "path": f"{SHIPPED}/researchPB.yaml",
            "role": "subclass",
            "exists": True,
            "reason": "found by a case-insensitive match; ARIA looks for params/researchpb.p and, on a "
            "case-sensitive filesystem (Linux), does not find this file",
        }
    ]
    assert len(d["warnings"]) == 1
    assert d["effective"]["General settings"]["Subclass"] == "researchPB"


def test_lookup_effective_yaml(params_dir):
    r = run("lookup", "--subclass", "p3dx-sh", "--effective")
    assert r.exit_code == 0
    assert "# p2cfg robot parameters: effective parameters for p3dx-sh" in r.stdout
    assert "  RobotRadius: 250.0            # mm" in r.stdout


def test_lookup_unknown_subclass(params_dir):
    r = run("lookup", "--subclass", "p3dx-shh")
    assert r.exit_code == 1
    assert r.stdout == ""
    err = _stderr(r).splitlines()
    assert err[0].startswith("p2cfg: error: unknown subclass 'p3dx-shh'")
    assert "did you mean p3dx-sh" in err[0]
    assert err[1] == "  hint: check the subclass, or add a type file for it to the params directory"


def test_lookup_hostile_name_is_escaped(params_dir):
    r = run("lookup", "--subclass", "p3dx-sh", "--name", "../\x1b[2J")
    assert r.exit_code == 1
    err = _stderr(r)
    assert "\x1b" not in err
    assert err.startswith(
        "p2cfg: error: the robot name '../\\x1b[2J' contains '/' (a path separator)"
    )


def test_lookup_live_robot(params_dir, monkeypatch):
    import contextlib
    import types

    import p2cfg.api

    calls = []

    @contextlib.contextmanager
    def fake(url, timeout=5.0, baud=None, allow_motion=False, *, trace=None, log=None):
        calls.append((url, baud, timeout))
        yield types.SimpleNamespace(identity=types.SimpleNamespace(
            name="Rover", robot_class="Pioneer", subclass="P3AT-SH"))

    monkeypatch.setattr(p2cfg.api, "connect", fake)
    r = run("--port", "socket://127.0.0.1:1", "--baud", "9600", "lookup", "-o", "json")
    assert r.exit_code == 0, r.output
    assert calls == [("socket://127.0.0.1:1", [9600], 5.0)]
    d = json.loads(r.stdout)
    assert d["robot"]["subclass"] == "P3AT-SH" and d["robot"]["name"] == "Rover"


def test_aria_import_export_round_trip(tmp_path, shipped_p_files):
    src = next(p for p in shipped_p_files if p.name == "p3dx-sh.p")
    ydir, pdir = tmp_path / "y", tmp_path / "p"
    ydir.mkdir()
    pdir.mkdir()
    r = run("aria", "import", str(src), "--to", str(ydir))
    assert r.exit_code == 0
    assert r.stdout == f"written: {ydir}/p3dx-sh.yaml (robot-type)\n"
    assert (ydir / "p3dx-sh.yaml").read_bytes() == (SHIPPED / "p3dx-sh.yaml").read_bytes()
    r = run("aria", "import", str(src), "--to", str(ydir))
    assert r.stdout == f"unchanged: {ydir}/p3dx-sh.yaml (robot-type)\n"
    r = run("aria", "export", str(ydir / "p3dx-sh.yaml"), "--to", str(pdir))
    assert r.exit_code == 0
    assert r.stdout == f"written: {pdir}/p3dx-sh.p (robot-type)\n"
    assert (pdir / "p3dx-sh.p").read_bytes() == src.read_bytes()


def test_aria_export_refuses_to_overwrite(tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "p3dx-sh.p").write_text("hand edits\n")
    r = run("aria", "export", str(SHIPPED / "p3dx-sh.yaml"), "--to", str(out))
    assert r.exit_code == 1
    assert _stderr(r).splitlines() == [
        f"p2cfg: error: {out}/p3dx-sh.p: exists and differs; not overwritten",
        "  hint: use --force to replace it",
    ]
    assert (out / "p3dx-sh.p").read_text() == "hand edits\n"
    r = run("aria", "export", str(SHIPPED / "p3dx-sh.yaml"), "--to", str(out), "--force")
    assert r.exit_code == 0
    assert (out / "p3dx-sh.p").read_text().startswith("ConfigVersion 2.0\n")


def test_aria_import_partial_and_broken(tmp_path, aria_data):
    args = ["aria", "import", str(aria_data / "hand-edited.p"), str(aria_data / "bad-value.p"),
            "--to", str(tmp_path)]
    r = run(*args)
    assert r.exit_code == 1
    # several files: one summary, the error, no wall of warnings
    assert r.stdout.splitlines() == [
        f"2 files imported into {tmp_path}: 1 robot-name (1 written, 0 unchanged, 1 failed)",
        "warnings (9):",
        "  2  sonar lines ARIA reads differently",
        "  2  unknown or misplaced keys (ARIA ignores them)",
        "  1  keys above the first Section line (ARIA never applies them)",
        "  1  keys without a value (ARIA keeps the earlier value)",
        "  1  text ARIA ignores (after a value, or a wrapped comment without ';')",
        "  1  repeated keys (the last value wins)",
        "  1  unknown sections (ARIA keeps the lines without effect)",
    ]
    assert _stderr(r).splitlines() == [
        f"p2cfg: error: {aria_data}/bad-value.p:3: 'abc' is not a number (and 1 more problem)",
        "(p2cfg -v aria ... lists every file and its warnings)",
    ]
    text = (tmp_path / "hand-edited.yaml").read_text()
    assert text.startswith(
        "# p2cfg robot parameters: hand-edited (robot name)\nkind: robot-name\nname: hand-edited\n"
    )
    # -v: every file and warning, then the summary
    r = run("-v", *args)
    assert r.exit_code == 1
    assert r.stdout.splitlines()[0] == f"unchanged: {tmp_path}/hand-edited.yaml (robot-name)"
    assert r.stdout.splitlines()[1].startswith("2 files imported into")
    err = _stderr(r)
    assert f"warning: {aria_data}/hand-edited.p:10: unknown key 'RobotRaduis'" in err
    assert len([line for line in err.splitlines() if line.startswith("warning: ")]) == 9


def test_aria_import_json(tmp_path, aria_data):
    r = run("aria", "import", str(aria_data / "old-layout.p"), "--to", str(tmp_path), "-o", "json")
    assert r.exit_code == 0
    d = json.loads(r.stdout)
    assert d == {
        "ok": True,
        "files": [
            {
                "source": str(aria_data / "old-layout.p"),
                "target": str(tmp_path / "old-layout.yaml"),
                "status": "written",
                "kind": "robot-name",
                "warnings": [],
            }
        ],
        "failed": 0,
        "summary": {
            "files": 1,
            "kinds": {"robot-type": 0, "robot-name": 1},
            "written": 1,
            "unchanged": 0,
            "failed": 0,
            "warnings": {},
        },
        "created": False,
    }


def test_aria_import_garbage(tmp_path):
    g = tmp_path / "garbage.p"
    g.write_bytes(bytes(range(256)) * 100)
    r = run("aria", "import", str(g), "--to", str(tmp_path))
    assert r.exit_code == 1
    assert _stderr(r) == f"p2cfg: error: {g}:1: not a text file: control byte 0x00 (binary data?)\n"


def test_aria_export_not_a_mapping(tmp_path):
    y = tmp_path / "list.yaml"
    y.write_text("- 1\n- 2\n")
    r = run("aria", "export", str(y), "--to", str(tmp_path))
    assert r.exit_code == 1
    assert _stderr(r) == (
        f"p2cfg: error: {y}:1:1: the document is a list, not a mapping of sections\n"
    )


def test_help_has_examples():
    for args in (["lookup", "--help"], ["aria", "import", "--help"], ["aria", "export", "--help"]):
        r = run(*args)
        assert r.exit_code == 0
        assert "Examples:" in r.stdout
