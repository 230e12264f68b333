"""ARIA ``.p`` robot parameter files: the writer (exporter).

The writer produces the layout of ARIA's ``ArConfig::writeFile`` (doubles with
5 decimals, comments at column 25 wrapped at 80 columns, ``;SectionFlags``
lines); the comment texts come from the schema's ``x-aria-comment``.  A double
that 5 decimals cannot hold is written with all its digits, so that ARIA loads
the value of the YAML file (:func:`format_double`).
"""

from __future__ import annotations

import math
from typing import Any

from p2cfg.errors import ParamFileError
from p2cfg.params.aria.values import _bounds_text
from p2cfg.params.model import KIND_TYPE, Catalog, KeyInfo, load_catalog, schema_errors

COMMENT_COLUMN = 25
WRAP_WIDTH = 80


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
