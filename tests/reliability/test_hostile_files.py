"""Hostile files (tests/data/hostile/files.yaml, plus cases made at run time) through every
command that reads them: validate, params show/get/set, lookup --name, aria import.

Each must end cleanly: the documented exit code, a message naming the problem, no
traceback, no raw control character on the terminal, bounded time, and a refused edit
leaves the file as it was.
"""

from __future__ import annotations

import os
import shutil
import sys
import time
from pathlib import Path
from typing import Any

import pytest
import yaml
from click.testing import CliRunner

from tests.reliability import matrix
from tests.reliability.make_corpus import DATA

FILES = DATA / "files"
MANIFEST = yaml.safe_load((DATA / "files.yaml").read_text())["cases"]
SHIPPED_PARAMS = matrix.ROOT / "params"


def need(command: str) -> None:
    why = matrix.command_available(command)
    if why:
        pytest.skip(why)


def invoke(args: list[str], limit: float = 10.0) -> tuple[int, str, str]:
    """Run the CLI in-process; a foreign exception (a traceback in real life) fails the test."""
    from p2cfg.cli import cli

    t0 = time.monotonic()
    result = CliRunner().invoke(cli, args)
    secs = time.monotonic() - t0
    if result.exception is not None and not isinstance(result.exception, SystemExit):
        import traceback

        tb = "".join(traceback.format_exception(result.exception))
        pytest.fail(f"p2cfg {' '.join(args)} raised {result.exception!r} (a traceback):\n{tb}")
    out, err = result.stdout, result.stderr
    for stream in (out, err):
        assert "\x1b" not in stream and "\x07" not in stream, f"raw control character printed: {stream!r}"
    assert secs < limit, f"took {secs:.1f} s"
    return result.exit_code, out, err


def check(want: dict[str, Any], got: tuple[int, str, str]) -> None:
    code, out, err = got
    assert code == want["exit"], f"exit {code}, expected {want['exit']}\n--- stdout\n{out}\n--- stderr\n{err}"
    if code != 0 and code != 1 or (code == 1 and not out.strip()):
        assert "p2cfg: error:" in err or out.strip(), "failed without a message"
    if "says" in want:
        assert want["says"].lower() in (out + err).lower(), f"{want['says']!r} not in output:\n{out}\n{err}"


def _cases(key: str) -> list[Any]:
    return [pytest.param(c, id=c["name"]) for c in MANIFEST if key in c]


def _paths(case: dict[str, Any], tmp_path: Path) -> list[str]:
    files = case["file"] if isinstance(case["file"], list) else [case["file"]]
    out = []
    for rel in files:
        dst = tmp_path / rel
        dst.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(FILES / rel, dst)
        out.append(str(dst))
    return out


@pytest.mark.parametrize("case", _cases("validate"))
def test_validate(case: dict[str, Any], tmp_path: Path) -> None:
    need("validate")
    check(case["validate"], invoke(["validate", *_paths(case, tmp_path)]))


@pytest.mark.parametrize("case", _cases("show"))
def test_params_show(case: dict[str, Any], tmp_path: Path) -> None:
    need("params")
    check(case["show"], invoke(["params", "show", *_paths(case, tmp_path)]))


@pytest.mark.parametrize("case", _cases("get"))
def test_params_get(case: dict[str, Any], tmp_path: Path) -> None:
    need("params")
    check(case["get"], invoke(["params", "get", *_paths(case, tmp_path), case["get"]["key"]]))


@pytest.mark.parametrize("case", _cases("set"))
def test_params_set(case: dict[str, Any], tmp_path: Path) -> None:
    need("params")
    (path,) = _paths(case, tmp_path)
    before = Path(path).read_bytes()
    got = invoke(["params", "set", path, case["set"]["assign"]])
    check(case["set"], got)
    if got[0] != 0:
        assert Path(path).read_bytes() == before, "a refused edit changed the file"
    leftovers = [p.name for p in Path(path).parent.iterdir() if p.name.startswith(".")]
    assert not leftovers, f"temporary files left behind: {leftovers}"


@pytest.mark.parametrize("case", _cases("import"))
def test_aria_import(case: dict[str, Any], tmp_path: Path) -> None:
    need("aria")
    (path,) = _paths(case, tmp_path)
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    got = invoke(["aria", "import", path, "--to", str(out_dir)])
    check(case["import"], got)
    written = sorted(p.name for p in out_dir.iterdir())
    if got[0] != 0:
        assert written == [], f"a refused import wrote {written}"


# ------------------------------------------------------------------ made at run time


def test_fifty_megabyte_file_is_refused_quickly(tmp_path: Path) -> None:
    need("validate")
    need("params")
    big = tmp_path / "big.yaml"
    with open(big, "wb") as fh:
        fh.write(b"kind: robot-name\nname: Big\n")
        fh.write(b"# padding padding padding padding padding padding padding padding padding\n" * 700_000)
    assert big.stat().st_size > 50_000_000
    before = big.stat().st_mtime_ns
    for args, code, says in (
        (["validate", str(big)], 1, "larger than"),
        (["params", "show", str(big)], 1, "larger than"),
        (["params", "get", str(big), "name"], 1, "larger than"),
        (["params", "set", str(big), "RobotRadius=250"], 1, "larger than"),
    ):
        check({"exit": code, "says": says}, invoke(args, limit=5.0))
    assert big.stat().st_mtime_ns == before


DEEP = {  # collections nested 50,000 deep: LibYAML's composer recursed in C and crashed
    "flow-list": "kind: robot-name\nname: " + "[" * 50_000 + "]" * 50_000 + "\n",
    "flow-map": "kind: robot-name\nname: " + "{a: " * 50_000 + "1" + "}" * 50_000 + "\n",
    "block-list": "kind: robot-name\nname:\n" + "- " * 50_000 + "x\n",
}


@pytest.mark.parametrize("shape", sorted(DEEP))
def test_deeply_nested_files_are_refused_not_a_crash(shape: str, tmp_path: Path) -> None:
    """In a subprocess: the crash was a segmentation fault, which would take pytest down."""
    need("validate")
    path = tmp_path / "deep.yaml"
    path.write_text(DEEP[shape])
    before = path.read_bytes()
    for args in (["validate", str(path)], ["params", "set", str(path), "name=Deep"]):
        code, out, err, _secs = matrix.run([sys.executable, "-m", "p2cfg", *args], limit=60)
        assert code == 1, f"p2cfg {args[0]} exited {code}\n{out}\n{err}"
        assert "too deeply nested" in out + err and "Traceback" not in err
    assert path.read_bytes() == before


def test_deep_indentation_alone_is_not_refused(tmp_path: Path) -> None:
    """A long run of spaces makes the cheap bound look; the real depth is what counts."""
    from p2cfg.yamlio import MAX_NESTING, load_yaml

    text = "kind: robot-name\nname: Rover\ncomment: >\n" + " " * (MAX_NESTING + 10) + "x\n"
    assert load_yaml(text).problems == []
    nested = "kind: robot-name\nname:\n" + "".join(" " * i + f"k{i}:\n" for i in range(1, 600))
    assert [p.code for p in load_yaml(nested).problems] == ["too-large"]


def test_fifty_megabyte_p_file_is_refused(tmp_path: Path) -> None:
    need("aria")
    big = tmp_path / "Big.p"
    with open(big, "wb") as fh:
        fh.write(b"Section General settings\n" + b"RobotRadius 250\n" * 3_200_000)
    (tmp_path / "out").mkdir()
    check({"exit": 1, "says": "too large"}, invoke(["aria", "import", str(big), "--to", str(tmp_path / "out")],
                                                     limit=5.0))


def _params_dir(tmp_path: Path) -> Path:
    d = tmp_path / "params"
    d.mkdir()
    shutil.copyfile(SHIPPED_PARAMS / "p3dx-sh.yaml", d / "p3dx-sh.yaml")
    return d


@pytest.mark.parametrize("target_kind", ["yaml", "p"])
def test_lookup_refuses_symlink_out_of_params_dir(tmp_path: Path, target_kind: str) -> None:
    need("lookup")
    d = _params_dir(tmp_path)
    secret = tmp_path / f"secret.{target_kind}"
    secret.write_text("kind: robot-name\nname: Evil\n" if target_kind == "yaml" else "Section General settings\n")
    (d / f"Evil.{target_kind}").symlink_to(secret)
    check({"exit": 1, "says": "outside the params directory"},
          invoke(["lookup", "--subclass", "p3dx-sh", "--name", "Evil", "--params-dir", str(d)]))


def test_lookup_refuses_subclass_symlink_out_of_params_dir(tmp_path: Path) -> None:
    need("lookup")
    d = tmp_path / "params"
    d.mkdir()
    (d / "p3dx-sh.yaml").symlink_to(SHIPPED_PARAMS / "p3dx-sh.yaml")
    check({"exit": 1, "says": "outside the params directory"},
          invoke(["lookup", "--subclass", "p3dx-sh", "--params-dir", str(d)]))


def test_lookup_follows_symlink_inside_params_dir(tmp_path: Path) -> None:
    need("lookup")
    d = _params_dir(tmp_path)
    (d / "Real.yaml").write_text("kind: robot-name\nname: Real\nGeneral settings:\n  RobotRadius: 260.0\n")
    (d / "Alias.yaml").symlink_to(d / "Real.yaml")
    code, out, err = invoke(["lookup", "--subclass", "p3dx-sh", "--name", "Alias", "--params-dir", str(d)])
    assert code == 0, err


NAMES = [
    ("../../etc/passwd", "path separator"),
    ("/etc/passwd", "path separator"),
    ("..", "directory"),
    ("a\\b", "path separator"),
    ("nul\x00byte", "control character"),
    ("\x1b[2J", "control character"),
    ("\x1b]0;title\x07", "control character"),
    ("R" * 5000, "characters long"),
    ("", "empty name"),  # exit 0: a warning, no name file read (see below)
]


@pytest.mark.parametrize("name,says", NAMES, ids=["traversal", "absolute", "dotdot", "backslash", "nul",
                                                   "esc-clear", "esc-title", "long", "empty"])
def test_lookup_name_cannot_escape(name: str, says: str, tmp_path: Path) -> None:
    need("lookup")
    d = _params_dir(tmp_path)
    check({"exit": 0 if name == "" else 1, "says": says},
          invoke(["lookup", "--subclass", "p3dx-sh", "--name", name, "--params-dir", str(d)]))


def test_lookup_name_via_subprocess_no_traceback(tmp_path: Path) -> None:
    """The same, in a real process (a traceback shows only there)."""
    need("lookup")
    d = _params_dir(tmp_path)
    code, out, err, _ = matrix.run(matrix.p2cfg_argv() + ["lookup", "--subclass", "p3dx-sh", "--name",
                                                          "../../etc/passwd", "--params-dir", str(d)])
    assert code == 1 and "Traceback" not in err and "p2cfg: error:" in err, err


def test_lookup_two_override_files_for_one_name(tmp_path: Path) -> None:
    """Rover.yaml and Rover.p: p2cfg documents '<stem>.yaml, else <stem>.p', so the YAML wins."""
    need("lookup")
    d = _params_dir(tmp_path)
    (d / "Rover.yaml").write_text("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 260.0\n")
    (d / "Rover.p").write_text("Section General settings\nRobotRadius 300\n")
    code, out, err = invoke(["lookup", "--subclass", "p3dx-sh", "--name", "Rover", "--params-dir", str(d)])
    assert code == 0, err
    assert "Rover.yaml" in out


def test_lookup_name_file_not_a_mapping(tmp_path: Path) -> None:
    need("lookup")
    d = _params_dir(tmp_path)
    shutil.copyfile(FILES / "not-a-mapping.yaml", d / "Rover.yaml")
    check({"exit": 1, "says": "mapping"},
          invoke(["lookup", "--subclass", "p3dx-sh", "--name", "Rover", "--params-dir", str(d)]))


def test_lookup_binary_name_file(tmp_path: Path) -> None:
    need("lookup")
    d = _params_dir(tmp_path)
    shutil.copyfile(FILES / "aria" / "binary.p", d / "Rover.p")
    check({"exit": 1, "says": "not a text file"},
          invoke(["lookup", "--subclass", "p3dx-sh", "--name", "Rover", "--params-dir", str(d)]))


def test_aria_import_refuses_to_write_through_symlink(tmp_path: Path) -> None:
    need("aria")
    src = tmp_path / "Rover.p"
    src.write_text("Section General settings\nRobotRadius 300\n")
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    victim = tmp_path / "victim.txt"
    victim.write_text("precious\n")
    (out_dir / "Rover.yaml").symlink_to(victim)
    check({"exit": 2, "says": "symbolic link"}, invoke(["aria", "import", str(src), "--to", str(out_dir)]))
    assert victim.read_text() == "precious\n"


def test_aria_import_name_that_escapes(tmp_path: Path) -> None:
    """A .p file named with a control character: its stem cannot name the YAML file."""
    need("aria")
    src = tmp_path / "bad\x1bname.p"
    src.write_text("Section General settings\nRobotRadius 300\n")
    (tmp_path / "out").mkdir()
    check({"exit": 1, "says": "control character"},
          invoke(["aria", "import", str(src), "--to", str(tmp_path / "out")]))
    assert os.listdir(tmp_path / "out") == []


def test_params_set_through_symlink(tmp_path: Path) -> None:
    need("params")
    real = tmp_path / "elsewhere" / "Rover.yaml"
    real.parent.mkdir()
    real.write_text("kind: robot-name\nname: Rover\nGeneral settings:\n  RobotRadius: 260.0\n")
    d = tmp_path / "params"
    d.mkdir()
    link = d / "Rover.yaml"
    link.symlink_to(real)
    code, out, err = invoke(["params", "set", str(link), "RobotRadius=261"])
    assert link.is_symlink(), "the symbolic link was replaced by a regular file"
    assert code == 2 and "symbolic link" in err
    assert "261" not in real.read_text()


def test_a_deep_schema_or_a_recursive_one_over_deep_data_is_an_error_not_a_traceback(
        tmp_path: Path) -> None:
    need("validate")
    import json

    data = tmp_path / "deep.yaml"
    data.write_text("a: " + "[" * 300 + "1" + "]" * 300 + "\n")  # well under MAX_NESTING
    recursive = tmp_path / "recursive.schema.json"
    recursive.write_text(json.dumps({"additionalProperties": {"$ref": "#/$defs/l"}, "$defs": {
        "l": {"items": {"$ref": "#/$defs/l"}, "type": ["array", "string"]}}}))
    code, out, _err = invoke(["validate", "--schema", str(recursive), str(data)])
    assert code == 1 and "nested too deeply to check against its schema" in out
    for depth, says in ((300, "nested too deeply to use"), (50_000, "nested too deeply to read")):
        deep = tmp_path / f"deep{depth}.schema.json"
        deep.write_text('{"properties": {"a": ' * depth + "{}" + "}}" * depth)
        code, _out, err = invoke(["validate", "--schema", str(deep), str(data)])
        assert code == 1 and says in err, err


def test_a_stray_recursion_error_is_a_message_and_one_json_document(monkeypatch) -> None:
    """The readers refuse deep input first; the CLI's edge still never prints a traceback."""
    import json

    from p2cfg.kinds import check as runner

    def deep(*_args, **_kwargs):
        raise RecursionError("maximum recursion depth exceeded")

    monkeypatch.setattr(runner, "validate_paths", deep)
    code, out, err = invoke(["validate", "-o", "json", str(SHIPPED_PARAMS / "p3dx-sh.yaml")])
    assert code == 1
    assert err.startswith("p2cfg: error: the input is nested too deeply to process\n")
    assert json.loads(out)["error"] == {"code": "invalid-params", "exit": 1, "hint": (
        "a parameter file or schema needs no more than a few levels"),
        "message": "the input is nested too deeply to process"}
