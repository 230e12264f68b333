"""Every shell example of README.md, docs/*.md and every ``--help`` runs as documented (issue 22).

One test per example (``FILE:LINE``, or ``p2cfg CMD --help:LINE`` for a help text's
``Examples:`` block).  The conventions writers follow are in docs/development.md, "Examples
are tests"; the extraction is tests/docs/examples.py, the running (and the port table)
tests/docs/runner.py.
"""

from __future__ import annotations

import subprocess
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.docs.examples import ROOT, Example, all_examples, command_paths, markdown_examples
from tests.docs.runner import (
    Outcome,
    Servers,
    Session,
    make_bindir,
    make_seed,
    output_matches,
    start_servers,
    stop_servers,
)

#: Examples known to fail, with the cause: the ONE place they are listed.  Remove an entry
#: when its fix is merged (the test then passes; xfail is not strict, so nothing breaks before).
KNOWN_FAILURES: dict[str, str] = {
}

EXAMPLES = all_examples()

#: the longest file of the suite (about 1.5 min): started first (tests/conftest.py)
pytestmark = pytest.mark.slow


class Docs:
    """The sessions of one test run: each runs its examples in order, once."""

    def __init__(self, base: Path, servers: Servers) -> None:
        self.base = base
        self.servers = servers
        self.seed = make_seed(base, servers)
        self.bindir = make_bindir(base / "bin")
        self.sessions: dict[str, tuple[Session, list[Example], dict[int, Outcome]]] = {}

    def run(self, example: Example, examples: list[Example] | None = None) -> Outcome:
        """The outcome of ``example``, after running the examples before it in its session."""
        if example.session not in self.sessions:
            own = [e for e in (examples or EXAMPLES) if e.session == example.session]
            name = f"s{len(self.sessions)}"
            session = Session.start(self.base / name, self.seed, own, self.servers, self.bindir)
            self.sessions[example.session] = (session, own, {})
        session, own, done = self.sessions[example.session]
        for i, earlier in enumerate(own):
            if i not in done and not earlier.skip:
                done[i] = session.run(earlier)
            if earlier == example:
                return done[i]
        raise AssertionError(f"{example.id} is not in its session")


@pytest.fixture(scope="module")
def docs(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Docs]:
    procs, servers = start_servers()
    try:
        yield Docs(tmp_path_factory.mktemp("docs"), servers)
    finally:
        stop_servers(procs)


def check(outcome: Outcome, example: Example) -> None:
    shown = f"$ {example.command}\n{outcome.output}(exit {outcome.exit_code}, {outcome.how})"
    assert outcome.exit_code == example.exit_code, f"exit {outcome.exit_code}, " \
        f"documented {example.exit_code}:\n{shown}"
    if example.expected is not None:
        assert output_matches(example.expected, outcome.output), \
            "output differs from the document:\n" + "\n".join(example.expected) + \
            f"\n---- got:\n{shown}"


def _param(example: Example) -> object:
    marks = []
    if example.id in KNOWN_FAILURES:
        marks.append(pytest.mark.xfail(reason=KNOWN_FAILURES[example.id], strict=False))
    return pytest.param(example, id=example.id, marks=marks)


@pytest.mark.parametrize("example", [_param(e) for e in EXAMPLES])
def test_example_runs_as_documented(example: Example, docs: Docs) -> None:
    if example.skip:
        pytest.skip(f"marked in the document: not run in the doc tests: {example.skip}")
    check(docs.run(example), example)


def test_known_failures_name_real_examples() -> None:
    assert set(KNOWN_FAILURES) <= {e.id for e in EXAMPLES}


def test_every_command_s_help_has_examples_that_are_collected() -> None:
    sources = {e.source for e in EXAMPLES}
    assert {" ".join(["p2cfg", *p, "--help"]) for p in command_paths()} <= sources
    assert {"README.md", "docs/calibration.md", "docs/fuzzing.md"} <= sources


def test_a_broken_example_fails(docs: Docs, tmp_path: Path) -> None:
    """A scratch copy of the README with one example changed: its test fails (issue 22)."""
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    good = "p2cfg params get params/p3dx-sh.yaml RobotRadius SonarUnit[3].x"
    assert good in text
    copy = tmp_path / "README.md"
    copy.write_text(text.replace(good, good.replace("RobotRadius", "RobotRadiuss")),
                    encoding="utf-8")
    examples = [e for e in markdown_examples(copy) if "RobotRadiuss" in e.command]
    assert len(examples) == 1
    broken = examples[0]
    with pytest.raises(AssertionError, match="exit 1, documented 0"):
        check(docs.run(broken, [broken]), broken)


def test_changed_output_in_a_transcript_fails(docs: Docs, tmp_path: Path) -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    good = "drift: DriftFactor 0 -> 89 "
    assert good in text
    copy = tmp_path / "README.md"
    copy.write_text(text.replace(good, "drift: DriftFactor 0 -> 90 "), encoding="utf-8")
    examples = markdown_examples(copy)
    broken = next(e for e in examples if e.expected and any("0 -> 90" in x for x in e.expected))
    session = [e for e in examples if e.session == broken.session]
    with pytest.raises(AssertionError, match="output differs"):
        check(docs.run(broken, session), broken)


def test_p2cfg_on_the_shell_path_is_the_package_under_test(docs: Docs) -> None:
    out = subprocess.run([str(docs.bindir / "p2cfg"), "--version"], capture_output=True,
                         text=True, check=True).stdout
    import p2cfg

    assert p2cfg.__version__ in out
