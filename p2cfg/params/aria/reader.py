"""ARIA ``.p`` robot parameter files: the reader (importer).

The reader follows ARIA's own line rules (``ArFileParser`` / ``ArConfig``): a
comment starts at the first ``;`` or ``#``; ``Section <name>`` selects a section
case-insensitively; every other line is ``<key> <value...>`` with the key matched
case-insensitively (a keyword in double quotes may contain spaces:
``"RobotRadius" 300``); values are whitespace-separated tokens re-joined with
single spaces, a backslash before a space keeping the space.  Numbers are read as
ARIA's ``strtol`` / ``strtod`` read them (``0x10``, ``0x-10``, exponents, hex
floats).  Types come from the schema catalog (:mod:`p2cfg.params.model`), values
follow :mod:`p2cfg.params.aria.values`.  It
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
"""

from __future__ import annotations

import difflib
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from p2cfg.errors import ParamFileError
from p2cfg.params.aria.values import (
    _WS,
    AriaValueError,
    _fmt_num,
    parse_scalar,
    parse_unit,
    split_keyword,
    tokenize,
)
from p2cfg.params.model import (
    KIND_NAME,
    KIND_TYPE,
    KINDS,
    Catalog,
    KeyInfo,
    SectionInfo,
    load_catalog,
)

#: ARIA reads lines with fgets into a 10,000-byte buffer
MAX_LINE = 9999
_BAD_CONTROL = re.compile(r"[\x00-\x08\x0e-\x1f\x7f]")
_BAD_CONTROL_BYTES = re.compile(rb"[\x00-\x08\x0e-\x1f\x7f]")


#: numbered sections ARIA creates only when an application raises its maximums
_NUMBERED_SECTION = re.compile(
    r"^(?:Laser [0-9]+ parameters|SonarBoard_[0-9]+|Battery_[0-9]+|LCD_[0-9]+"
    r"|PTZ [0-9]+ parameters|Video [0-9]+ parameters)$",
    re.IGNORECASE,
)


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
