"""The vendor tool's ``.rop`` files: a pure reader and writer (text in, model out).

Grammar (``docs/flash-images.md``): one flat list of ``Key Value`` lines, no
``Section`` or ``ConfigVersion`` lines; ``;`` starts a comment in column 26
(``Key Value`` padded with spaces to 25 characters, or followed by one space
when it is 25 characters or longer); a long comment continues on lines of 25
spaces, ``; `` and the text; ASCII, LF line ends, a trailing newline.

:func:`parse` never raises for a bad file: every problem is a
:class:`p2cfg.yamlio.Problem` with its line and column (errors: unknown or
duplicate key, bad value, value out of range, broken continuation line,
``Section`` lines, non-ASCII; warnings: missing keys -- how the vendor tool
treats a partial file is not documented --, layout that is not the vendor's).
:func:`render` writes the vendor layout, so ``render(parse(t).entries) == t``
for every file in that layout.
"""

from __future__ import annotations

import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from typing import Any

from p2cfg.errors import ParamFileError, SettingError
from p2cfg.yamlio import Problem

from .keys import RopKey, find_key, lookup, rop_keys, suggest

#: 1-based column of the ``;`` that starts a comment
COMMENT_COLUMN = 26
PAD = COMMENT_COLUMN - 1
CONTINUATION = " " * PAD + "; "
ROP_SUFFIX = ".rop"
MAX_BYTES = 1024 * 1024
_NOT_ROP = ("section", "configversion")
BOM = "\ufeff"


@dataclass
class RopEntry:
    """One key of a ``.rop`` file: the key as written, its value text, its comment lines."""

    key: str
    value: str
    comment: tuple[str, ...] = ()
    line: int = 0
    column: int = 0  # of the value

    @property
    def canonical(self) -> str | None:
        return find_key(self.key)


@dataclass
class RopFile:
    """A parsed ``.rop`` file."""

    source: str
    text: str
    entries: list[RopEntry] = field(default_factory=list)
    problems: list[Problem] = field(default_factory=list)

    @property
    def errors(self) -> list[Problem]:
        return [p for p in self.problems if p.severity == "error"]

    def entry(self, name: str) -> RopEntry | None:
        key = find_key(name)
        for e in self.entries:
            if key is not None and e.canonical == key:
                return e
        return None

    @property
    def values(self) -> dict[str, Any]:
        """Typed values of the good entries, by canonical key, in file order."""
        table = rop_keys()
        out: dict[str, Any] = {}
        for e in self.entries:
            key = e.canonical
            if key is None or key in out:
                continue
            value, bad = table[key].parse(e.value)
            if bad is None:
                out[key] = value
        return out

    @property
    def as_written(self) -> dict[str, Any]:
        """Every key's value by canonical key: typed where it is good, else the text as
        written (for show and diff, which warn about the errors)."""
        table = rop_keys()
        out: dict[str, Any] = {}
        for e in self.entries:
            key = e.canonical
            if key is not None and key not in out:
                value, bad = table[key].parse(e.value)
                out[key] = _escaped(e.value) if bad is not None else value
        return out

    @property
    def missing(self) -> list[str]:
        present = {e.canonical for e in self.entries}
        return [k for k in rop_keys() if k not in present]

    @property
    def partial(self) -> bool:
        return bool(self.missing)

    @property
    def name(self) -> str | None:
        value = self.values.get("Name")
        return value if isinstance(value, str) else None


# ---------------------------------------------------------------- rendering


def render_line(key: str, value: str, comment: Iterable[str] = ()) -> str:
    """One entry in the vendor layout (with its continuation lines), LF-terminated."""
    lines = list(comment)
    head = f"{key} {value}"
    if not lines:
        return head + "\n"
    head = head.ljust(PAD) if len(head) < PAD else head + " "
    out = [head + "; " + lines[0]]
    out += [CONTINUATION + rest for rest in lines[1:]]
    return "\n".join(out) + "\n"


def render(entries: Iterable[RopEntry]) -> str:
    """The text of a ``.rop`` file in the vendor layout."""
    return "".join(render_line(e.key, e.value, e.comment) for e in entries)


def default_comment(key: str) -> tuple[str, ...]:
    """The comment p2cfg writes after ``key`` (a ``range [LO, HI],  `` prefix where ranged)."""
    return tuple(rop_keys()[key].comment.split("\n"))


def value_text(spec: RopKey, value: Any) -> str:
    """``value`` as the file writes it; a bad value raises SettingError."""
    bad = spec.check(value)
    if bad is not None:
        raise SettingError(f"{spec.key}: {bad}")
    return str(value)


def build(values: dict[str, Any], *, base: RopFile | None = None) -> str:
    """A ``.rop`` text: ``values`` (by any key spelling) over ``base``, in the vendor's key order.

    Keys neither in ``values`` nor in ``base`` are left out (never invented); a
    base entry keeps its comment (and its spelling unless it is set: a set key is written
    in the vendor's spelling, so ``ticks/MM`` becomes ``Ticks/mm``), a new entry gets
    p2cfg's comment.
    """
    wanted = {lookup(k).key: v for k, v in values.items()}
    old = {e.canonical: e for e in base.entries} if base is not None else {}
    out = []
    for key, spec in rop_keys().items():
        prev = old.get(key)
        if key in wanted:
            text = value_text(spec, wanted[key])
            if prev is not None:
                out.append(RopEntry(key, text, prev.comment))
            else:
                out.append(RopEntry(key, text, default_comment(key)))
        elif prev is not None:
            out.append(RopEntry(prev.key, prev.value, prev.comment))
    return render(out)


# ---------------------------------------------------------------- parsing


class _Parser:
    def __init__(self, text: str, source: str) -> None:
        self.rop = RopFile(source, text)
        self.seen: dict[str, int] = {}
        self.last: RopEntry | None = None

    def problem(self, line: int, col: int, key: str | None, code: str, message: str,
                severity: str = "error") -> None:
        self.rop.problems.append(Problem(line, col, (key,) if key else (), code, message, severity))

    def run(self) -> RopFile:
        text = self.rop.text
        if text.startswith(BOM):
            self.problem(1, 1, None, "not-ascii", "a UTF-8 byte-order mark (bytes 0xEF 0xBB 0xBF, as "
                         "Windows Notepad writes) starts the file: .rop files are printable ASCII")
            text = text[len(BOM):]
        text = self.lone_cr(text)
        lines = text.split("\n")
        if lines and lines[-1] == "":
            lines.pop()
        elif text:
            self.problem(len(lines), len(lines[-1]) + 1, None, "no-newline",
                         "no newline at the end of the file", "warning")
        crlf = [n for n, line in enumerate(lines, 1) if line.endswith("\r")]
        if crlf:
            self.problem(crlf[0], len(lines[crlf[0] - 1]), None, "crlf",
                         f"CR LF line ends ({len(crlf)} of {len(lines)} lines); the vendor's files use LF",
                         "warning")
        for n, line in enumerate(lines, 1):
            self.line(n, line[:-1] if line.endswith("\r") else line)
        self.finish()
        self.rop.problems.sort(key=lambda p: (p.line, p.column))
        return self.rop

    def lone_cr(self, text: str) -> str:
        """``text`` with CR-only line ends (old Mac) made LF, said once as one error, so the
        lines are read as lines (not as one line with control characters and missing keys)."""
        lone = [m.start() for m in re.finditer(r"\r(?!\n)", text)]
        if not lone:
            return text
        text = re.sub(r"\r(?!\n)", "\n", text)
        at = lone[0]
        line = text.count("\n", 0, at) + 1
        total = text.count("\n") + (0 if text.endswith("\n") else 1)
        self.problem(line, at - text.rfind("\n", 0, at), None, "cr-only",
                     f"CR-only line ends (old Mac; {len(lone)} of {total} lines): the vendor's "
                     "files use LF (mac2unix or an editor converts the file)")
        return text

    def line(self, n: int, line: str) -> None:
        bad = re.search(r"[^\t -~]+", line)
        if bad:
            self.problem(n, bad.start() + 1, None, "not-ascii",
                         f"{not_ascii(bad.group())}: .rop files are printable ASCII")
            if not line[:1].strip() or line.startswith(";"):
                self.last = None
                return
            self.entry(n, line, checked=False)  # the key is there: it is not also "missing"
            return
        if not line.strip():
            self.problem(n, 1, None, "empty-line", "empty line (the vendor's files have none; "
                         "p2cfg drops it when it rewrites the file)", "warning")
            return
        if line[0] in " \t":
            self.continuation(n, line)
            return
        if line.startswith(";"):
            self.problem(n, 1, None, "comment-line", "a comment on a line of its own (the vendor's "
                         "files have none; p2cfg drops it when it rewrites the file)", "warning")
            return
        self.entry(n, line)

    def continuation(self, n: int, line: str) -> None:
        if self.last is None:
            self.problem(n, 1, None, "continuation", "continuation line with no key line before it")
            return
        key = self.last.key
        if not line.startswith(CONTINUATION.rstrip()):
            col = len(line) - len(line.lstrip()) + 1
            self.problem(n, col, key, "continuation",
                         f"broken continuation line: expected {PAD} spaces and '; ' (the ';' in "
                         f"column {COMMENT_COLUMN}), found {line.lstrip()[:20]!r} in column {col}")
            return
        rest = line[len(CONTINUATION):] if line.startswith(CONTINUATION) else line[PAD + 1:].lstrip()
        self.last.comment += (rest,)

    def entry(self, n: int, line: str, *, checked: bool = True) -> None:
        body, semi, comment = line.partition(";")
        m = re.match(r"(\S+)(\s*)(.*)$", body)
        assert m is not None  # the line starts with a non-blank character
        key, value = m.group(1), m.group(3).rstrip()
        self.last = None
        if key.lower() in _NOT_ROP:
            self.problem(n, 1, key, "not-rop", f"'{key}' lines are ArConfig's; a .rop file is one "
                         "flat list of keys without sections or a ConfigVersion")
            self.last = RopEntry(key, value, line=n)
            return
        canon = find_key(key)
        if canon is None or canon.lower() != key.lower():
            self.problem(n, 1, key, "unknown-key", self.unknown(key))
            self.last = RopEntry(key, value, line=n)  # its continuation lines are not errors too
            return
        if canon in self.seen:
            self.problem(n, 1, key, "duplicate-key", f"duplicate key (first on line {self.seen[canon]})")
            self.last = RopEntry(key, value, line=n)
            return
        self.seen[canon] = n
        if key != canon:
            self.problem(n, 1, key, "key-spelling", f"spelled differently from the vendor's {canon!r}: "
                         "ArConfig matches keys without regard to case, so it reads the same; "
                         "p2cfg params set on this key writes the vendor's spelling", "warning")
        col = len(key) + (len(m.group(2)) if value else 1) + 1
        entry = RopEntry(key, value, (comment[1:] if comment.startswith(" ") else comment,) if semi else (),
                         n, col)
        self.rop.entries.append(entry)
        self.last = entry
        if checked:  # else the line's bytes were reported already
            self.check_value(entry, rop_keys()[canon])
            self.check_layout(entry, line, n)

    @staticmethod
    def unknown(key: str) -> str:
        canon = find_key(key)
        if canon is not None:
            return f"a CONFIG field name, not a .rop key: the file spells it {canon!r}"
        return "unknown key" + suggest(key)

    def check_value(self, e: RopEntry, spec: RopKey) -> None:
        if not e.value:
            self.problem(e.line, e.column, e.key, "no-value", "has no value")
            return
        _value, bad = spec.parse(e.value)
        if bad is not None:
            self.problem(e.line, e.column, e.key, "range" if "range" in bad else "type", bad)
        m = re.match(r"range \[(-?\d+), (-?\d+)\]", e.comment[0]) if e.comment else None
        if m and spec.minimum is not None and (int(m.group(1)), int(m.group(2))) != (spec.minimum, spec.maximum):
            self.problem(e.line, e.column, e.key, "comment-range",
                         f"the comment says range [{m.group(1)}, {m.group(2)}], p2cfg's table "
                         f"[{spec.minimum}, {spec.maximum}]", "warning")

    def check_layout(self, e: RopEntry, line: str, n: int) -> None:
        want = render_line(e.key, e.value, e.comment[:1]).rstrip("\n")
        if line == want:
            return
        same = (i for i, (a, b) in enumerate(zip(line, want, strict=False)) if a != b)
        col = next(same, min(len(line), len(want))) + 1
        self.problem(n, col, e.key, "layout", f"not in the vendor layout (the ';' goes in column "
                     f"{COMMENT_COLUMN}, one space between key and value)", "warning")

    def finish(self) -> None:
        missing = self.rop.missing
        if missing and self.rop.entries:
            shown = ", ".join(missing[:8]) + (", ..." if len(missing) > 8 else "")
            self.problem(1, 1, None, "partial",
                         f"partial .rop: {len(missing)} of {len(rop_keys())} keys missing ({shown}); "
                         "how the vendor tool treats a partial file is not documented", "warning")
        elif not self.rop.entries:
            self.problem(1, 1, None, "empty", "no keys: not a .rop file")


def parse(text: str, source: str = "<rop>") -> RopFile:
    """Parse ``.rop`` text; problems are in the result, never raised."""
    return _Parser(text, source).run()


def decode(raw: bytes) -> str:
    """Bytes to text as every p2cfg reader decodes them: UTF-8, undecodable bytes as surrogate
    escapes (so :func:`not_ascii` names the file's own bytes, whichever command read it)."""
    return raw.decode("utf-8", "surrogateescape")


def _escaped(text: str) -> str:
    """``text`` with the file's non-ASCII bytes as ``\\xNN`` (printable, never a surrogate)."""
    return text.encode("utf-8", "surrogateescape").decode("ascii", "backslashreplace")


def not_ascii(run: str) -> str:
    """A run of characters that are not printable ASCII, named by the file's bytes."""
    if all(ord(c) < 128 for c in run):
        return "control character" + ("s " if len(run) > 1 else " ") + " ".join(f"{ord(c):#04x}" for c in run)
    raw = run.encode("utf-8", "surrogateescape")
    shown = " ".join(f"0x{b:02X}" for b in raw)
    what = f"non-ASCII byte{'s' if len(raw) > 1 else ''} {shown}"
    try:
        chars = raw.decode("utf-8")
    except UnicodeDecodeError:
        return what + " (not UTF-8)"
    if chars == BOM:
        return what + " (a UTF-8 byte-order mark)"
    return what + " (UTF-8 for " + ", ".join(f"U+{ord(c):04X}" for c in chars[:4]) + ")"


def read_rop(path: str | os.PathLike[str]) -> RopFile:
    """Read and parse a ``.rop`` file (OS errors raise :class:`ParamFileError`)."""
    import stat

    name = str(path)
    try:
        if not stat.S_ISREG(os.stat(path).st_mode):  # a FIFO or device could block for ever
            raise ParamFileError("not a regular file", path=name)
        with open(path, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
    except OSError as exc:
        raise ParamFileError(f"cannot read: {exc.strerror or exc}", path=name) from exc
    if len(raw) > MAX_BYTES:
        raise ParamFileError(f"larger than {MAX_BYTES} bytes: not a .rop file", path=name)
    return parse(decode(raw), name)


def read_valid(path: str | os.PathLike[str]) -> RopFile:
    """Read a ``.rop`` file that has no errors (the first error raises ParamFileError)."""
    return _valid(read_rop(path))


def parse_valid(text: str, source: str) -> RopFile:
    """:func:`parse` text that must have no errors (the first error raises ParamFileError)."""
    return _valid(parse(text, source))


def _valid(rop: RopFile) -> RopFile:
    path = rop.source
    if rop.errors:
        first = rop.errors[0]
        key = f"{first.path[0]}: " if first.path else ""
        more = f" (and {len(rop.errors) - 1} more; p2cfg validate lists them)" if len(rop.errors) > 1 else ""
        raise ParamFileError(f"{key}{first.message}{more}", path=str(path), line=first.line,
                             column=first.column)
    return rop


def is_rop(path: str | os.PathLike[str]) -> bool:
    return str(path).lower().endswith(ROP_SUFFIX)


# ---------------------------------------------------------------- editing


def set_line(line_text: str, entry: RopEntry, new_value: str) -> str:
    """``line_text`` (the entry's key line) with only the value's bytes replaced.

    The ``;`` stays in its column while the new ``Key Value`` fits before it;
    otherwise one space separates them, as the vendor layout does.
    """
    start = entry.column - 1
    end = start + len(entry.value)
    semi = line_text.find(";", end)
    if semi < 0:
        return line_text[:start] + new_value + line_text[end:]
    head = line_text[:start] + new_value
    return head.ljust(semi) + line_text[semi:] if len(head) < semi else head + " " + line_text[semi:]


def apply(rop: RopFile, values: dict[str, Any]) -> str:
    """The file's text with ``values`` set (by any key spelling); only the values' bytes change
    (and the key's, where the file spells it in another case than the vendor).

    A key the file does not have is added in the vendor's key order with
    p2cfg's comment, and the file's own line end (a CRLF file stays CRLF).
    """
    if rop.errors:
        first = rop.errors[0]
        raise ParamFileError(f"cannot edit: {first.line}:{first.column}: {first.message}", path=rop.source)
    lines = rop.text.split("\n")
    eol = "\r" if lines and lines[0].endswith("\r") else ""
    order = list(rop_keys())
    inserts: list[tuple[int, int, str]] = []
    for name, value in values.items():
        spec = lookup(name)
        text = value_text(spec, value)
        entry = rop.entry(spec.key)
        if entry is not None:  # a key in another case (ticks/MM) gets the vendor's spelling
            line = lines[entry.line - 1]
            line = spec.key + line[len(entry.key):] if line.startswith(entry.key) else line
            lines[entry.line - 1] = set_line(line, entry, text)
            continue
        after = [e for e in rop.entries if order.index(e.canonical or "") < order.index(spec.key)]
        at = _end_of(rop, after[-1]) if after else 0
        inserts.append((at, order.index(spec.key),
                        render_line(spec.key, text, default_comment(spec.key)).rstrip("\n")
                        .replace("\n", eol + "\n") + eol))
    for at, _rank, new in sorted(inserts, reverse=True):
        lines.insert(at, new)
    return "\n".join(lines)


def _end_of(rop: RopFile, entry: RopEntry) -> int:
    """Index (0-based) of the line after ``entry`` and its continuation lines."""
    return entry.line - 1 + max(1, len(entry.comment))


def wanted_from_rop(rop: RopFile) -> tuple[dict[str, Any], list[str]]:
    """CONFIG values a ``.rop`` asks for, and the keys CONFIG does not carry (FLASH only:
    applied with the vendor tool)."""
    values: dict[str, Any] = {}
    flash_only: list[str] = []
    table = rop_keys()
    for key, value in rop.values.items():
        spec = table[key]
        if spec.config is not None:
            values[spec.config] = value
        else:
            flash_only.append(key)
    return values, flash_only
