"""ARIA's rules for the values of a ``.p`` file: tokens, keywords, numbers, ranges.

Numbers are read as ARIA's ``strtol`` / ``strtod`` read them (``0x10``,
``0x-10``, exponents, hex floats); values are whitespace-separated tokens, a
backslash before a space keeping the space; a keyword in double quotes may
contain spaces.  A value ARIA would reject raises :class:`AriaValueError`,
which the reader (:mod:`p2cfg.params.aria.reader`) turns into a
:class:`p2cfg.errors.ParamFileError` with the line.
"""

from __future__ import annotations

import math
import re
from typing import Any

from p2cfg.params.model import KeyInfo

INT_MIN, INT_MAX = -(2**31), 2**31 - 1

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


class AriaValueError(ValueError):
    """A value ARIA would reject (internal; becomes ParamFileError with a line)."""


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


def _bounds_text(info: KeyInfo) -> str:
    lo, hi = info.aria_range or (None, None)

    def f(v: Any) -> str:
        return f"{int(v):d}" if info.aria_type == "INT" else f"{float(v):g}"

    if lo is not None and hi is not None:
        return f"range [{f(lo)}, {f(hi)}]"
    if lo is not None:
        return f"minimum {f(lo)}"
    return f"maximum {f(hi)}"
