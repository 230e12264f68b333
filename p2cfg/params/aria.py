"""ARIA ``.p`` robot parameter files: reader (importer) and writer (exporter).

The reader follows ARIA's own line rules (``ArFileParser`` / ``ArConfig``): a
comment starts at the first ``;`` or ``#``; ``Section <name>`` selects a section
case-insensitively; every other line is ``<key> <value...>`` with the key matched
case-insensitively (a keyword in double quotes may contain spaces:
``"RobotRadius" 300``); values are whitespace-separated tokens re-joined with
single spaces, a backslash before a space keeping the space.  Numbers are read as
ARIA's ``strtol`` / ``strtod`` read them (``0x10``, ``0x-10``, exponents, hex
floats).  Types come from the schema catalog (:mod:`p2cfg.params.model`).  It
also reads the layout of ARIA 2.9.x and older, including the wrapped comment
lines that lost their ``;``.  Bytes that are not UTF-8 are read as Latin-1, as
ARIA reads bytes, so a Latin-1 comment loads.

Lines ARIA would ignore (unknown sections or keys, keys before the first
section, repeated keys) become warnings.  Lines ARIA would reject (bad numbers,
out-of-range values, malformed list entries) and text that is not a parameter
file at all (binary data, non-ASCII keys or values, huge lines) raise
:class:`p2cfg.errors.ParamFileError` with the path and line.

The kind of a file is the one ARIA gives it (:func:`decide_kind`): the file
ARIA loads for a subclass is a robot type, read on top of ARIA's built-in
defaults for that subclass, so the keys an older release's file lacks take
those defaults; any other file is a robot name's override file.  Warnings are
:class:`Note` strings with a kind, which a summary counts.

MTX ``SonarUnit`` lines set ``SonarNum`` in ARIA: a robot-type result holds
the count they set; a robot-name result holds only the file's own
``SonarNum`` line, as the count depends on the units known from earlier
files (:func:`p2cfg.params.model.merge` works it out).  An MTX entry with
board or unit position below 1 is taken in the classic form, with a warning.

The writer produces the layout of ARIA's ``ArConfig::writeFile`` (doubles with
5 decimals, comments at column 25 wrapped at 80 columns, ``;SectionFlags``
lines); the comment texts come from the schema's ``x-aria-comment``.  A double
that 5 decimals cannot hold is written with all its digits, so that ARIA loads
the value of the YAML file (:func:`format_double`).
"""

from __future__ import annotations

import difflib
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from p2cfg.errors import P2cfgError, ParamFileError
from p2cfg.params.model import (
    KIND_NAME,
    KIND_TYPE,
    KINDS,
    Catalog,
    KeyInfo,
    SectionInfo,
    load_catalog,
    schema_errors,
)

#: ARIA reads lines with fgets into a 10,000-byte buffer
MAX_LINE = 9999
INT_MIN, INT_MAX = -(2**31), 2**31 - 1
COMMENT_COLUMN = 25
WRAP_WIDTH = 80

_WS = " \t\v\f\r\n"
#: a run of characters that are not C isspace
_TOKEN_RE = re.compile(r"[^ \t\v\f\r\n]+")
_INT_RE = re.compile(r"^[+-]?[0-9]+$")
#: ARIA strips a leading "0x" and hands the rest to strtol(base 16), which takes
#: a sign and a second "0x" of its own: 0x10, 0x-10, 0x+0x10 are all valid
_HEX_RE = re.compile(r"^0[xX]([+-]?)(?:0[xX])?([0-9a-fA-F]+)$")
_FLOAT_RE = re.compile(r"^[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?$")
_SPECIAL_FLOAT_RE = re.compile(r"^[+-]?(?:inf|infinity|nan)$", re.IGNORECASE)
_HEX_FLOAT_RE = re.compile(
    r"^[+-]?0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?[0-9]+)?$"
)
_BAD_CONTROL = re.compile(r"[\x00-\x08\x0e-\x1f\x7f]")
_BAD_CONTROL_BYTES = re.compile(rb"[\x00-\x08\x0e-\x1f\x7f]")


#: numbered sections ARIA creates only when an application raises its maximums
_NUMBERED_SECTION = re.compile(
    r"^(?:Laser [0-9]+ parameters|SonarBoard_[0-9]+|Battery_[0-9]+|LCD_[0-9]+"
    r"|PTZ [0-9]+ parameters|Video [0-9]+ parameters)$",
    re.IGNORECASE,
)


class AriaValueError(ValueError):
    """A value ARIA would reject (internal; becomes ParamFileError with a line)."""


@dataclass
class ImportResult:
    """What :func:`read_p` found in one ``.p`` file."""

    data: dict[str, Any]
    path: str
    warnings: list[str] = field(default_factory=list)
    #: every scalar key of every section is present
    complete: bool = False
    #: line numbers of keys above the first ``Section`` line
    keys_before_section: list[int] = field(default_factory=list)
    config_version: str | None = None
    #: number of wrapped comment lines without ``;`` that were skipped
    lost_comment_lines: int = 0
    #: ``Section/Key`` of each key a robot-type file lacked (taken from ARIA's defaults)
    defaulted: list[str] = field(default_factory=list)
    #: lines that are neither blank nor a comment (0: the file holds nothing for ARIA)
    code_lines: int = 0


# -- value parsing (ARIA's rules) ------------------------------------------------------


def parse_int(token: str) -> int:
    """An INT token as ARIA's ``strtol`` reads it (base 10, or hex with ``0x``)."""
    hexm = _HEX_RE.match(token)
    if hexm:
        value = int(hexm.group(1) + hexm.group(2), 16)
    elif _INT_RE.match(token):
        value = int(token, 10)
    else:
        raise AriaValueError(f"{token!r} is not an integer")
    if value > INT_MAX or value < INT_MIN:
        raise AriaValueError(f"{token} does not fit in a 32-bit integer")
    return value


def parse_double(token: str) -> float:
    """A DOUBLE token as ARIA's ``strtod`` reads it."""
    if _FLOAT_RE.match(token) or _SPECIAL_FLOAT_RE.match(token):
        return float(token)
    if _HEX_FLOAT_RE.match(token):
        return float.fromhex(token)
    raise AriaValueError(f"{token!r} is not a number")


def parse_bool(token: str) -> bool:
    low = token.lower()
    if low in ("true", "1"):
        return True
    if low in ("false", "0"):
        return False
    raise AriaValueError(f"{token!r} is not a boolean (ARIA accepts true, false, 1, 0)")


def tokenize(text: str) -> list[str]:
    """Split on whitespace; a backslash before a space keeps the space in the token."""
    if "\\" not in text:
        return _TOKEN_RE.findall(text)
    tokens: list[str] = []
    cur: list[str] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch == "\\" and i + 1 < n and text[i + 1] == " ":
            cur.append(" ")
            i += 2
            continue
        if ch in _WS:
            if cur:
                tokens.append("".join(cur))
                cur = []
        else:
            cur.append(ch)
        i += 1
    if cur:
        tokens.append("".join(cur))
    return tokens


def split_keyword(code: str) -> tuple[str, bool, str]:
    """(keyword, quoted, rest of the line) as ``ArFileParser::parseLine`` splits them.

    The keyword runs to the first whitespace; one that starts with ``"`` runs to
    the next ``"`` and may contain spaces (``"RobotRadius" 300`` sets RobotRadius).
    Backslash escapes apply to the value only.  ``code`` is not blank.
    """
    text = code.lstrip(_WS)
    if text.startswith('"'):
        end = text.find('"', 1)
        if end == -1:
            return text[1:], True, ""
        return text[1:end], True, text[end + 1 :]
    m = _TOKEN_RE.match(text)
    head = m.group() if m else ""
    return head, False, text[len(head) :]


def _check_range(info: KeyInfo, value: float) -> None:
    if info.aria_range is None:
        return
    lo, hi = info.aria_range
    if (lo is not None and value < lo) or (hi is not None and value > hi):
        raise AriaValueError(
            f"{info.key} {_fmt_num(value)} is out of ARIA's {_bounds_text(info)}; ARIA rejects it"
        )


def _fmt_num(value: float) -> str:
    return str(value) if isinstance(value, int) else f"{value:g}"


def parse_scalar(info: KeyInfo, tokens: list[str]) -> Any:
    """The value of a scalar key from its value tokens (``tokens`` not empty)."""
    t = info.aria_type
    if t == "INT":
        value: Any = parse_int(tokens[0])
        _check_range(info, value)
        return value
    if t == "DOUBLE":
        value = parse_double(tokens[0])
        if not math.isnan(value):
            _check_range(info, value)
        return value
    if t == "BOOL":
        return parse_bool(tokens[0])
    full = " ".join(tokens)
    if info.max_length is not None and len(full) > info.max_length:
        raise AriaValueError(
            f"{info.key} is {len(full)} characters long; ARIA accepts at most {info.max_length} and rejects longer values"
        )
    return full


def parse_unit(info: KeyInfo, tokens: list[str]) -> tuple[dict[str, Any], list[str]]:
    """One SonarUnit / IRUnit entry; returns the entry and notes."""
    notes: list[str] = []
    if not tokens:
        raise AriaValueError(f"{info.key} needs a value")
    fields = info.fields
    if info.key == "IRUnit":
        if len(tokens) != len(fields):
            raise AriaValueError(
                f"IRUnit needs exactly {len(fields)} integers ({' '.join(fields)}), got {len(tokens)}"
            )
        entry = {name: parse_int(tok) for name, tok in zip(fields, tokens, strict=False)}
        if entry["index"] < 0:
            raise AriaValueError("IRUnit number must not be negative")
        return entry, notes
    # SonarUnit
    n = len(tokens)
    if n < 4 or n == 5:
        raise AriaValueError(
            f"SonarUnit needs 4 fields (number x y th) or 6 to 10 (MTX form), got {n}"
        )
    if n > len(fields):
        notes.append(
            f"SonarUnit: {n - len(fields)} extra field(s) after the 10th are ignored, as ARIA does"
        )
        tokens = tokens[: len(fields)]
    entry = {}
    for name, tok in zip(fields[:9], tokens[:9], strict=False):
        entry[name] = parse_int(tok)
    if entry["index"] < 0:
        raise AriaValueError("SonarUnit number must not be negative")
    if n >= 6:
        for name in fields[6:9]:
            entry.setdefault(name, 0)
        entry[fields[9]] = parse_bool(tokens[9]) if len(tokens) >= 10 else True
        if entry["mtxBoard"] < 1 or entry["mtxBoardUnitPosition"] < 1:
            # no SonarBoard_0 exists in any ARIA: it logs an error after storing the
            # position, and its writer puts such an entry out in the classic form
            notes.append(
                f"SonarUnit {entry['index']}: MTX board {entry['mtxBoard']} unit "
                f"{entry['mtxBoardUnitPosition']} is not a sonar board position; ARIA logs an error "
                "(the file counts as not loaded) and keeps only the position (x, y, th), "
                "so the entry is taken in the classic form"
            )
            return {k: entry[k] for k in fields[:4]}, notes
        if entry["mtxBoard"] != 1:
            notes.append(
                f"SonarUnit {entry['index']}: MTX board {entry['mtxBoard']} does not exist "
                "(ARIA knows only SonarBoard_1 unless the application raises the maximum); ARIA logs an error"
            )
    return entry, notes


# -- reading ---------------------------------------------------------------------------


def _suggest(word: str, choices: list[str]) -> str:
    lower = {c.lower(): c for c in choices}
    close = difflib.get_close_matches(word.lower(), list(lower), n=1, cutoff=0.75)
    return f" (did you mean {lower[close[0]]!r}?)" if close else ""


def _decode(raw: bytes, path: str) -> str:
    m = _BAD_CONTROL_BYTES.search(raw)
    if m:
        line = raw[: m.start()].count(b"\n") + 1
        raise ParamFileError(
            f"not a text file: control byte 0x{m.group()[0]:02x} (binary data?)",
            path=path,
            line=line,
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        # ARIA reads bytes, so a hand-edited file with a Latin-1 comment (";café") loads
        # there; read it the same way.  Non-ASCII outside comments is still refused below.
        text = raw.decode("latin-1")
    bad = _BAD_CONTROL.search(text)
    if bad:
        line = text[: bad.start()].count("\n") + 1
        raise ParamFileError(
            f"not a text file: control character 0x{ord(bad.group()):02x} (binary data?)",
            path=path,
            line=line,
        )
    return text


class Note(str):
    """A warning: its text, and what kind of thing ARIA ignores or changes (for summaries)."""

    kind: str

    def __new__(cls, text: str, kind: str) -> Note:
        note = super().__new__(cls, text)
        note.kind = kind
        return note


#: warning kinds, as an import summary counts them
NOTE_KINDS = {
    "defaults": "type files lack keys (ARIA's built-in defaults apply)",
    "before-section": "keys above the first Section line (ARIA never applies them)",
    "unknown-section": "unknown sections (ARIA keeps the lines without effect)",
    "unknown-key": "unknown or misplaced keys (ARIA ignores them)",
    "obsolete-key": "obsolete keys (ARIA ignores them)",
    "repeated": "repeated keys (the last value wins)",
    "ignored-text": "text ARIA ignores (after a value, or a wrapped comment without ';')",
    "empty-value": "keys without a value (ARIA keeps the earlier value)",
    "sonar": "sonar lines ARIA reads differently",
    "number-text": "laser values ARIA reads only in part",
    "validate": "files written as ARIA reads them that do not validate",
}

#: keys older ARIA releases registered and later ones ignore (docs/params.dox, ArRobotParams.h)
OBSOLETE_KEYS = {"laserpossessed": "LaserPossessed", "gpspossessed": "GPSPossessed"}

#: STRING keys ARIA's laser code reads with strtod (ArLaser::laserPullUnsetParamsFromRobot)
STRTOD_KEYS = ("LaserStartDegrees", "LaserEndDegrees", "LaserIncrement")
_STRTOD_PREFIX = re.compile(
    r"^[ \t\n\v\f\r]*[+-]?(?:0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|\.[0-9a-fA-F]+)(?:[pP][+-]?[0-9]+)?"
    r"|(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?|inf(?:inity)?|nan)",
    re.IGNORECASE,
)


def strtod_prefix(text: str) -> str:
    """The part of ``text`` C ``strtod`` reads (``"360"`` of ``"360/1024"``; ``""`` if none)."""
    m = _STRTOD_PREFIX.match(text)
    return m.group() if m else ""


def read_p(
    source: str | os.PathLike[str] | bytes,
    *,
    path: str | None = None,
    kind: str | None = None,
    name: str | None = None,
    defaults_dir: str | os.PathLike[str] | None = None,
) -> ImportResult:
    """Read an ARIA ``.p`` file (a path, or its bytes with ``path`` for messages).

    ``kind``: ``robot-type``, ``robot-name`` or ``None`` to choose as ARIA does:
    a file whose stem is a subclass ARIA knows, or equals the file's own
    ``Subclass`` (both lower-cased, as ARIA lower-cases the subtype), is the
    robot-type file ARIA loads for that subclass; any other file is a robot
    name's file.  The keys a robot-type file lacks take ARIA's built-in
    defaults for its subclass (the shipped type file, read from
    ``defaults_dir``; ARIA's generic defaults for a subclass it does not
    know), with one warning naming them.  ``name`` for a robot-name result
    defaults to the file stem.
    """
    from p2cfg.params.io import read_bounded

    if isinstance(source, bytes):
        raw = source
        where = path or "<bytes>"
    else:
        where = path or str(source)
        raw = read_bounded(source)
    if kind is not None and kind not in KINDS:
        raise ParamFileError(
            f"unknown kind {kind!r}; expected one of {', '.join(KINDS)}", path=where
        )
    text = _decode(raw, where)
    reader = _Reader(where)
    for lineno, line in enumerate(_lines(text), 1):
        reader.feed(lineno, line)
    return reader.finish(kind=kind, name=name, defaults_dir=defaults_dir)


def _lines(text: str) -> list[str]:
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    return lines


def _code_part(line: str) -> tuple[str, bool]:
    """(the line up to its first ``;`` or ``#``, with CR removed; whether it had a comment)."""
    cut = len(line)
    for ch in ";#":
        i = line.find(ch)
        if i != -1 and i < cut:
            cut = i
    return line[:cut].replace("\r", ""), cut < len(line)


def decide_kind(stem: str, subclass: Any) -> str:
    """robot-type for the file ARIA loads for a subclass (see :func:`read_p`), else robot-name."""
    from p2cfg.params.subtypes import ascii_lower, is_known

    if is_known(stem):
        return KIND_TYPE
    if isinstance(subclass, str) and subclass and ascii_lower(subclass) == ascii_lower(stem):
        return KIND_TYPE
    return KIND_NAME


class _Reader:
    """ARIA's reading of one file, line by line (``ArFileParser`` / ``ArConfig``)."""

    def __init__(self, where: str) -> None:
        self.cat = load_catalog()
        self.where = where
        self.result = ImportResult(data={}, path=where)
        self.errors: list[tuple[int, str]] = []
        self.values: dict[str, dict[str, Any]] = {}
        self.units: dict[tuple[str, str], dict[int, dict[str, Any]]] = {}
        self.seen: dict[tuple[str, str], int] = {}
        self.current: SectionInfo | None = None
        self.in_unknown_section: str | None = None
        self.prev_kind = "blank"  # blank | comment | code | junk
        self.mtx_line: dict[str, int] = {}
        self.mtx_max: dict[str, int] = {}
        self.count_line: dict[str, int] = {}
        self.sections_seen = 0

    def warn(self, lineno: int, message: str, kind: str) -> None:
        self.result.warnings.append(Note(f"{self.where}:{lineno}: {message}", kind))

    # -- one line

    def feed(self, lineno: int, line: str) -> None:
        if len(line) > MAX_LINE:
            raise ParamFileError(
                f"line is {len(line)} characters long; ARIA reads at most {MAX_LINE} per line",
                path=self.where,
                line=lineno,
            )
        code, commented = _code_part(line)
        if not code.strip(_WS):
            self.prev_kind = "comment" if commented else "blank"
            return
        self.result.code_lines += 1
        if not code.isascii():
            raise ParamFileError(
                "non-ASCII text outside a comment (ARIA parameter files are ASCII)",
                path=self.where,
                line=lineno,
            )
        keyword, quoted, rest = split_keyword(code)
        tokens = [keyword, *tokenize(rest)]
        low = keyword.lower()
        if self._lost_comment(lineno, code, commented, low):
            return
        self.prev_kind = "code"
        if quoted and self._quoted_unknown(lineno, keyword, low):
            return
        if low == "configversion":
            self.result.config_version = tokens[1] if len(tokens) > 1 else ""
        elif low == "section":
            self._section(lineno, " ".join(tokens[1:]))
        elif self.current is None:
            self._sectionless(lineno, keyword)
        else:
            info = self.current.by_lower.get(low)
            if info is None:
                self._unknown_key(lineno, keyword, low)
            else:
                try:
                    self._entry(lineno, info, tokens[1:])
                except AriaValueError as exc:
                    self.errors.append((lineno, str(exc)))

    def _lost_comment(self, lineno: int, code: str, commented: bool, low: str) -> bool:
        """A wrapped comment line that lost its ``;`` (ARIA <= 2.9.4 writer bug)."""
        cur = self.current
        if (
            self.prev_kind not in ("comment", "junk")
            or commented
            or code[:1] not in (" ", "\t")
            or low == "section"
            or (cur is not None and low in cur.by_lower)
        ):
            return False
        self.prev_kind = "junk"
        self.result.lost_comment_lines += 1
        if cur is None or cur.name not in ("Sonar parameters", "IR parameters"):
            self.warn(
                lineno,
                f"indented text {code.strip()[:40]!r} after a comment is taken as comment text",
                "ignored-text",
            )
        return True

    def _quoted_unknown(self, lineno: int, keyword: str, low: str) -> bool:
        cur = self.current
        if cur is None or low in cur.by_lower or low in ("section", "configversion"):
            return False
        shown_key = '"' + keyword + '"'
        self.warn(
            lineno,
            f"quoted key {shown_key!r}: ARIA's robot parameters have no such key; ignored",
            "unknown-key",
        )
        return True

    def _section(self, lineno: int, sname: str) -> None:
        self.sections_seen += 1
        sec = self.cat.section(sname)
        if sec is not None:
            self.current = sec
            self.in_unknown_section = None
            self.values.setdefault(sec.name, {})
            return
        self.current = None
        self.in_unknown_section = sname
        if _NUMBERED_SECTION.match(sname):
            message = (
                f"unknown section {sname!r}: ARIA has it only in applications that raise its maximum "
                "number of these devices (Aria::setMaxNum...); with the default maximums it keeps "
                "the lines without effect, and p2cfg does not import them"
            )
        else:
            message = (
                f"unknown section {sname!r}{_suggest(sname, list(self.cat.sections))}; "
                "ARIA keeps its lines but they have no effect"
            )
        self.warn(lineno, message, "unknown-section")

    def _sectionless(self, lineno: int, keyword: str) -> None:
        if self.in_unknown_section is not None:
            return
        self.result.keys_before_section.append(lineno)
        self.warn(
            lineno,
            f"{keyword!r} is above the first Section line; ARIA never applies it "
            "(and rejects it in a robot's name file)",
            "before-section",
        )

    def _unknown_key(self, lineno: int, keyword: str, low: str) -> None:
        cur = self.current
        assert cur is not None
        homes = self.cat.key_homes.get(low)
        if homes:
            self.warn(
                lineno,
                f"{keyword!r} belongs to section {homes[0]!r}, not {cur.name!r}; ARIA ignores it here",
                "unknown-key",
            )
        elif low in OBSOLETE_KEYS:
            self.warn(
                lineno,
                f"{keyword!r} is obsolete: older ARIA releases read it, ARIA 2.9 and later ignore it",
                "obsolete-key",
            )
        else:
            self.warn(
                lineno,
                f"unknown key {keyword!r} in section {cur.name!r}{_suggest(keyword, list(cur.keys))}; ARIA ignores it",
                "unknown-key",
            )

    # -- one entry

    def _entry(self, lineno: int, info: KeyInfo, args: list[str]) -> None:
        cur = self.current
        assert cur is not None
        if info.is_list:
            self._unit(lineno, info, args)
            return
        slot = (cur.name, info.key)
        if not args:
            if not self._empty(lineno, info, slot):
                return
            value: Any = ""
        else:
            value = parse_scalar(info, args)
            if info.aria_type in ("INT", "DOUBLE", "BOOL") and len(args) > 1:
                self.warn(
                    lineno,
                    f"{info.key}: text after the first value ({' '.join(args[1:])!r}) is ignored, as ARIA does",
                    "ignored-text",
                )
            if info.key in STRTOD_KEYS:
                self._strtod_note(lineno, info, value)
        if slot in self.seen:
            self.warn(
                lineno,
                f"{info.key} repeated in section {cur.name!r} (first on line {self.seen[slot]}); the last value wins",
                "repeated",
            )
        self.seen[slot] = lineno
        self.values.setdefault(cur.name, {})[info.key] = value
        if info.key == "SonarNum":
            self.count_line[cur.name] = lineno

    def _empty(self, lineno: int, info: KeyInfo, slot: tuple[str, str]) -> bool:
        """Whether a key without a value sets ``""`` (a STRING, or a first CPPSTRING)."""
        if info.aria_type == "STRING":
            return True
        if info.aria_type == "CPPSTRING":
            earlier = self.values.get(slot[0], {}).get(info.key)
            if slot in self.seen and earlier:
                self.warn(
                    lineno,
                    f"{info.key} has no value; ARIA ignores the line and keeps {earlier!r} "
                    f"from line {self.seen[slot]}",
                    "empty-value",
                )
                return False
            return True
        self.warn(
            lineno,
            f"{info.key} has no value; ARIA ignores the line and keeps the earlier value",
            "empty-value",
        )
        return False

    def _strtod_note(self, lineno: int, info: KeyInfo, value: str) -> None:
        """ARIA keeps these as text; its laser code reads the number strtod finds at the start."""
        head = strtod_prefix(value)
        if head == value:
            return
        if head:
            message = (
                f"{info.key} {value!r}: ARIA keeps the text, but its laser code reads it with strtod, "
                f"which stops after {head.strip()!r}: a laser that takes this setting gets "
                f"{_fmt_num(float.fromhex(head) if 'x' in head.lower() else float(head))}; "
                "write the number itself (ARIA does no arithmetic)"
            )
        else:
            message = (
                f"{info.key} {value!r} is not a number: ARIA keeps the text, but a laser that takes "
                "this setting fails to connect"
            )
        self.warn(lineno, message, "number-text")

    def _unit(self, lineno: int, info: KeyInfo, args: list[str]) -> None:
        cur = self.current
        assert cur is not None
        entry, notes = parse_unit(info, args)
        for note in notes:
            self.warn(lineno, note, "sonar")
        table = self.units.setdefault((cur.name, info.key), {})
        old = table.get(entry["index"])
        if old is not None and len(entry) == 4:
            old.update(entry)
        else:
            if old is not None:
                self.warn(
                    lineno,
                    f"{info.key} {entry['index']} repeated; the later line replaces the entry",
                    "repeated",
                )
            table[entry["index"]] = entry
        if info.key == "SonarUnit" and len(entry) > 4:
            self.mtx_line[cur.name] = lineno
            self.mtx_max[cur.name] = max(self.mtx_max.get(cur.name, -1), entry["index"])

    # -- the end of the file

    def finish(
        self, *, kind: str | None, name: str | None, defaults_dir: str | os.PathLike[str] | None
    ) -> ImportResult:
        result = self.result
        where = self.where
        if not self.sections_seen and not self.values and result.keys_before_section:
            raise ParamFileError(
                "not an ARIA parameter file: no 'Section' line and no robot parameter keys",
                path=where,
                hint="ARIA .p files start with 'ConfigVersion 2.0' and group keys under "
                "'Section <name>' lines",
            )
        if self.errors:
            lineno, message = self.errors[0]
            n = len(self.errors) - 1
            more = f" (and {n} more problem{'s' if n > 1 else ''})" if n else ""
            raise ParamFileError(message + more, path=where, line=lineno)
        folded = self._fold_mtx()
        data, result.complete = self._assemble()
        stem = Path(where).stem
        if kind is None:
            gen = data.get("General settings") or {}
            kind = decide_kind(stem, gen.get("Subclass"))
        if kind == KIND_NAME:
            # in an override file the count the MTX lines set depends on the units ARIA
            # already knows; p2cfg.params.model.merge works it out at lookup time.  A
            # SonarNum line of the file stays: export writes it before the SonarUnit lines,
            # where ARIA reads it the same way
            for sname, count in folded.items():
                if count is None:
                    data[sname].pop("SonarNum", None)
                else:
                    data[sname]["SonarNum"] = count
            head: dict[str, Any] = {"kind": kind, "name": name if name is not None else stem}
        else:
            head = {"kind": kind}
            data = self._on_defaults(data, stem, defaults_dir)
        head.update(data)
        result.data = head
        return result

    def _fold_mtx(self) -> dict[str, int | None]:
        """Apply ARIA's MTX SonarUnit rule for SonarNum; returns the sections it set.

        ARIA's MTX SonarUnit handler sets the sonar count to the highest MTX unit
        number + 1 (or more: the count of units it already knows, from its built-in
        defaults or an earlier file; see p2cfg.params.model.merge); classic 4-field
        lines do not count.  It wins over a SonarNum line that comes before the last
        MTX line.  The YAML form has no line order (export writes SonarNum first),
        so a SonarNum line after the MTX lines cannot be kept as ARIA would read it.
        The result maps each section whose count the MTX lines set to the SonarNum
        the file itself gave there (None for none).
        """
        folded: dict[str, int | None] = {}
        for sname, lineno in self.mtx_line.items():
            count = self.mtx_max[sname] + 1
            old_count = self.values[sname].get("SonarNum")
            if self.count_line.get(sname, 0) < lineno:
                if old_count is not None and old_count != count:
                    self.warn(
                        lineno,
                        f"MTX SonarUnit lines set SonarNum to {count} (the file says {old_count}); ARIA uses "
                        f"{count}, or the number of sonar units it already knows if that is more",
                        "sonar",
                    )
                self.values[sname]["SonarNum"] = count
                folded[sname] = old_count
            elif old_count != count:
                self.warn(
                    self.count_line[sname],
                    f"SonarNum {old_count} comes after the MTX SonarUnit lines, so ARIA uses it; the YAML "
                    f"form keeps it, but ARIA reading an exported file lets the MTX lines set SonarNum "
                    f"(to {count} or more)",
                    "sonar",
                )
        return folded

    def _assemble(self) -> tuple[dict[str, Any], bool]:
        """The sections and keys read, in ARIA's order, and whether every scalar key is there."""
        complete = True
        data: dict[str, Any] = {}
        for sname, sec in self.cat.sections.items():
            svals = self.values.get(sname)
            if svals is None:
                complete = False
                continue
            out: dict[str, Any] = {}
            for key, info in sec.keys.items():
                if info.is_list:
                    rows = self.units.get((sname, key))
                    if rows:
                        out[key] = [rows[i] for i in sorted(rows)]
                elif key in svals:
                    out[key] = svals[key]
                else:
                    complete = False
            data[sname] = out
        return data, complete

    def _on_defaults(
        self, data: dict[str, Any], stem: str, defaults_dir: str | os.PathLike[str] | None
    ) -> dict[str, Any]:
        """A robot-type file as ARIA loads it: on top of its built-in defaults.

        Keys the file lacks keep the defaults (one warning names them), list
        entries merge by unit number, and an empty CPPSTRING keeps the default.
        """
        from p2cfg.params.model import merge
        from p2cfg.params.subtypes import builtin_defaults, is_known

        try:
            defaults, _ = builtin_defaults(stem, defaults_dir)
        except ParamFileError as exc:
            raise ParamFileError(
                f"cannot read the built-in defaults for {stem!r}: {exc}", path=self.where
            ) from exc
        missing = _missing_keys(self.cat, data, defaults)
        merged, notes = merge(defaults, data)
        for note in notes:
            self.result.warnings.append(Note(f"{self.where}: {note}", "empty-value"))
        if missing:
            whose = f"its built-in defaults for {stem!r}" if is_known(stem) else "its generic defaults"
            shown = ", ".join(missing[:6]) + (f", ... ({len(missing)} in all)" if len(missing) > 6 else "")
            self.result.warnings.append(
                Note(
                    f"{self.where}: a robot-type file without {len(missing)} key(s) ARIA registers "
                    f"({shown}); ARIA keeps {whose} for them, and so does p2cfg",
                    "defaults",
                )
            )
        self.result.defaulted = missing
        self._sonar_notes(data, defaults, merged)
        return {s: merged[s] for s in self.cat.sections if s in merged}

    def _sonar_notes(self, data: dict[str, Any], defaults: dict[str, Any], merged: dict[str, Any]) -> None:
        """Sonar slots a type file leaves to the defaults, or that no entry places."""
        own = {u["index"] for u in (data.get("Sonar parameters") or {}).get("SonarUnit") or ()}
        sonar = merged.get("Sonar parameters") or {}
        count = sonar.get("SonarNum")
        have = {u["index"] for u in sonar.get("SonarUnit") or ()}
        kept = sorted(have - own) if own else []
        if kept and isinstance(count, int):
            kept = [i for i in kept if i < count]
        if kept:
            self.result.warnings.append(Note(
                f"{self.where}: SonarUnit {_ranges(kept)} not in the file; ARIA keeps its built-in "
                "entries for them, and so does p2cfg",
                "defaults",
            ))
        if isinstance(count, int) and count > 0:
            # slots the defaults themselves leave empty (powerbot's sonar 31) are ARIA's own
            base = defaults.get("Sonar parameters") or {}
            base_count = base["SonarNum"] if isinstance(base.get("SonarNum"), int) else 0
            lacking = [i for i in range(min(count, 1000)) if i not in have and i >= base_count]
            if lacking:
                them = "it" if len(lacking) == 1 else "them"
                self.result.warnings.append(Note(
                    f"{self.where}: SonarNum {count}, but no SonarUnit line here or in ARIA's defaults "
                    f"places sonar {_ranges(lacking)}: ARIA puts {them} at x 0, y 0, th 0",
                    "sonar",
                ))


def _ranges(numbers: list[int]) -> str:
    """``[0, 1, 2, 5]`` as ``0-2, 5``."""
    out: list[str] = []
    start = prev = numbers[0]
    for n in [*numbers[1:], None]:
        if n is not None and n == prev + 1:
            prev = n
            continue
        out.append(str(start) if start == prev else f"{start}-{prev}")
        if n is not None:
            start = prev = n
    return ", ".join(out)


def _missing_keys(cat: Catalog, data: dict[str, Any], defaults: dict[str, Any]) -> list[str]:
    """``Section/Key`` for every scalar key (and default list) ``data`` lacks."""
    missing: list[str] = []
    for sname, sec in cat.sections.items():
        have = data.get(sname) or {}
        base = defaults.get(sname) or {}
        for key, info in sec.keys.items():
            if key in have:
                continue
            if info.is_list and not base.get(key):
                continue
            missing.append(f"{sname}/{key}")
    return missing


# -- writing ---------------------------------------------------------------------------


def _wrap(first: str, words: list[str], indent: str) -> list[str]:
    """ARIA's comment word wrap.

    ``first`` is the start of the first line (ending in ``"; "``); a word moves to a
    new line (``indent`` + words) when ``len(line) + 1 + len(word) > 80``, the 1
    being counted for the first word too; a new line always takes one word.
    """
    out: list[str] = []
    cur = first
    empty = True
    wrapped = False
    for word in words:
        if not wrapped and len(cur) + 1 + len(word) > WRAP_WIDTH:
            out.append(cur)
            cur = indent
            empty = True
            wrapped = True
        cur = cur + word if empty else cur + " " + word
        empty = False
        wrapped = False
    out.append(cur)
    return out


def _bounds_text(info: KeyInfo) -> str:
    lo, hi = info.aria_range or (None, None)

    def f(v: Any) -> str:
        return f"{int(v):d}" if info.aria_type == "INT" else f"{float(v):g}"

    if lo is not None and hi is not None:
        return f"range [{f(lo)}, {f(hi)}]"
    if lo is not None:
        return f"minimum {f(lo)}"
    return f"maximum {f(hi)}"


def format_value(info: KeyInfo, value: Any) -> str:
    """A scalar value as ARIA's writer prints it."""
    t = info.aria_type
    if t == "INT":
        if isinstance(value, float) and value.is_integer():
            value = int(value)  # 10.0 is the integer 10 (JSON Schema, and validate, agree)
        if isinstance(value, bool) or not isinstance(value, int):
            raise ParamFileError(f"{info.section}/{info.key}: {value!r} is not an integer")
        return f"{value:d}"
    if t == "DOUBLE":
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ParamFileError(f"{info.section}/{info.key}: {value!r} is not a number")
        if isinstance(value, float) and not math.isfinite(value):  # ARIA's atof reads 'nan'
            raise ParamFileError(f"{info.section}/{info.key}: {value!r} is not a finite number")
        return format_double(float(value))
    if t == "BOOL":
        if not isinstance(value, bool):
            raise ParamFileError(f"{info.section}/{info.key}: {value!r} is not true or false")
        return "true" if value else "false"
    if not isinstance(value, str):
        raise ParamFileError(f"{info.section}/{info.key}: {value!r} is not a string")
    if any(c in value for c in ";#\r\n") or not value.isascii():
        raise ParamFileError(
            f"{info.section}/{info.key}: {value!r} cannot be written to an ARIA file"
        )
    if "\\ " in value:
        # ARIA's tokenizer reads backslash-space as a space: the value would change
        raise ParamFileError(
            f"{info.section}/{info.key}: {value!r} cannot be written to an ARIA file: "
            "ARIA reads a backslash before a space as a plain space"
        )
    return value


def format_double(value: float) -> str:
    """A DOUBLE as ARIA's writer prints it (``%.5f``), unless that would change it.

    ARIA's own writer rounds to 5 decimals (``0.001534`` becomes ``0.00153``), and
    ARIA then loads the rounded value.  p2cfg writes a value that ``%.5f`` cannot
    hold with all its digits, in plain notation (``0.001534``, ``0.0000001``), so
    that ARIA loads exactly the value of the YAML file.  Every value in ARIA's
    shipped files has at most 5 decimals and is written as ARIA writes it.
    """
    text = f"{value:.5f}"
    if not math.isfinite(value) or float(text) == value:
        return text
    from decimal import Decimal

    return format(Decimal(repr(value)), "f")


def _unit_line(info: KeyInfo, entry: dict[str, Any]) -> str:
    f = info.fields
    if info.key == "IRUnit":
        return "IRUnit " + " ".join(str(int(entry[n])) for n in f)
    pose = [str(int(entry[n])) for n in f[:4]]
    if "mtxBoard" in entry:
        ints = [int(entry.get(n, 0)) for n in f[4:9]]
        board, unit, gain, thr, rng = ints
        if board >= 1 and unit >= 1 and gain >= 0 and thr >= 0 and rng >= 0:
            flag = "1" if entry.get(f[9], True) else "0"
            return "SonarUnit " + " ".join(pose + [str(v) for v in ints] + [flag])
    return "SonarUnit " + " ".join(pose)


def write_p(data: dict[str, Any], *, validate: bool = True, path: str | None = None) -> str:
    """The ARIA ``.p`` text for a parameter set (see the module docstring).

    A robot-type set is written in full (every section and key); a robot-name
    set only with the sections and keys it has.  With ``validate`` the set is
    first checked against its schema; problems raise :class:`ParamFileError`.
    """
    kind = data.get("kind")
    if validate:
        problems = schema_errors(data)
        if problems:
            more = f" (and {len(problems) - 1} more)" if len(problems) > 1 else ""
            raise ParamFileError(f"not a valid parameter set: {problems[0]}{more}", path=path)
    cat: Catalog = load_catalog()
    full = kind == KIND_TYPE
    out: list[str] = [f"ConfigVersion {cat.config_version}", ";SectionFlags for : "]
    if cat.header_comment:
        out.extend(_wrap("; ", cat.header_comment.split(), "; "))
    for sname, sec in cat.sections.items():
        svals = data.get(sname)
        if svals is None:
            if full:
                raise ParamFileError(f"section {sname!r} is missing", path=path)
            continue
        out.append("")
        out.append(f"Section {sname}")
        if sec.comment:
            out.extend(_wrap("; ", sec.comment.split(), "; "))
        out.append(f";SectionFlags for {sname}: ")
        for key, info in sec.keys.items():
            if info.is_list:
                entries = svals.get(key)
                if entries is None and not full:
                    continue
                indent = " " * COMMENT_COLUMN + "; "
                out.extend(_wrap(indent, info.comment.split(), indent))
                indexes = [e["index"] for e in entries or []]
                twice = sorted({i for i in indexes if indexes.count(i) > 1})
                if twice:
                    raise ParamFileError(
                        f"{sname}/{key}: index {twice[0]} appears more than once; ARIA would keep "
                        "only the last entry of each unit",
                        path=path,
                    )
                for entry in sorted(entries or [], key=lambda e: e["index"]):
                    out.append(_unit_line(info, entry))
                continue
            if key not in svals:
                if full:
                    raise ParamFileError(f"{sname}/{key} is missing", path=path)
                continue
            head = f"{key} {format_value(info, svals[key])}"
            head = head.ljust(COMMENT_COLUMN) if len(head) < COMMENT_COLUMN else head + " "
            comment = info.comment
            if info.aria_range is not None:
                comment = f"{_bounds_text(info)}, {comment}"
            out.extend(_wrap(head + "; ", comment.split(), " " * COMMENT_COLUMN + "; "))
    return "\n".join(out) + "\n"


# -- file to file ---------------------------------------------------------------------


@dataclass
class Converted:
    """One file written (or left alone) by :func:`import_file` / :func:`export_file`."""

    source: str
    target: str
    status: str  # "written" | "unchanged"
    kind: str
    warnings: list[str] = field(default_factory=list)


def _write_target(target: Path, data: bytes, *, kind: str, force: bool) -> str:
    """Write ``data`` (a file of ``kind``) to ``target`` unless an identical file is there;
    refuse a different one (and what the write guard refuses, :mod:`p2cfg.writeguard`)."""
    from p2cfg.fileio import update_text

    wanted = data.decode("utf-8", "surrogateescape")
    status = ["written"]

    def transform(current: str | None) -> str:
        if current == wanted:
            status[0] = "unchanged"
        elif current is not None and not force:
            raise ParamFileError("exists and differs; not overwritten", path=str(target),
                                 hint="use --force to replace it")
        return wanted

    update_text(target, transform, kind=kind, force=force)
    return status[0]


def _check_dir(to_dir: str | os.PathLike[str]) -> Path:
    """The --to directory, made (with its parents) when it does not exist yet."""
    d = Path(to_dir)
    if d.is_dir():
        return d
    if d.exists() or d.is_symlink():
        raise ParamFileError("not a directory", path=str(d))
    try:
        d.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ParamFileError(f"cannot make the directory: {exc.strerror or exc}", path=str(d)) from exc
    return d


def import_file(
    source: str | os.PathLike[str],
    to_dir: str | os.PathLike[str],
    *,
    kind: str | None = None,
    force: bool = False,
) -> Converted:
    """Read an ARIA ``.p`` file and write ``to_dir/<stem>.yaml``."""
    from p2cfg.params.model import dump_yaml

    d = _check_dir(to_dir)
    src = Path(source)
    target = _import_target(src, d)
    result = read_p(src, kind=kind, name=src.stem)
    if not result.code_lines:
        raise ParamFileError("holds no parameters (it is empty, or only comments); nothing imported",
                             path=str(src), hint="ARIA reads nothing from it: check it is the file you "
                             "meant (a copy cut short?)")
    _refuse_non_finite(result.data, src)
    text = dump_yaml(result.data)
    status = _write_target(target, text.encode("utf-8"), kind=result.data["kind"], force=force)
    notes = list(result.warnings)
    invalid = _invalid_note(result.data, target)
    if invalid is not None:
        notes.append(invalid)
    return Converted(str(src), str(target), status, result.data["kind"], notes)


def _refuse_non_finite(data: dict[str, Any], src: Path) -> None:
    """NaN and the infinities (ARIA's ``atof`` reads ``nan``, ``inf``) are refused where they
    enter, as validate refuses them: no YAML file holds ``.nan``."""
    for section, body in data.items():
        for key, value in body.items() if isinstance(body, dict) else ():
            items = value if isinstance(value, list) else [{"": value}]
            for item in items:
                for name, v in item.items() if isinstance(item, dict) else ():
                    if isinstance(v, float) and not math.isfinite(v):
                        where = f"{section}/{key}" + (f" {name}" if name else "")
                        raise ParamFileError(
                            f"{where}: {v!r} is not a finite number (NaN and infinities are refused); "
                            "nothing imported", path=str(src),
                            hint="no robot has such a value: write the number in the .p file")


def _invalid_note(data: dict[str, Any], target: Path) -> Note | None:
    """A warning when what was written does not validate (validate's verdict)."""
    from p2cfg.params.model import schema_errors
    from p2cfg.validation.schema import schema_for_kind

    if schema_for_kind(data["kind"]).is_valid(data):
        return None
    # ARIA accepts values p2cfg's schema calls out of range (a sonar at th 400, say): the
    # file is written as ARIA would read it, and the user is told it will not validate
    problems = schema_errors(data, data["kind"])
    shown = "; ".join(problems[:3]) + (f"; and {len(problems) - 3} more" if len(problems) > 3 else "")
    return Note(
        f"{target}: written as ARIA reads it, but it does not validate "
        f"(p2cfg validate says why): {shown}",
        "validate",
    )


def export_file(
    source: str | os.PathLike[str],
    to_dir: str | os.PathLike[str],
    *,
    force: bool = False,
) -> Converted:
    """Read a YAML parameter file and write ``to_dir/<stem>.p`` in ARIA's layout."""
    from p2cfg.kinds import ARIA
    from p2cfg.params.io import load_param_file

    d = _check_dir(to_dir)
    src = Path(source)
    data = load_param_file(src)
    target = _export_target(src, d)
    text = write_p(data, path=str(src))
    status = _write_target(target, text.encode("ascii"), kind=ARIA, force=force)
    return Converted(
        str(src), str(target), status, str(data.get("kind")), _export_notes(data, target.stem)
    )


def _import_target(src: Path, d: Path) -> Path:
    from p2cfg.params.names import name_to_stem

    return d / f"{name_to_stem(src.stem if src.suffix == '.p' else src.name)}.yaml"


def _export_target(src: Path, d: Path) -> Path:
    from p2cfg.params.names import name_to_stem

    return d / f"{name_to_stem(src.stem if src.suffix in ('.yaml', '.yml') else src.name)}.p"


def _check_targets(convert: Any, sources: list[str], to_dir: str | os.PathLike[str]) -> None:
    """Two sources that would be written to one file: refused before anything is written."""
    from p2cfg.writeguard import distinct_targets

    target = _export_target if convert is export_file else _import_target
    pairs = []
    for src in sources:
        try:
            pairs.append((src, target(Path(src), Path(to_dir))))
        except P2cfgError:
            continue  # the conversion itself reports a name that cannot be a file name
    distinct_targets(pairs)


@dataclass
class Batch:
    """What :func:`convert_all` did with each file: converted, or the error that stopped it."""

    verb: str  # "imported" | "exported"
    to_dir: str
    #: whether ``to_dir`` was created for this batch
    created: bool = False
    #: per source file, in order: the conversion or the error
    items: list[tuple[str, Converted | P2cfgError]] = field(default_factory=list)

    @property
    def done(self) -> list[Converted]:
        return [c for _, c in self.items if isinstance(c, Converted)]

    @property
    def failed(self) -> list[tuple[str, P2cfgError]]:
        return [(s, e) for s, e in self.items if not isinstance(e, Converted)]

    def summary(self) -> dict[str, Any]:
        """Counts: files, by kind, by status, and warnings by kind (see :data:`NOTE_KINDS`)."""
        done = self.done
        warnings: dict[str, int] = {}
        for c in done:
            for w in c.warnings:
                k = getattr(w, "kind", "other")
                warnings[k] = warnings.get(k, 0) + 1
        return {
            "files": len(self.items),
            "kinds": {k: sum(c.kind == k for c in done) for k in KINDS},
            "written": sum(c.status == "written" for c in done),
            "unchanged": sum(c.status == "unchanged" for c in done),
            "failed": len(self.failed),
            "warnings": {k: warnings[k] for k in sorted(warnings, key=lambda k: (-warnings[k], k))},
        }

    def summary_lines(self) -> list[str]:
        """The summary as text, one line for the files and one per kind of warning."""
        s = self.summary()
        kinds = ", ".join(f"{n} {k}" for k, n in s["kinds"].items() if n) or "nothing converted"
        lines = [
            f"{s['files']} file{'s' if s['files'] != 1 else ''} {self.verb} into {self.to_dir}: "
            f"{kinds} ({s['written']} written, {s['unchanged']} unchanged, {s['failed']} failed)"
        ]
        total = sum(s["warnings"].values())
        if total:
            lines.append(f"warnings ({total}):")
            width = len(str(max(s["warnings"].values())))
            for k, n in s["warnings"].items():
                lines.append(f"  {n:>{width}}  {NOTE_KINDS.get(k, k)}")
        return lines


def expand_sources(paths: list[str] | tuple[str, ...], suffix: str) -> tuple[list[str], bool]:
    """The files to convert: a directory gives its ``*<suffix>`` files, in name order.

    Returns the files and whether this is a batch (a directory, or more than one
    file) that a summary describes better than a line per file.  A directory
    without such files raises :class:`ParamFileError`.
    """
    out: list[str] = []
    batch = len(paths) > 1
    for p in paths:
        d = Path(p)
        if not d.is_dir():
            out.append(p)
            continue
        batch = True
        found = sorted(str(f) for f in d.iterdir() if f.name.endswith(suffix) and not f.is_dir())
        if not found:
            raise ParamFileError(f"no {suffix} files in this directory", path=p)
        out.extend(found)
    return out, batch


def _target_dir(to_dir: str | os.PathLike[str]) -> bool:
    """Make the directory a batch writes into, if it is missing (one error, before any
    file, if it cannot be); whether it was made."""
    if Path(to_dir).is_dir():
        return False
    _check_dir(to_dir)
    return True


def convert_all(
    convert: Any, sources: list[str], to_dir: str | os.PathLike[str], **kwargs: Any
) -> Batch:
    """Run ``convert`` (:func:`import_file` or :func:`export_file`) on each file.

    A file that fails does not stop the others; its error is kept in the result.  A
    missing ``to_dir`` is made first (``Batch.created``); one that cannot be is one error.
    """
    verb = "exported" if convert is export_file else "imported"
    _check_targets(convert, sources, to_dir)
    batch = Batch(verb, str(to_dir))
    batch.created = _target_dir(to_dir)
    for src in sources:
        try:
            batch.items.append((src, convert(src, to_dir, **kwargs)))
        except P2cfgError as exc:
            batch.items.append((src, exc))
    return batch


def _export_notes(data: dict[str, Any], stem: str) -> list[str]:
    """Warnings when ARIA would not load ``<stem>.p`` for the robot the data is for."""
    from p2cfg.params.subtypes import FILE_ALIASES, ascii_lower
    from p2cfg.text import safe

    notes: list[str] = []
    if data.get("kind") == KIND_NAME:
        name = data.get("name")
        if isinstance(name, str) and name != stem:
            notes.append(
                f"{safe(stem)}.p holds the overrides for robot '{safe(name)}', but ARIA loads "
                f"params/{safe(name)}.p for that robot (the name exactly as the robot reports it)"
            )
        return notes
    gen = data.get("General settings")
    sub = gen.get("Subclass") if isinstance(gen, dict) else None
    if isinstance(sub, str) and sub:
        want = FILE_ALIASES.get(ascii_lower(sub), ascii_lower(sub))
        if stem != want and ascii_lower(stem) == want:
            notes.append(
                f"ARIA looks for params/{safe(want)}.p (the subclass lower-cased); on a "
                f"case-sensitive filesystem (Linux) it does not find {safe(stem)}.p"
            )
        elif stem != want:
            notes.append(
                f"{safe(stem)}.p is for subclass '{safe(sub)}', but ARIA loads params/{safe(want)}.p "
                "for that subclass; it reads this file only for a robot named "
                f"'{safe(stem)}'"
            )
    return notes


__all__ = [
    "Batch",
    "Converted",
    "convert_all",
    "expand_sources",
    "export_file",
    "import_file",
    "ImportResult",
    "parse_bool",
    "parse_double",
    "parse_int",
    "read_p",
    "tokenize",
    "write_p",
]
