"""Validation edge cases: readers that disagree, positions, each problem once, odd files, speed."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from p2cfg import yamlio
from p2cfg.cli import cli
from p2cfg.kinds import check as runner
from p2cfg.validation import report
from p2cfg.validation.schema import schema_for_kind
from p2cfg.yamlio import load_yaml
from tests.loadsafe import LOADED

ROOT = Path(__file__).resolve().parents[2]
HEAD = "kind: robot-name\nname: Rover\n"


def problems(text: str | bytes) -> list[tuple[int, int, str, str]]:
    doc = load_yaml(text)
    return [(p.line, p.column, p.dotted, p.code) for p in runner.check_doc(doc)]


TAB_CASES = [
    "k:\t1\n", "k: a\tb\n", "k: a \t# c\n", "\t\nk: 1\n", "k: 'a\tb'\n", "k: 1 # a\tb\n", "# \t\nk: 1\n",
    "k: {a: 1,\tb: 2}\n", "k: |\n  a\tb\n", 'k: "x #" \t# c\n', "k: 'x #'\t\n", "k: [1, '\t']\n",
    "k:\n  - a\t\n", "k: a#\tb\n", "k: 1\n\t# c\n", "k: 1\n  \t\nj: 2\n",
]


@pytest.mark.parametrize("text", TAB_CASES)
def test_tabs_are_judged_as_pure_pyyaml_judges_them(text):
    """LibYAML accepts tabs that PyYAML's own reader (and ruamel.yaml) reject: a file must not be
    valid or invalid depending on which one is installed."""
    try:
        yaml.compose(text, Loader=yaml.SafeLoader)
        expected = []
    except yaml.MarkedYAMLError as exc:
        assert exc.problem_mark is not None
        expected = [(exc.problem_mark.line + 1, exc.problem_mark.column + 1, "tab")]
    doc = load_yaml(text, require_mapping=False)
    assert [(p.line, p.column, p.code) for p in doc.problems] == expected


def test_tab_problem_is_the_same_without_libyaml():
    text = HEAD + "General settings:\n  RobotRadius:\t260.0\n"
    code = ("import sys, yaml\n"
            "for n in ('CSafeLoader', 'CLoader', 'CParser'):\n"
            "    if hasattr(yaml, n): delattr(yaml, n)\n"
            "from p2cfg import yamlio\n"
            "assert not yamlio.HAVE_LIBYAML\n"
            "d = yamlio.load_yaml(sys.stdin.read())\n"
            "print([(p.line, p.column, p.code, p.message) for p in d.problems])\n")
    pure = subprocess.run([sys.executable, "-c", code], input=text, capture_output=True, text=True,
                          check=True, timeout=60).stdout.strip()
    here = str([(p.line, p.column, p.code, p.message) for p in load_yaml(text).problems])
    assert pure == here
    assert "(4, 15, 'tab'" in here


@pytest.mark.parametrize("ch", ["\x85", "\u2028", "\u2029"])
def test_unicode_line_separators_cannot_hide_keys_in_comments(ch):
    # PyYAML/LibYAML read "RobotWidth: 5.0" as a key; an editor and YAML 1.2 readers see a comment
    text = HEAD + f"General settings:\n  RobotRadius: 1.0 # note{ch}  RobotWidth: 5.0\n"
    assert problems(text) == [(4, 26, "", "line-separator")]
    assert load_yaml(text.encode()).problems[0].code == "line-separator"


def test_unicode_in_comments_and_strings_is_fine():
    text = HEAD + "# ünïcødé ✓ 🤖\nLaser parameters:\n  LaserPort: 'COM1'  # 🤖 ü\n  LaserX: 2O\n"
    assert problems(text.encode()) == [(6, 11, "Laser parameters.LaserX", "schema-type")]


def test_a_duplicate_key_does_not_hide_a_problem_of_the_first_value():
    text = HEAD + "General settings:\n  RobotRadius: -5.0\n  RobotRadius: 3.0\n"
    assert problems(text) == [(4, 16, "General settings.RobotRadius", "schema-exclusiveMinimum"),
                              (5, 3, "General settings.RobotRadius", "duplicate-key")]


def test_an_ambiguous_value_is_reported_once():
    text = HEAD + "General settings:\n  RobotRadius: yes\n"
    assert problems(text) == [(4, 16, "General settings.RobotRadius", "ambiguous-scalar")]


def test_list_entries_are_named_by_index_at_their_own_line():
    text = HEAD + ("Sonar parameters:\n  SonarUnit:\n    - {index: 3, x: 1, 'y': 27, th: 10}\n"
                   "    - {index: 4, x: yes, 'y': 27}\n    - {index: 5, x: 1.5, 'y': 2, th: 1}\n")
    assert problems(text) == [
        (6, 7, "Sonar parameters.SonarUnit[4]", "missing-key"),
        (6, 21, "Sonar parameters.SonarUnit[4].x", "ambiguous-scalar"),
        (7, 21, "Sonar parameters.SonarUnit[5].x", "schema-type"),
    ]


def test_the_fast_checker_and_jsonschema_never_disagree_silently(monkeypatch):
    schema = schema_for_kind("robot-name")
    monkeypatch.setattr(schema, "fast", lambda v: False)
    found = runner.check_doc(load_yaml(HEAD), schema)
    assert [p.code for p in found] == ["schema"]


def test_text_and_bytes_are_read_alike():
    big = HEAD + "# " + "é" * (yamlio.MAX_BYTES // 2) + "\n"  # fewer characters than bytes
    assert len(big) < yamlio.MAX_BYTES < len(big.encode())
    assert [p.code for p in load_yaml(big).problems] == ["too-large"]
    assert [p.code for p in load_yaml(big.encode()).problems] == ["too-large"]
    # columns count characters, lines end at CR too
    for text in ("k: é\0\n", "a: 1\rk: é\0\n"):
        want = [(p.line, p.column) for p in load_yaml(text).problems]
        assert [(p.line, p.column) for p in load_yaml(text.encode()).problems] == want
    assert [(p.line, p.column) for p in load_yaml("a: 1\rk: é\0\n").problems] == [(2, 5)]
    assert [(p.line, p.column) for p in load_yaml("a: 1\rk: \x01\n").problems] == [(2, 4)]
    assert load_yaml(b"\xef\xbb\xbfa: 1\n").bom and load_yaml("\ufeffa: 1\n").bom


def test_positions_in_a_large_mapping_are_not_quadratic():
    n = 60_000
    doc = load_yaml("s:\n" + "".join(f"  k{i}: {i}\n" for i in range(n)))
    start = time.perf_counter()
    assert [doc.position(("s", f"k{i}"))[0] for i in range(0, n, 1)][-1] == n + 1
    assert time.perf_counter() - start < 5 + LOADED  # a linear scan per lookup took minutes


def test_a_fifo_in_a_directory_does_not_hang_validate(tmp_path):
    if not hasattr(os, "mkfifo"):
        pytest.skip("no FIFOs here")
    (tmp_path / "ok.yaml").write_text(HEAD)
    os.mkfifo(tmp_path / "pipe.yaml")
    (tmp_path / "loop").mkdir()
    os.symlink("..", tmp_path / "loop" / "up")
    out = subprocess.run([sys.executable, "-m", "p2cfg", "validate", str(tmp_path)], capture_output=True,
                         text=True, timeout=60, cwd=ROOT)
    assert out.stdout.splitlines() == [
        f"{tmp_path}/pipe.yaml:1:1: warning: not a regular file (a FIFO, socket or device); skipped",
        "ok: 1 file valid (1 warning)",
    ]
    assert out.returncode == 0


def test_unreadable_file_is_one_problem(tmp_path, monkeypatch):
    f = tmp_path / "a.yaml"
    f.write_text(HEAD)
    real_open = open

    def fake_open(path, *args, **kwargs):
        if str(path) == str(f):
            raise PermissionError(13, "Permission denied")
        return real_open(path, *args, **kwargs)

    monkeypatch.setattr(yamlio, "open", fake_open, raising=False)  # as root, chmod 000 is no help
    result = CliRunner().invoke(cli, ["validate", str(tmp_path)])
    assert result.output == f"{f}:1:1: cannot read: Permission denied\n1 problem in 1 file (1 checked)\n"
    assert result.exit_code == 1


def test_github_and_json_escape_special_characters(tmp_path):
    d = tmp_path / "a,b:c"
    d.mkdir()
    f = d / "x%,'y':z.yaml"
    f.write_text(HEAD + 'General settings:\n  "Bad%,:\\nKey": 1\n')
    result = CliRunner().invoke(cli, ["validate", "--format", "github", str(f)])
    path = str(f).replace("%", "%25").replace(":", "%3A").replace(",", "%2C")
    assert result.output == (f"::error file={path},line=4,col=3::General settings.Bad%25,:\\x0aKey: "
                             "unknown key\n1 problem in 1 file (1 checked)\n")
    result = CliRunner().invoke(cli, ["validate", "-f", "json", str(f)])
    data = json.loads(result.output)
    assert data["problems"][0]["file"] == str(f)
    assert data["problems"][0]["path"] == "General settings.Bad%,:\nKey"


def test_color_only_on_a_terminal_without_no_color(tmp_path):
    rep = runner.validate_paths([str(ROOT / "tests" / "validation" / "cases" / "invalid" / "wrong-type.yaml")])
    plain = list(report.text_lines(rep))
    colored = list(report.text_lines(rep, color=True))
    assert "\x1b[" not in "".join(plain) and "\x1b[" in colored[0]
    assert colored[-1] == plain[-1]  # the summary is never coloured
