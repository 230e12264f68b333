"""Editing settings in parameter files and ``.rop`` files, in place and safely.

* Keys are addressed as ARIA users know them (:mod:`p2cfg.addressing`):
  ``RobotRadius``, ``Section.Key``, ``SonarUnit[3].x``.
* New values are typed by the schema, checked (:mod:`p2cfg.scalars`), and written by
  splicing the new scalar text over the old value's exact span in the original text:
  comments, key order, quoting and every untouched byte stay as they were (a
  one-value edit is a one-line diff).  Missing keys and sections are inserted
  in ARIA's order, with the file's own line ending (CRLF stays CRLF); a byte
  order mark stays.  The result is re-read with the same reader and validated
  before anything is written; the write is atomic.

Reading values is :mod:`p2cfg.reading`.
"""

from __future__ import annotations

import dataclasses
import difflib
import math
import os
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, cast

import yaml

# the domain gives the write guard the document kinds (it lies below them: p2cfg.writeguard)
from p2cfg import kinds as _kinds  # noqa: F401
from p2cfg.addressing import display_path, get_path, parse_address, resolve, schema_of
from p2cfg.errors import ParamFileError, SettingError
from p2cfg.layering import layer as layer
from p2cfg.layering import layering_warnings as layering_warnings
from p2cfg.layering import merge as merge
from p2cfg.layering import semantic_diff as semantic_diff
from p2cfg.scalars import parse_value, plain_ok, render_scalar
from p2cfg.validation.fast import json_equal
from p2cfg.validation.schema import Schema
from p2cfg.yamlio import YamlDoc, YPath, dotted_path, load_yaml, read_yaml

_EOL = re.compile("\r\n|[\r\n]")


def _line_end(text: str, offset: int) -> int:
    """The offset just after the line break (CR LF, LF or CR) ending the line that holds ``offset``."""
    m = _EOL.search(text, offset)
    return len(text) if m is None else m.end()


def _ends_line(text: str, at: int) -> bool:
    """``at`` is the start of the text or of a line."""
    return at == 0 or text[at - 1] in "\r\n"


def _comments_above(doc: YamlDoc, line: int) -> int:
    """The first line of the block of comment lines right above ``line`` (0-based), so that
    text inserted before a key does not separate it from its comments."""
    text = doc.text
    starts = doc.line_starts()
    while line > 0 and text[starts[line - 1] : starts[line]].lstrip().startswith("#"):
        line -= 1
    return line


def _aria_order(schema: Schema | None, path: YPath) -> list[str]:
    if schema is None:
        return []
    sub = schema.subschema(path) if path else schema.resolve(schema.document)[0]
    order = sub.get("x-aria-order") if isinstance(sub, dict) else None
    return list(order) if isinstance(order, list) else []


def _insert_in_mapping(doc: YamlDoc, mapping: Any, parent: YPath, key: str, body: str, schema: Schema | None) -> str:
    """Text with ``key: body`` added to a mapping node, in ARIA's order when known."""
    text = doc.text
    nl = doc.newline
    pairs = [(k, v) for k, v in mapping.value if isinstance(k, yaml.ScalarNode)]
    if not pairs:
        raise SettingError(f"cannot insert into the mapping at {dotted_path(parent) or 'the top level'}")
    order = _aria_order(schema, parent)
    before = None
    if key in order:
        later = set(order[order.index(key) + 1 :])
        before = next((k for k, _ in pairs if k.value in later), None)
    if mapping.flow_style:
        # {A: 1, C: 3} -> {A: 1, B: 2, C: 3}
        if before is not None:
            at = doc.offset(before.start_mark)
            return text[:at] + body + ", " + text[at:]
        at = doc.offset(pairs[-1][1].end_mark)
        return text[:at] + ", " + body + text[at:]
    indent = pairs[0][0].start_mark.column
    line = " " * indent + body + nl
    if before is not None:
        at = doc.line_starts()[_comments_above(doc, before.start_mark.line)]
        return text[:at] + line + text[at:]
    last_key, last_value = pairs[-1]
    end_mark = last_value.end_mark
    at = doc.offset(end_mark)
    if not (end_mark.column == 0 and end_mark.line > last_key.start_mark.line):
        at = _line_end(text, at)
    prefix = "" if _ends_line(text, at) else nl
    return text[:at] + prefix + line + text[at:]


def _with_value(doc: YamlDoc, path: YPath, value: Any, given: str | None, schema: Schema | None) -> str:
    """The document text with the value at ``path`` replaced (or inserted)."""
    text = doc.text
    node = doc.node(path)
    if node is not None:
        if not isinstance(node, yaml.ScalarNode):
            raise SettingError(f"{dotted_path(path)} is a list or mapping; set one of its values")
        if node.style in ("|", ">"):
            raise SettingError(f"{dotted_path(path)} is a block scalar; edit it by hand")
        new = render_scalar(value, style=node.style or None, given=given)
        start, end = doc.span(node)
        if node.style in ("", None) and node.value == "" and node.tag in ("!p",):
            # an empty value (``Key:``): write after the colon of its key
            knode = doc.node(path, key=True)
            kend = doc.offset(knode.end_mark) if knode is not None else start
            colon = text.index(":", kend)
            return text[: colon + 1] + " " + new + text[colon + 1 :]
        return text[:start] + new + text[end:]
    # insert: only mapping keys can be created
    if not path or any(isinstance(e, int) for e in path):
        raise SettingError(f"{dotted_path(path)} does not exist in this file")
    scalar = render_scalar(value, given=given)
    parent = path[:-1]
    pnode = doc.node(parent) if parent else doc.root
    key = cast(str, path[-1])  # no int elements (checked above): mapping keys
    key_text = render_scalar(key) if not plain_ok(key) else key
    nl = doc.newline
    if pnode is None:
        if len(parent) != 1:
            raise SettingError(f"{dotted_path(parent)} does not exist in this file")
        section = cast(str, parent[0])
        section_key = section if plain_ok(section) else render_scalar(section)
        block = f"{section_key}:{nl}  {key_text}: {scalar}{nl}"
        root = doc.root
        if root is None or not isinstance(root, yaml.MappingNode) or not root.value:
            sep = "" if _ends_line(text, len(text)) else nl
            return text + sep + block
        return _insert_block_top(doc, section, block, schema)
    if isinstance(pnode, yaml.ScalarNode) and pnode.style in ("", None) and pnode.value in ("", "~", "null", "Null", "NULL"):
        # an empty section (``Section:`` or ``Section: ~``)
        knode = doc.node(parent, key=True)
        colon = text.index(":", doc.offset(knode.end_mark))
        indent = knode.start_mark.column + 2
        end = _line_end(text, colon)
        tail = text[colon + 1 : end].rstrip("\r\n")
        if pnode.value:
            start, stop = doc.span(pnode)
            tail = (text[colon + 1 : start].rstrip(" ") + text[stop:end]).rstrip("\r\n").rstrip(" ")
        return text[: colon + 1] + tail + nl + " " * indent + f"{key_text}: {scalar}{nl}" + text[end:]
    if isinstance(pnode, yaml.MappingNode) and pnode.flow_style and not pnode.value:
        knode = doc.node(parent, key=True)
        start, end = doc.span(pnode)
        indent = (knode.start_mark.column if knode is not None else 0) + 2
        end_line = _line_end(text, end)
        rest = text[end:end_line].rstrip("\r\n")
        return text[:start].rstrip(" ") + rest + nl + " " * indent + f"{key_text}: {scalar}{nl}" + text[end_line:]
    if not isinstance(pnode, yaml.MappingNode):
        raise SettingError(f"{dotted_path(parent)} is not a mapping")
    return _insert_in_mapping(doc, pnode, parent, key, f"{key_text}: {scalar}", schema)


def _insert_block_top(doc: YamlDoc, section: str, block: str, schema: Schema | None) -> str:
    text = doc.text
    order = _aria_order(schema, ())
    pairs = [(k, v) for k, v in doc.root.value if isinstance(k, yaml.ScalarNode)]
    if section in order:
        later = set(order[order.index(section) + 1 :])
        before = next((k for k, _ in pairs if k.value in later), None)
        if before is not None:
            # keep a comment block that sits right above the later section with it
            at = doc.line_starts()[_comments_above(doc, before.start_mark.line)]
            return text[:at] + block + text[at:]
    sep = "" if _ends_line(text, len(text)) else doc.newline
    return text + sep + block


@dataclass
class EditResult:
    path: str
    old_text: str | None
    new_text: str
    changes: list[tuple[str, Any, Any]] = field(default_factory=list)  # (key, old, new)
    bom: bool = False  # the file starts with a UTF-8 byte order mark (kept; not in the texts)
    #: the directory made for a new file (the name file of a new robot directory), if any
    created_dir: str | None = None

    @property
    def changed(self) -> bool:
        return self.old_text != self.new_text

    @property
    def new_bytes(self) -> bytes:
        """What the file will hold: :attr:`new_text` in UTF-8, after the BOM it had."""
        return (b"\xef\xbb\xbf" if self.bom else b"") + self.new_text.encode("utf-8")

    def diff(self) -> str:
        old = (self.old_text or "").splitlines(keepends=True)
        new = self.new_text.splitlines(keepends=True)
        lines = difflib.unified_diff(old, new, fromfile=f"a/{self.path}", tofile=f"b/{self.path}")
        out = []
        for line in lines:
            out.append(line if line.endswith("\n") else line + "\n\\ No newline at end of file\n")
        return "".join(out)


def _new_name_file(path: Path) -> str:
    stem = path.name
    for suffix in (".yaml", ".yml"):
        if stem.endswith(suffix):
            stem = stem[: -len(suffix)]
    try:
        from p2cfg.params.names import check_name

        check_name(stem)
    except ImportError:  # pragma: no cover
        pass
    except Exception as exc:  # noqa: BLE001 - an unsafe name is refused
        raise SettingError(f"cannot create {path}: {exc}") from exc
    return f"# p2cfg robot parameters: {stem} (robot name)\nkind: robot-name\nname: {render_scalar(stem)}\n"


def split_assignment(item: str, example: str) -> tuple[str, str]:
    """``KEY=VALUE`` -> ``(KEY, VALUE)``; anything else raises ArgumentError (a usage error)."""
    if "=" not in item:
        from p2cfg.errors import ArgumentError

        raise ArgumentError(f"{item!r}: write KEY=VALUE (e.g. {example})")
    key_text, _, value_text = item.partition("=")
    return key_text, value_text


def plan_set(path: str | Path, assignments: list[str], *, create: bool = True) -> EditResult:
    """Work out the new text of ``path`` with ``KEY=VALUE`` assignments applied.

    Nothing is written.  Raises :class:`SettingError` for an unknown or
    ambiguous key, a bad value, or a result that would not validate.
    """
    from p2cfg.flash.rop import is_rop, read_rop

    p = Path(path)
    if is_rop(p):
        return _plan_set_rop(p, read_rop(p).text, assignments)
    if p.exists():
        return plan_set_text(p, read_yaml(p), assignments)
    if not create:
        raise ParamFileError("no such file", path=str(p))
    from p2cfg.kinds import ROBOT_NAME
    from p2cfg.writeguard import guard_target

    guard_target(p, None, kind=ROBOT_NAME, edit=True)  # a new file is a name file: its name must say so
    return plan_set_text(p, None, assignments)


def plan_set_text(path: str | Path, current: YamlDoc | str | None, assignments: list[str]) -> EditResult:
    """:func:`plan_set` on the file's ``current`` content (``None``: a new name file)."""
    from p2cfg.flash.rop import is_rop
    from p2cfg.kinds import check_doc

    p = Path(path)
    if is_rop(p):
        if not isinstance(current, str):
            raise ParamFileError("no such file", path=str(p))
        return _plan_set_rop(p, current, assignments)
    if isinstance(current, str):
        current = load_yaml(current.encode("utf-8", "surrogateescape"), str(p))
    if current is not None:
        doc = current
        old_text: str | None = doc.text
        if doc.root is None or not isinstance(doc.data, dict):
            first = doc.problems[0] if doc.problems else None
            why = f"{first.line}:{first.column}: {first.message}" if first else "not a mapping"
            raise ParamFileError(f"cannot edit: {why}", path=str(p))
    else:
        old_text = None
        doc = load_yaml(_new_name_file(p), str(p))
    bom = doc.bom
    schema = schema_of(doc)
    changes: list[tuple[str, Any, Any]] = []
    for item in assignments:
        key_text, value_text = split_assignment(item, "RobotRadius=260")
        addr = parse_address(key_text)
        ypath = resolve(doc.data, schema, addr)
        where = display_path(doc.data, ypath)
        sub = schema.subschema(ypath) if schema is not None else None
        value = parse_value(value_text, sub, where)
        try:
            old = get_path(doc.data, ypath)
        except SettingError:
            old = None
        new_text = _with_value(doc, ypath, value, value_text, schema)
        doc = load_yaml(new_text, str(p))
        if doc.root is None or not isinstance(doc.data, dict):
            raise SettingError(f"{where}: the edit would break the file; nothing written")  # pragma: no cover
        try:
            now = get_path(doc.data, ypath)
        except SettingError:
            now = object()
        if not json_equal(now, value) and not (isinstance(value, float) and math.isnan(value)):
            raise SettingError(f"{where}: the value would not read back as written; nothing written")
        changes.append((where, old, value))
    problems = check_doc(doc)
    if problems:
        listed = "\n".join(f"  {pr.line}:{pr.column}: {(pr.dotted + ': ') if pr.dotted else ''}{pr.message}"
                           for pr in problems[:10])
        raise SettingError(f"refused: {p} would not be valid; nothing written\n{listed}")
    return EditResult(str(p), old_text, doc.text, changes, bom=bom)


def _plan_set_rop(p: Path, text: str, assignments: list[str]) -> EditResult:
    """:func:`plan_set` for a vendor ``.rop`` file's ``text``: only the values' bytes change."""
    from p2cfg.flash.keys import lookup
    from p2cfg.flash.rop import apply, parse, parse_valid

    rop = parse_valid(text, str(p))
    values: dict[str, Any] = {}
    changes: list[tuple[str, Any, Any]] = []
    for item in assignments:
        key_text, value_text = split_assignment(item, "Ticks/mm=164")
        spec = lookup(key_text)
        # a string is taken as typed (' AB' is refused, as p2cfg name refuses it, not made 'AB')
        value, bad = spec.parse(value_text.strip() if spec.kind == "integer" else value_text)
        if bad is not None:
            raise SettingError(f"refused: {spec.key}: {bad}; nothing written")
        values[spec.key] = value
        changes.append((spec.key, rop.values.get(spec.key), value))
    new_text = apply(rop, values)
    errors = parse(new_text, str(p)).errors
    if errors:  # pragma: no cover - defensive: every value was checked above
        raise SettingError(f"refused: {p} would not be valid ({errors[0].message}); nothing written")
    return EditResult(str(p), rop.text, new_text, changes)


def set_values(path: str | Path, assignments: list[str], *, dry_run: bool = False,
               force: bool = False) -> EditResult:
    """Apply ``KEY=VALUE`` assignments to ``path`` (see :func:`plan_set`) and write the result.

    The edit is worked out under the file's write lock from the content read
    there, so concurrent runs each apply on top of the others' changes.
    ``force`` replaces a read-only file.
    """
    missing_dir = _missing_directory(path)
    if dry_run:
        return dataclasses.replace(plan_set(path, assignments), created_dir=missing_dir)
    from p2cfg.fileio import update_text
    from p2cfg.kinds import ROBOT_NAME

    if missing_dir is not None:
        plan_set(path, assignments)  # nothing is made for an edit that is refused
        Path(missing_dir).mkdir(parents=True, exist_ok=True)
    results: list[EditResult] = []

    def transform(current: str | None) -> str:
        results.append(plan_set_text(path, current, assignments))
        return results[-1].new_bytes.decode("utf-8", "surrogateescape")

    # an edit keeps the file's kind; a new file is a robot-name file
    update_text(path, transform, kind=ROBOT_NAME, edit=True, force=force)
    return dataclasses.replace(results[-1], created_dir=missing_dir)


def _missing_directory(path: str | Path) -> str | None:
    """The directory a new file at ``path`` needs and that is not there (``my-robots`` for
    ``my-robots/Rover.yaml``), else None."""
    parent = Path(path).parent
    if os.path.lexists(path) or parent.is_dir() or os.path.lexists(parent):
        return None
    return str(parent)
