"""p2cfg.yamlio: typing, problems, positions, atomic writes (including killed writes)."""

from __future__ import annotations

import os
import signal
import stat
import subprocess
import sys
import time

import pytest

from p2cfg import yamlio
from p2cfg.errors import ParamFileError
from p2cfg.params.io import atomic_write  # moved from p2cfg.yamlio (issue 25: a writer is domain)
from p2cfg.yamlio import load_yaml
from tests.loadsafe import peak_bytes

TYPED = [
    ("true", True), ("False", False), ("null", None), ("~", None), ("", None),
    ("12", 12), ("-3", -3), ("0", 0), ("0x1F", 31), ("1.5", 1.5), ("-0.25", -0.25), ("250.0", 250.0),
    ("1.0e+3", 1000.0), (".inf", float("inf")), ("-.inf", float("-inf")),
    ("2001-12-14", "2001-12-14"), ("Pioneer", "Pioneer"), ("/dev/ttyUSB0", "/dev/ttyUSB0"),
    ("none", "none"), ("p3dx-sh", "p3dx-sh"),
]
AMBIGUOUS = ["yes", "No", "on", "OFF", "y", "n", "017", "-08", "0o17", "0b101", "1_000", "1:30", "1e3",
             "1.5e3", "=", "<<"]


@pytest.mark.parametrize("text,value", TYPED)
def test_yaml12_typing(text, value):
    doc = load_yaml(f"k: {text}\n", require_mapping=True)
    assert doc.problems == []
    assert doc.data["k"] == value and type(doc.data["k"]) is type(value)


@pytest.mark.parametrize("text", AMBIGUOUS)
def test_ambiguous_scalars_are_problems_and_strings(text):
    doc = load_yaml(f"k: {text}\n")
    assert doc.data == {"k": text}
    assert [(p.line, p.column, p.code) for p in doc.problems] == [(1, 4, "ambiguous-scalar")]
    assert "quote it" in doc.problems[0].message
    quoted = load_yaml(f"k: '{text}'\n")
    assert quoted.problems == [] and quoted.data == {"k": text}


def test_nan():
    doc = load_yaml("k: .nan\n")
    assert doc.data["k"] != doc.data["k"]


def test_keys_are_strings_and_tags():
    doc = load_yaml("1: a\ntrue: b\n")
    assert doc.data == {"1": "a", "true": "b"} and doc.problems == []
    doc = load_yaml("k: !!str 017\nj: !!binary aGk=\n")
    assert doc.data["k"] == "017"
    assert [p.code for p in doc.problems] == ["tag"]


def test_duplicate_key_names_both_lines():
    doc = load_yaml("a: 1\nb: 2\na: 3\n")
    assert doc.data == {"a": 1, "b": 2}
    [p] = doc.problems
    assert (p.line, p.column, p.path) == (3, 1, ("a",))
    assert "line 3; first at line 1" in p.message


def test_alias_bomb_fails_fast():
    lines = ["a: &a [" + ",".join(["x"] * 10) + "]"]
    for i in range(40):
        prev = "a" if i == 0 else f"n{i - 1}"
        lines.append(f"n{i}: &n{i} [" + ",".join([f"*{prev}"] * 10) + "]")
    with peak_bytes() as peak:
        doc = load_yaml("\n".join(lines))
    assert peak.bytes < 16 * 1024 * 1024  # refused, not expanded (10**41 nodes)
    assert [p.code for p in doc.problems] == ["alias"]
    assert doc.data is None


def test_positions_and_marks():
    text = "# c\nGeneral settings:\n  RobotRadius: 250.0   # mm\n  Name: \"é x\"\nL:\n  - {index: 3, x: 7}\n"
    doc = load_yaml(text)
    assert doc.position(("General settings", "RobotRadius")) == (3, 16)
    assert doc.position(("General settings", "RobotRadius"), key=True) == (3, 3)
    assert doc.position(("L", 0, "x")) == (6, 19)
    assert doc.position(("nope", "x")) == (2, 1)  # the nearest ancestor: the document
    node = doc.node(("General settings", "Name"))
    start, end = doc.span(node)
    assert text[start:end] == '"é x"'


@pytest.mark.parametrize("raw,code,line,col", [
    (b"a: 1\n\xff\n", "encoding", 2, 1),
    (b"a: 1\nb: \x00\n", "binary", 2, 4),
    (b"", "empty", 1, 1),
    (b"# only a comment\n", "empty", 1, 1),
    (b"- 1\n", "not-mapping", 1, 1),
    (b"just text\n", "not-mapping", 1, 1),
    (b"a: [1\n", "syntax", 2, 1),
    (b"a: 1\n---\nb: 2\n", "syntax", 2, 1),
    (b"a: \x07\n", "control-char", 1, 4),
])
def test_bad_files_are_problems(raw, code, line, col):
    doc = load_yaml(raw, "f.yaml")
    assert [(p.code, p.line, p.column) for p in doc.problems] == [(code, line, col)]


def test_size_cap(monkeypatch):
    monkeypatch.setattr(yamlio, "MAX_BYTES", 10)
    assert [p.code for p in load_yaml(b"a: 1\nb: 2\nc: 3\n").problems] == ["too-large"]


def test_bom_is_dropped():
    assert load_yaml(b"\xef\xbb\xbfa: 1\n").data == {"a": 1}


def test_read_yaml_errors(tmp_path):
    with pytest.raises(ParamFileError, match="cannot read"):
        yamlio.read_yaml(tmp_path / "missing.yaml")


def test_atomic_write_keeps_mode(tmp_path):
    f = tmp_path / "a.yaml"
    f.write_text("old\n")
    os.chmod(f, 0o640)
    atomic_write(f, "new\n")
    assert f.read_text() == "new\n"
    assert stat.S_IMODE(os.stat(f).st_mode) == 0o640
    assert [p.name for p in tmp_path.iterdir()] == ["a.yaml"]


@pytest.mark.parametrize("step", ["write", "fsync", "replace"])
def test_atomic_write_failure_leaves_old_file(tmp_path, monkeypatch, step):
    f = tmp_path / "a.yaml"
    f.write_text("old\n")

    def boom(*a, **k):
        raise OSError(5, "injected")

    monkeypatch.setattr(yamlio.os, step, boom)
    with pytest.raises(ParamFileError, match="injected"):
        atomic_write(f, "new\n" * 1000)
    assert f.read_text() == "old\n"
    assert [p.name for p in tmp_path.iterdir()] == ["a.yaml"]


WRITER = """
import sys
from p2cfg.params.io import atomic_write
path = sys.argv[1]
big = [("A" * 200 + "\\n") * 20000, ("B" * 200 + "\\n") * 20000]
print("ready", flush=True)
i = 0
while True:
    atomic_write(path, big[i % 2])
    i += 1
"""


def test_killed_writer_leaves_a_whole_file(tmp_path):
    f = tmp_path / "a.yaml"
    old = ("A" * 200 + "\n") * 20000
    new = ("B" * 200 + "\n") * 20000
    f.write_text(old)
    import random

    rng = random.Random(5)
    for _ in range(6):
        proc = subprocess.Popen([sys.executable, "-c", WRITER, str(f)], stdout=subprocess.PIPE)
        assert proc.stdout.readline().strip() == b"ready"
        time.sleep(rng.uniform(0.0, 0.15))  # a random moment to kill at, not a wait for a result
        proc.send_signal(signal.SIGKILL)
        proc.wait()
        proc.stdout.close()
        assert f.read_text() in (old, new)
