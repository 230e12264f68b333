"""The case folders: every invalid case gives exactly its expected lines and exit 1."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

CASES = Path(__file__).parent / "cases"
INVALID = CASES / "invalid"
EXPECTED = json.loads((INVALID / "expected.json").read_text(encoding="utf-8"))
ROOT = Path(__file__).resolve().parents[2]


def run(*args: str):
    return CliRunner().invoke(cli, ["validate", *args], catch_exceptions=False)


def test_every_case_has_an_expectation():
    names = sorted(p.name for p in INVALID.iterdir() if p.name != "expected.json")
    assert names == sorted(EXPECTED)


@pytest.mark.parametrize("name", sorted(EXPECTED))
def test_invalid_case(name, monkeypatch):
    monkeypatch.chdir(INVALID)
    result = run("-q", name)
    assert result.exit_code == 1
    assert "Traceback" not in result.output
    assert result.output.splitlines() == EXPECTED[name]
    assert len(EXPECTED[name]) == 1  # one problem per case


def test_all_invalid_together_summary(monkeypatch):
    monkeypatch.chdir(INVALID)
    result = run(".")
    assert result.exit_code == 1
    lines = result.output.splitlines()
    n = len(EXPECTED)
    assert lines[-1] == f"{n} problems in {n} files ({n + 1} checked)"


def test_valid_cases(monkeypatch):
    monkeypatch.chdir(CASES / "valid")
    result = run(".")
    assert result.exit_code == 0, result.output
    assert result.output == "ok: 3 files valid\n"
    assert run("-q", ".").output == ""


def test_shipped_params_valid():
    if not list((ROOT / "params").glob("*.yaml")):
        pytest.skip("params/*.yaml not there yet")
    result = run("-q", str(ROOT / "params"))
    assert result.exit_code == 0, result.output


def test_json_format(monkeypatch):
    monkeypatch.chdir(INVALID)
    result = run("--format", "json", "out-of-range.yaml")
    assert result.exit_code == 1
    data = json.loads(result.output)
    assert data == {
        "valid": False,
        "files_checked": 1,
        "problem_count": 1,
        "problems": [
            {
                "file": "out-of-range.yaml",
                "line": 4,
                "column": 16,
                "path": "General settings.RobotRadius",
                "code": "schema-exclusiveMinimum",
                "severity": "error",
                "message": "-5.0 must be greater than 0 (mm)",
            }
        ],
        "ok": False,
        "error": {"code": "invalid", "message": "1 of 1 files are invalid", "exit": 1},
    }
    ok = CliRunner().invoke(cli, ["validate", "-o", "json", str(CASES / "valid")])
    assert ok.exit_code == 0 and json.loads(ok.output)["valid"] is True
    assert json.loads(ok.output)["ok"] is True


def test_github_format(monkeypatch):
    monkeypatch.chdir(INVALID)
    result = run("--format", "github", "unknown-key.yaml", "bad-yaml.yaml")
    assert result.exit_code == 1
    assert result.output.splitlines() == [
        "::error file=unknown-key.yaml,line=4,col=3::General settings.RobtRadius: unknown key — did you mean RobotRadius?",
        "::error file=bad-yaml.yaml,line=5,col=13::YAML syntax error: while parsing a flow sequence, did not find"
        " expected ',' or ']'",
        "2 problems in 2 files (2 checked)",
    ]


def test_github_format_prints_the_summary_on_success_too() -> None:
    """issue 22: nothing at all on success left the job's log empty."""
    result = run("--format", "github", str(CASES / "valid"))
    assert (result.exit_code, result.output) == (0, "ok: 3 files valid\n")


def test_no_colour_when_not_a_tty(monkeypatch):
    monkeypatch.chdir(INVALID)
    assert "\x1b[" not in run("wrong-type.yaml").output


def test_missing_path_and_empty_dir(tmp_path):
    result = run(str(tmp_path / "nope.yaml"), str(tmp_path))
    assert result.exit_code == 1
    assert result.output.splitlines()[:2] == [
        f"{tmp_path / 'nope.yaml'}:1:1: no such file or directory",
        f"{tmp_path}:1:1: no *.yaml, *.yml or *.rop files in this directory",
    ]


def test_schema_option_and_bad_schema(tmp_path):
    schema = tmp_path / "s.json"
    schema.write_text(json.dumps({"type": "object", "properties": {"a": {"type": "integer", "maximum": 3}},
                                  "additionalProperties": False}))
    f = tmp_path / "x.yaml"
    f.write_text("a: 5\n")
    result = run("-q", "--schema", str(schema), str(f))
    assert result.exit_code == 1
    assert result.output == f"{f}:1:4: a: 5 is greater than the maximum 3\n"
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"type": "objekt"}))
    result = CliRunner().invoke(cli, ["validate", "--schema", str(bad), str(f)])
    assert result.exit_code == 1
    assert result.output.startswith(f"p2cfg: error: {bad} is not a valid JSON Schema at type:")


def test_ref_to_neighbour_schema_resolved_locally(tmp_path):
    (tmp_path / "defs.json").write_text(json.dumps({"$defs": {"small": {"type": "integer", "maximum": 3}}}))
    (tmp_path / "main.json").write_text(json.dumps({"type": "object",
                                                    "properties": {"a": {"$ref": "defs.json#/$defs/small"}}}))
    f = tmp_path / "x.yaml"
    f.write_text("a: 9\n")
    result = run("-q", "--schema", str(tmp_path / "main.json"), str(f))
    assert result.output == f"{f}:1:4: a: 9 is greater than the maximum 3\n"


def test_compound_error_best_match(tmp_path):
    schema = tmp_path / "s.json"
    schema.write_text(json.dumps({"type": "object", "properties": {
        "a": {"anyOf": [{"type": "integer", "minimum": 10}, {"type": "string", "maxLength": 1}]}}}))
    f = tmp_path / "x.yaml"
    f.write_text("a: 5\n")
    result = run("-q", "--schema", str(schema), str(f))
    assert result.exit_code == 1
    assert result.output == f"{f}:1:4: a: 5 is less than the minimum 10 (1 more error)\n"


def test_parallel_and_serial_agree(tmp_path):
    src = (INVALID / "wrong-type.yaml").read_text()
    good = (CASES / "valid" / "Rover.yaml").read_text()
    for i in range(80):
        text = src if i % 10 == 3 else good.replace("name: Rover", f"name: R{i}")
        (tmp_path / f"f{i:03d}.yaml").write_text(text.replace("name: WrongType", f"name: W{i}"))
    serial = run("-j", "1", str(tmp_path))
    parallel = run("-j", "2", str(tmp_path))
    assert serial.exit_code == parallel.exit_code == 1
    assert serial.output == parallel.output
    assert serial.output.splitlines()[-1] == "8 problems in 8 files (80 checked)"
