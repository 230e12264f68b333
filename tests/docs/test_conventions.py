"""The conventions of docs/development.md, "Examples are tests", as the runner reads them."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.docs.examples import help_examples, markdown_examples, split_comment
from tests.docs.runner import Servers, needs_shell, output_matches, substitute_ports

SERVERS = Servers(40001, 40002)

DOC = """# Title

```sh
p2cfg validate params/              # exit 0 valid, 1 invalid
p2cfg validate nothing/             # exit 1: no such directory
ARCOScf -r rover.rop                # the vendor step (not run in the doc tests: the vendor tool)
p2cfg params get 'a # b' x          # a comment
```

## Next

```console
$ p2cfg robot pull Rover.flash.yaml
wrote Rover.flash.yaml: 67 fields
...
$ p2cfg name
```

```yaml
p2cfg not-a-command
```
"""


@pytest.fixture
def examples(tmp_path: Path) -> list:
    path = tmp_path / "doc.md"
    path.write_text(DOC)
    return markdown_examples(path)


def test_shell_and_console_blocks_are_examples_other_blocks_are_not(examples: list) -> None:
    assert [e.line for e in examples] == [4, 5, 6, 7, 13, 16]
    assert examples[3].command == "p2cfg params get 'a # b' x"


def test_exit_comments(examples: list) -> None:
    assert [e.exit_code for e in examples[:2]] == [0, 1]


def test_the_visible_marker_skips_exactly_that_line(examples: list) -> None:
    assert [e.skip for e in examples] == [None, None, "the vendor tool", None, None, None]


def test_console_output_and_sessions(examples: list) -> None:
    assert examples[4].expected == ("wrote Rover.flash.yaml: 67 fields", "...")
    assert examples[5].expected == ()
    assert examples[0].session == examples[3].session != examples[4].session == examples[5].session


def test_elisions() -> None:
    assert output_matches(("a", "...", "d"), "a\nb\nc\nd\n")
    assert output_matches(("a", "...", "d"), "a\nd\n")
    assert output_matches(("wrote ... fields",), "wrote 67 CONFIG fields\n")
    assert not output_matches(("a", "d"), "a\nb\nd\n")
    assert not output_matches((), "something\n")
    assert output_matches((), "")


def test_help_examples_block() -> None:
    text = "Usage: x\n\n  Examples:\n    p2cfg a   # exit 3\n    p2cfg b\n\nOptions:\n  -h\n"
    found = help_examples("p2cfg x", text)
    assert [(e.id, e.command, e.exit_code) for e in found] == [
        ("p2cfg x --help:4", "p2cfg a", 3), ("p2cfg x --help:5", "p2cfg b", 0)]


@pytest.mark.parametrize("written, run", [
    ("p2cfg --port /dev/ttyUSB0 identify", "p2cfg --port 'sim://p3dx-sh?name=Rover&clock=virtual' identify"),
    ("p2cfg --port COM3 --baud 38400 identify",
     "p2cfg --port 'sim://p3dx-sh?name=Rover&baud=38400&clock=virtual' --baud 38400 identify"),
    ("p2cfg --port /dev/ttyUSB1 name", "p2cfg --port 'sim://p3dx-sh?name=Scout&clock=virtual' name"),
    ("p2cfg --port socket://10.0.0.5:8101 identify", "p2cfg --port 'socket://127.0.0.1:40001' identify"),
    ("p2cfg --port 127.0.0.1:8101 identify", "p2cfg --port 'socket://127.0.0.1:40001' identify"),
    ("p2cfg fleet init --port-range socket://10.0.0.5:8101-8132 -o f.yaml",
     "p2cfg fleet init --port-range 'socket://127.0.0.1:40001-40002' -o f.yaml"),
    ("P2CFG_PORT='sim://amigo-sh' p2cfg name", "P2CFG_PORT='sim://amigo-sh?clock=virtual' p2cfg name"),
    ("p2cfg params set my/Rover.yaml LaserPort=/dev/ttyUSB1", "p2cfg params set my/Rover.yaml LaserPort=/dev/ttyUSB1"),
])
def test_port_table(written: str, run: str) -> None:
    assert substitute_ports(written, SERVERS) == run


def test_what_needs_bash() -> None:
    assert not needs_shell("p2cfg params get params/p3dx-sh.yaml SonarUnit[3].x")
    assert not needs_shell("p2cfg --port 'sim://p3dx-sh?name=Rover' identify")
    for cmd in ("echo 1 | p2cfg x", "p2cfg x > f", "p2cfg x params/*.yaml", "A=1 p2cfg x",
                "p2cfg a && p2cfg b", 'p2cfg lookup --params-dir "$ARIA/params"'):
        assert needs_shell(cmd), cmd


def test_split_comment() -> None:
    assert split_comment("p2cfg x  # c") == ("p2cfg x", "c")
    assert split_comment("p2cfg x 'a#b' \"c # d\"") == ("p2cfg x 'a#b' \"c # d\"", "")
