"""Extract the shell examples of the documentation (README.md, docs/*.md, every --help).

The conventions are in docs/development.md ("Examples are tests").  In short:

* Markdown: fenced blocks tagged ``sh``, ``bash``, ``shell`` or ``console``.  In ``sh`` blocks
  every line that is not blank or a comment is a command (a trailing ``\\`` continues it, a
  heredoc runs to its end word).  In ``console`` blocks a line starting with ``$ `` is a command
  and the lines up to the next ``$ `` line are its expected output (stdout and stderr as a
  terminal shows them); a line of just ``...`` there stands for any number of lines.
* ``--help``: the indented lines after ``Examples:`` up to the next blank line, one command each.
* A trailing comment ``# exit N`` (or ``# exit N: why``) gives the expected exit status
  (default 0).  A comment containing ``not run in the doc tests`` marks a line that cannot run
  here (the vendor tool, ``git``), visibly to readers; the runner skips exactly those lines.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SHELL_TAGS = {"sh", "bash", "shell", "console"}
FENCE = re.compile(r"^(\s*)```(\S*)\s*$")
SKIP = re.compile(r"[(;,]?\s*not run in the doc tests\s*[:)]?\s*", re.I)
EXIT = re.compile(r"(?:^|[;(]\s*)exit (\d+)(?=\s*(?:$|[:;,)]))")
HEREDOC = re.compile(r"<<-?\s*(['\"]?)(\w+)\1")
ELLIPSIS = "..."


@dataclass(frozen=True)
class Example:
    """One command of a document, with what the document says it does."""

    source: str                         #: "README.md", "docs/ci.md" or "p2cfg params set --help"
    line: int                           #: 1-based line in the document (or in the help text)
    command: str                        #: the command line(s), without prompt and comment
    comment: str                        #: the trailing comment, without "#"
    expected: tuple[str, ...] | None    #: the output a console block shows, else None
    exit_code: int                      #: the documented exit status
    session: str = ""                   #: examples of one session share a scratch directory

    @property
    def id(self) -> str:
        return f"{self.source}:{self.line}"

    @property
    def skip(self) -> str | None:
        """The document's reason this example is not run, or None."""
        m = SKIP.search(self.comment)
        if m is None:
            return None
        return self.comment[m.end():].split(")")[0].strip(" ;,") or "marked in the document"


def split_comment(line: str) -> tuple[str, str]:
    """``cmd  # comment`` -> (``cmd``, ``comment``): a ``#`` outside quotes after a blank."""
    quote = ""
    for i, ch in enumerate(line):
        if quote:
            if ch == quote:
                quote = ""
            elif ch == "\\" and quote == '"':
                continue
        elif ch in "'\"":
            quote = ch
        elif ch == "#" and (i == 0 or line[i - 1].isspace()):
            return line[:i].rstrip(), line[i + 1:].strip()
    return line.rstrip(), ""


def exit_code_of(comment: str) -> int:
    m = EXIT.search(comment)
    return int(m.group(1)) if m else 0


def strip_prompt(line: str) -> str | None:
    """The command of a console line ``$ cmd``, else None."""
    if line.startswith("$ "):
        return line[2:]
    if line.rstrip() == "$":
        return ""
    return None


def _commands(source: str, numbered: list[tuple[int, str]], console: bool,
              session: str) -> list[Example]:
    """The examples of one block: (line number, text) pairs in order."""
    out: list[Example] = []
    i = 0
    while i < len(numbered):
        lineno, raw = numbered[i]
        i += 1
        text = strip_prompt(raw) if console else (strip_prompt(raw) or raw)
        if text is None or not text.strip() or text.lstrip().startswith("#"):
            continue
        lines = [text]
        while lines[-1].endswith("\\") and i < len(numbered):
            lines.append(numbered[i][1])
            i += 1
        m = HEREDOC.search(lines[-1])
        if m:
            while i < len(numbered):
                lines.append(numbered[i][1])
                i += 1
                if lines[-1].strip() == m.group(2):
                    break
        command, comment = split_comment(lines[0])
        command = "\n".join([command, *lines[1:]])
        expected: tuple[str, ...] | None = None
        if console:
            shown = []
            while i < len(numbered) and strip_prompt(numbered[i][1]) is None:
                shown.append(numbered[i][1])
                i += 1
            while shown and not shown[-1].strip():
                shown.pop()
            expected = tuple(shown)
        out.append(Example(source, lineno, command, comment, expected, exit_code_of(comment),
                           session))
    return out


def markdown_examples(path: Path, text: str | None = None) -> list[Example]:
    """Every command of the shell blocks of a Markdown file, in document order."""
    source = path.relative_to(ROOT).as_posix() if path.is_relative_to(ROOT) else str(path)
    lines = (path.read_text(encoding="utf-8") if text is None else text).splitlines()
    out: list[Example] = []
    block: list[tuple[int, str]] | None = None
    tag = ""
    section = f"{source}:1"
    for n, line in enumerate(lines, 1):
        m = FENCE.match(line)
        if block is None and re.match(r"#{1,3} ", line):
            section = f"{source}:{n}"
        if m and block is None:
            tag, block = m.group(2).lower(), []
        elif m:
            if tag in SHELL_TAGS:
                out += _commands(source, block, tag == "console", section)
            block = None
        elif block is not None:
            block.append((n, line))
    return out


def help_examples(title: str, help_text: str) -> list[Example]:
    """The commands of the ``Examples:`` block of one ``--help`` text."""
    lines = help_text.splitlines()
    try:
        start = next(i for i, line in enumerate(lines) if line.strip() == "Examples:")
    except StopIteration:
        return []
    block: list[tuple[int, str]] = []
    for n in range(start + 1, len(lines)):
        if not lines[n].strip():
            break
        block.append((n + 1, lines[n].strip()))
    return _commands(f"{title} --help", block, False, f"{title} --help")


def command_paths() -> list[list[str]]:
    """Every visible command of p2cfg, the root first, as argument lists."""
    import click

    from p2cfg.cli import cli

    def walk(command: click.Command, path: list[str]) -> list[list[str]]:
        out = [path]
        if isinstance(command, click.Group):
            ctx = click.Context(command)
            for name in command.list_commands(ctx):
                sub = command.get_command(ctx, name)
                if sub is not None and not sub.hidden:
                    out += walk(sub, [*path, name])
        return out

    return walk(cli, [])


def help_text(path: list[str]) -> str:
    from click.testing import CliRunner

    from p2cfg.cli import cli

    result = CliRunner().invoke(cli, [*path, "--help"], terminal_width=100)
    assert result.exit_code == 0, result.output
    return result.output


def documents() -> list[Path]:
    """The Markdown files whose examples run: README.md and docs/*.md.

    (docs/api.md has no shell blocks: tests/api/test_docs.py runs its Python examples.)
    """
    return [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]


def all_examples() -> list[Example]:
    out: list[Example] = []
    for doc in documents():
        out += markdown_examples(doc)
    for path in command_paths():
        out += help_examples(" ".join(["p2cfg", *path]), help_text(path))
    return out
