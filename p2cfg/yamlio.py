"""The one YAML reader of p2cfg, plus in-place text edits and atomic writes.

Every part of p2cfg that reads a parameter file (validation, editing, lookup)
reads it through :func:`load_yaml`, so a value never validates differently
from how it edits.

* Parsing uses PyYAML's *composer* (the LibYAML one when it is available) to
  get the node tree with line/column marks; the plain data is then built here,
  not by PyYAML's constructor.
* Scalars are typed by YAML 1.2 core rules: ``true``/``false``, ``null``/``~``,
  decimal/hex ints, floats, ``.inf``/``.nan``.  Quoted and block scalars are
  strings.  Plain scalars that YAML 1.1 readers (PyYAML, LibYAML, old tools)
  read differently -- ``yes``/``no``/``on``/``off``/``y``/``n``, ``017``,
  ``0o17``, ``0b101``, ``1_000``, ``1:30``, ``1e3`` ... -- are *problems*
  ("ambiguous scalar ... quote it") and are kept as strings.  Timestamps stay
  strings.
* Mapping keys are strings (their text).  Duplicate keys, aliases/anchors,
  explicit tags, multiple documents, non-mapping documents, empty files,
  binary or non-UTF-8 bytes, control characters, tabs outside quoted or block
  scalars and comments (only LibYAML accepts them), the line separators
  U+0085, U+2028 and U+2029 (line breaks to YAML 1.1 readers only) and files
  over :data:`MAX_BYTES` are problems, never exceptions or tracebacks.
* A leading byte order mark is dropped from the text and noted
  (:attr:`YamlDoc.bom`); :attr:`YamlDoc.newline` is the file's line break
  (CR LF, LF or CR), so that edits keep both.

Invalid files are results: :class:`YamlDoc.problems`.  Only I/O failures
raise (:class:`p2cfg.errors.ParamFileError`).
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass, field
from typing import Any

import yaml

from p2cfg.errors import ParamFileError

MAX_BYTES = 4 * 1024 * 1024
#: a bound on nodes per document (a 4 MiB file cannot need more)
MAX_NODES = 1_000_000
#: collections nested deeper than this are refused before they are composed: LibYAML's
#: composer recurses in C and crashes the process (a segmentation fault) some tens of
#: thousands of levels deep; the builder refused anything past about 490 levels already
MAX_NESTING = 500

PathElem = str | int
YPath = tuple[PathElem, ...]

_BaseLoader: Any = getattr(yaml, "CSafeLoader", None) or yaml.SafeLoader
HAVE_LIBYAML = _BaseLoader is not yaml.SafeLoader

_PLAIN = "!p"  # a plain scalar with no tag (typed here)
_QUOTED = "!s"  # a quoted or block scalar with no tag (a string)
_STR_TAG = "tag:yaml.org,2002:str"
_MAP_TAG = "tag:yaml.org,2002:map"
_SEQ_TAG = "tag:yaml.org,2002:seq"


class _Loader(_BaseLoader):  # type: ignore[misc,valid-type]
    """The safe loader with the implicit resolver replaced by two markers.

    The resolver is the only Python code the C composer runs per scalar; this
    one is trivial, and lets :func:`_build` tell plain scalars from quoted
    ones and from explicitly tagged ones.
    """

    def resolve(self, kind: Any, value: Any, implicit: Any) -> str:
        if kind is yaml.ScalarNode:
            return _PLAIN if implicit[0] else _QUOTED
        if kind is yaml.SequenceNode:
            return _SEQ_TAG
        return _MAP_TAG


@dataclass(frozen=True)
class Problem:
    """One thing wrong with a file, at a 1-based line and column."""

    line: int
    column: int
    path: YPath
    code: str
    message: str
    severity: str = "error"
    #: the key path as the user addresses it (list entries by their ``index``), when it
    #: differs from :attr:`path` (list positions); see :func:`label_problems`
    shown: str | None = field(default=None, compare=False)

    @property
    def dotted(self) -> str:
        return self.shown if self.shown is not None else dotted_path(self.path)


def dotted_path(path: YPath) -> str:
    """``('General settings', 'RobotRadius')`` -> ``General settings.RobotRadius``;
    ``('Sonar parameters', 'SonarUnit', 3, 'x')`` -> ``Sonar parameters.SonarUnit[3].x``."""
    out = ""
    for elem in path:
        if isinstance(elem, int):
            out += f"[{elem}]"
        else:
            out += ("." if out else "") + str(elem)
    return out


def entry_path(data: Any, path: YPath) -> str:
    """``path`` dotted, list positions written as the entry's ``index`` when it has one:
    ``('Sonar parameters', 'SonarUnit', 0, 'x')`` -> ``Sonar parameters.SonarUnit[3].x``
    when the first entry is ``{index: 3, ...}``, as ``p2cfg params get/set`` address it."""
    out: list[PathElem] = []
    node = data
    for elem in path:
        if isinstance(elem, int) and isinstance(node, list):
            entry = node[elem] if 0 <= elem < len(node) else None
            index = entry.get("index") if isinstance(entry, dict) else None
            out.append(index if isinstance(index, int) and not isinstance(index, bool) else elem)
            node = entry
        else:
            out.append(elem)
            node = node.get(elem) if isinstance(node, dict) and isinstance(elem, str) else None
    return dotted_path(tuple(out))


def label_problems(data: Any, problems: list[Problem]) -> list[Problem]:
    """``problems`` with :attr:`Problem.shown` set where a path goes through a list."""
    import dataclasses

    out = []
    for p in problems:
        if p.shown is None and any(isinstance(e, int) for e in p.path):
            p = dataclasses.replace(p, shown=entry_path(data, p.path))
        out.append(p)
    return out


# -- scalar typing -------------------------------------------------------------

_INT12 = re.compile(r"[-+]?[0-9]+\Z")
_LEADING_ZERO = re.compile(r"[-+]?0[0-9]+\Z")
_HEX = re.compile(r"0x[0-9a-fA-F]+\Z")
_FLOAT12 = re.compile(r"[-+]?(?:\.[0-9]+|[0-9]+(?:\.[0-9]*)?)(?:[eE][-+]?[0-9]+)?\Z")
# PyYAML's (YAML 1.1) float pattern, without the sexagesimal form
_FLOAT11 = re.compile(
    r"(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+][0-9]+)?|\.[0-9][0-9_]*(?:[eE][-+][0-9]+)?)\Z"
)
_INF = re.compile(r"[-+]?\.(?:inf|Inf|INF)\Z")
_NAN = re.compile(r"\.(?:nan|NaN|NAN)\Z")
# forms YAML 1.1 reads as numbers and YAML 1.2 core as strings (or the other way)
_AMBIG_NUM = re.compile(
    r"""(?:[-+]?0b[0-1_]+            # 1.1 binary
        |[-+]?0o[0-7]+               # 1.2 octal, a string in 1.1
        |[-+]?0x[0-9a-fA-F_]*_[0-9a-fA-F_]*   # hex with underscores
        |[-+]?[0-9][0-9_]*_[0-9_]*(?:\.[0-9_]*)?(?:[eE][-+]?[0-9]+)?   # 1_000
        |[-+]?[0-9][0-9_]*(?::[0-5]?[0-9])+(?:\.[0-9_]*)?   # sexagesimal 1:30
        )\Z""",
    re.X,
)
_BOOL11 = frozenset("y Y yes Yes YES n N no No NO on On ON off Off OFF".split())
_TRUE11 = frozenset("y Y yes Yes YES on On ON".split())
_NULLS = frozenset(["", "~", "null", "Null", "NULL"])
_TRUE = frozenset(["true", "True", "TRUE"])
_FALSE = frozenset(["false", "False", "FALSE"])

_AMBIGUOUS = object()  # marker: keep the string, report a problem
_scalar_cache: dict[str, Any] = {}


def _type_plain(text: str) -> Any:
    """The value of a plain scalar under YAML 1.2 core rules, or ``_AMBIGUOUS``."""
    if text in _NULLS:
        return None
    if text in _TRUE:
        return True
    if text in _FALSE:
        return False
    if text in _BOOL11 or text in ("=", "<<"):
        return _AMBIGUOUS
    first = text[0]
    if first in "0123456789+-.":
        if _INT12.match(text):
            if _LEADING_ZERO.match(text):
                return _AMBIGUOUS
            return int(text)
        if _HEX.match(text):
            return int(text, 16)
        if _FLOAT12.match(text):
            if not _FLOAT11.match(text):
                return _AMBIGUOUS  # 1e3, 1.5e3, -.5: strings to a YAML 1.1 reader
            return float(text)
        if _INF.match(text):
            return float("-inf") if first == "-" else float("inf")
        if _NAN.match(text):
            return float("nan")
        if _AMBIG_NUM.match(text):
            return _AMBIGUOUS
    return text


def type_plain_scalar(text: str) -> tuple[Any, bool]:
    """``(value, ambiguous)`` for the text of a plain scalar (ambiguous -> the string)."""
    try:
        value = _scalar_cache[text]
    except KeyError:
        value = _type_plain(text)
        if len(_scalar_cache) < 100_000:
            _scalar_cache[text] = value
    if value is _AMBIGUOUS:
        return text, True
    return value, False


# -- the document ----------------------------------------------------------------


@dataclass
class YamlDoc:
    """A parsed YAML file: its data, its problems, its text and its node tree."""

    source: str
    text: str
    data: Any = None
    problems: list[Problem] = field(default_factory=list)
    root: Any = None  # the yaml node tree (None when the text did not parse)
    #: the file started with a UTF-8 byte order mark (not part of :attr:`text`; writers keep it)
    bom: bool = False
    _line_starts: list[int] | None = field(default=None, repr=False)
    _indexes: dict[int, tuple[Any, dict[str, tuple[Any, Any]]]] = field(default_factory=dict, repr=False)

    @property
    def newline(self) -> str:
        """The line break the file uses (its first one; ``\n`` when it has none), for inserted lines."""
        m = _NEWLINE.search(self.text)
        return m.group() if m else "\n"

    @property
    def ok(self) -> bool:
        return not any(p.severity == "error" for p in self.problems)

    @property
    def kind(self) -> str | None:
        if isinstance(self.data, dict):
            kind = self.data.get("kind")
            if isinstance(kind, str):
                return kind
        return None

    # -- nodes and positions --

    def node(self, path: YPath, *, key: bool = False) -> Any:
        """The value node at ``path`` (or its key node with ``key=True``); None if absent."""
        node = self.root
        key_node = None
        for elem in path:
            if node is None:
                return None
            if isinstance(node, yaml.MappingNode) and isinstance(elem, str):
                found = self._index(node).get(elem)
                if found is None:
                    return None
                key_node, node = found
            elif isinstance(node, yaml.SequenceNode) and isinstance(elem, int):
                if not 0 <= elem < len(node.value):
                    return None
                key_node, node = None, node.value[elem]
            else:
                return None
        return key_node if key else node

    def _index(self, node: Any) -> dict[str, tuple[Any, Any]]:
        """``key -> (key node, value node)`` of a mapping node, first occurrence of each key
        (as the data has it); built once per node, so that looking up many paths in a large
        mapping stays linear."""
        index = self._indexes.get(id(node))
        if index is None or index[0] is not node:
            table: dict[str, tuple[Any, Any]] = {}
            for k, v in node.value:
                if isinstance(k, yaml.ScalarNode) and k.value not in table:
                    table[k.value] = (k, v)
            index = (node, table)
            self._indexes[id(node)] = index
        return index[1]

    def position(self, path: YPath, *, key: bool = False) -> tuple[int, int]:
        """1-based (line, column) of the value (or key) at ``path``.

        Falls back to the nearest existing ancestor, then to 1:1.  A list entry
        has no key: its own position is used.
        """
        path = tuple(path)
        if key and path and isinstance(path[-1], int):
            key = False
        while True:
            node = self.node(path, key=key)
            if node is not None:
                mark = node.start_mark
                return mark.line + 1, mark.column + 1
            if not path:
                return 1, 1
            path = path[:-1]
            key = False

    def line_starts(self) -> list[int]:
        if self._line_starts is None:
            starts = [0]
            for m in _BREAK.finditer(self.text):
                starts.append(m.end())
            self._line_starts = starts
        return self._line_starts

    def offset(self, mark: Any) -> int:
        """The index in :attr:`text` of a node mark (from its line and column)."""
        return self.line_starts()[mark.line] + mark.column

    def span(self, node: Any) -> tuple[int, int]:
        return self.offset(node.start_mark), self.offset(node.end_mark)


_BREAK = re.compile("\r\n|[\r\n\x85\u2028\u2029]")
_NEWLINE = re.compile("\r\n|[\r\n]")


class _Builder:
    def __init__(self, doc: YamlDoc, check_aliases: bool) -> None:
        self.doc = doc
        self.problems = doc.problems
        self.seen: set[int] | None = set() if check_aliases else None
        self.count = 0
        self.alias_reported = False

    def problem(self, node: Any, path: YPath, code: str, message: str) -> None:
        mark = node.start_mark
        self.problems.append(Problem(mark.line + 1, mark.column + 1, path, code, message))

    def build(self, node: Any, path: YPath) -> Any:
        self.count += 1
        if self.count > MAX_NODES:
            raise _TooBig
        if self.seen is not None:
            ident = id(node)
            if ident in self.seen:
                # the node is shared, so its own mark is the anchor's; point at the user instead
                line, col = self.doc.position(path, key=True) if path and isinstance(path[-1], str) \
                    else self.doc.position(path[:-1])
                self.problems.append(Problem(
                    line, col, path, "alias",
                    "anchors and aliases (&name / *name) are not allowed in parameter files; "
                    "write the values out",
                ))
                raise _Refused
            self.seen.add(ident)
        tag = node.tag
        if tag is _PLAIN or tag == _PLAIN:
            value, ambiguous = type_plain_scalar(node.value)
            if ambiguous:
                self.problem(node, path, "ambiguous-scalar", ambiguity_message(node.value))
            return value
        if tag is _QUOTED or tag == _QUOTED:
            return node.value
        if tag == _MAP_TAG:
            return self.build_mapping(node, path)
        if tag == _SEQ_TAG:
            return [self.build(item, path + (i,)) for i, item in enumerate(node.value)]
        if tag == _STR_TAG and isinstance(node, yaml.ScalarNode):
            return node.value
        self.problem(node, path, "tag", f"explicit tag {tag!r} is not supported; remove it")
        if isinstance(node, yaml.ScalarNode):
            return node.value
        if isinstance(node, yaml.MappingNode):
            return self.build_mapping(node, path)
        return [self.build(item, path + (i,)) for i, item in enumerate(node.value)]

    def build_mapping(self, node: Any, path: YPath) -> dict[str, Any]:
        out: dict[str, Any] = {}
        lines: dict[str, int] | None = None
        for knode, vnode in node.value:
            if not isinstance(knode, yaml.ScalarNode):
                self.problem(knode, path, "key-type", "a mapping key must be a plain name, not a list or mapping")
                continue
            key = knode.value
            if self.seen is not None:
                self.seen.add(id(knode))
            if knode.tag == _PLAIN and key in _BOOL11:
                # a YAML 1.1 reader (PyYAML's default loaders, many ROS tools) takes a plain
                # y/n/yes/on... key as a boolean, so the file would mean something else there
                self.problem(knode, path + (key,), "ambiguous-key",
                             f'key {key} is the boolean {key in _TRUE11} to YAML 1.1 readers; '
                             f'quote it ("{key}")')
            if key in out:
                if lines is None:
                    lines = {}
                    for k2, _ in node.value:
                        if isinstance(k2, yaml.ScalarNode) and k2.value not in lines:
                            lines[k2.value] = k2.start_mark.line + 1
                self.problem(
                    knode, path + (key,), "duplicate-key",
                    f"duplicate key {key!r} (line {knode.start_mark.line + 1}; first at line {lines[key]})",
                )
                continue
            out[key] = self.build(vnode, path + (key,))
        return out


class _TooBig(Exception):
    pass


class _Refused(Exception):
    pass


def ambiguity_message(text: str) -> str:
    """Why an unquoted scalar is ambiguous, and what to write instead."""
    if text in _BOOL11:
        fix = f'write true or false, or quote it ("{text}") if it is text'
    elif _LEADING_ZERO.match(text):
        sign = text[0] if text[0] in "+-" else ""
        fix = f'write {sign}{text.lstrip("+-").lstrip("0") or "0"} without leading zeros, or quote it ("{text}") if it is text'
    else:
        fix = f'quote it ("{text}") if it is text, or write the number in plain decimal'
    return f"ambiguous scalar {text!r}: YAML readers disagree on its type; {fix}"


def _line_col(text: str, pos: int) -> tuple[int, int]:
    """1-based line and column of ``text[pos]`` (lines end at CR LF, LF or CR, as in editors)."""
    breaks = _NEWLINE.findall(text, 0, pos)
    last = max(text.rfind("\n", 0, pos), text.rfind("\r", 0, pos))
    return len(breaks) + 1, pos - last


def _too_large(doc: YamlDoc) -> None:
    doc.problems.append(Problem(1, 1, (), "too-large", f"file is larger than {MAX_BYTES // (1024 * 1024)} MiB"))


def _binary(doc: YamlDoc, text: str, pos: int) -> None:
    """Note the NUL byte at ``text[pos]``: a binary file, not YAML text."""
    line, col = _line_col(text, pos)
    doc.problems.append(Problem(line, col, (), "binary", "binary file (NUL byte); not a YAML text file"))


def _decode(raw: bytes, doc: YamlDoc) -> str | None:
    if len(raw) > MAX_BYTES:
        _too_large(doc)
        return None
    if raw.startswith(b"\xef\xbb\xbf"):
        raw = raw[3:]
        doc.bom = True
    nul = raw.find(b"\0")
    if nul >= 0:
        before = raw[:nul].decode("utf-8", "replace")
        _binary(doc, before, len(before))
        return None
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        pos = exc.start
        before = raw[:pos].decode("utf-8", "replace")
        line, col = _line_col(before, len(before))
        doc.problems.append(
            Problem(line, col, (), "encoding", f"not UTF-8 text (byte 0x{raw[pos]:02x}); save the file as UTF-8")
        )
        return None


_BAD_CHARS = re.compile("[\x00-\x08\x0b\x0c\x0e-\x1f\x7f-\x84\x86-\x9f\ud800-\udfff\ufffe\uffff]")
# line breaks to YAML 1.1 (PyYAML, LibYAML) but ordinary characters to YAML 1.2 readers and editors
_ODD_BREAKS = re.compile("[\x85\u2028\u2029]")
_ODD_BREAK_NAMES = {"\x85": "NEXT LINE", "\u2028": "LINE SEPARATOR", "\u2029": "PARAGRAPH SEPARATOR"}
TAB_MESSAGE = ("tab character outside quotes: YAML readers disagree on it (PyYAML without LibYAML and "
               "YAML 1.2 readers reject the file, LibYAML accepts it); use spaces")


def _tab_problem(text: str) -> Problem | None:
    """The first tab that only LibYAML accepts (outside quoted and block scalars and comments).

    PyYAML's pure-Python reader and ruamel.yaml allow tabs only inside quoted or
    block scalars and comments; LibYAML also takes them as spaces between and
    inside plain tokens.  So a file's validity would depend on which reader is
    installed: such a tab is a problem whichever is.
    """
    import bisect

    try:
        tokens = list(yaml.scan(text, Loader=_BaseLoader))
    except yaml.YAMLError:  # pragma: no cover - compose succeeded on the same text
        return None
    starts_of_lines = [0] + [m.end() for m in _BREAK.finditer(text)]

    def off(mark: Any) -> int:
        return starts_of_lines[mark.line] + mark.column

    spans = sorted(
        (off(t.start_mark), off(t.end_mark), t.style in ("'", '"', "|", ">"))
        for t in tokens if isinstance(t, yaml.ScalarToken)
    )
    starts = [sp[0] for sp in spans]

    def scalar_at(pos: int) -> tuple[int, int, bool] | None:
        i = bisect.bisect_right(starts, pos) - 1
        if i >= 0 and spans[i][0] <= pos < spans[i][1]:
            return spans[i]
        return None

    pos = text.find("\t")
    while pos >= 0:
        sp = scalar_at(pos)
        if sp is not None:
            bad = not sp[2]
        else:
            line_start = max(text.rfind("\n", 0, pos), text.rfind("\r", 0, pos)) + 1
            bad = True
            j = text.find("#", line_start, pos)
            while j >= 0:
                if (j == line_start or text[j - 1] in " \t") and scalar_at(j) is None:
                    bad = False  # in a comment
                    break
                j = text.find("#", j + 1, pos)
        if bad:
            line, col = _line_col(text, pos)
            return Problem(line, col, (), "tab", TAB_MESSAGE)
        pos = text.find("\t", pos + 1)
    return None


def _start_doc(content: str | bytes, source: str) -> tuple[YamlDoc, str | None]:
    """The document and its text (size limit, byte order mark, NUL, UTF-8 checked); the
    text is None when the content is refused (the problem is in the document)."""
    if isinstance(content, bytes):
        doc = YamlDoc(source=source, text="")
        text = _decode(content, doc)
        if text is not None:
            doc.text = text
        return doc, text
    doc = YamlDoc(source=source, text=content)
    if len(content) > MAX_BYTES or (
        len(content) * 4 > MAX_BYTES and len(content.encode("utf-8", "surrogatepass")) > MAX_BYTES
    ):
        _too_large(doc)
        return doc, None
    if content.startswith("\ufeff"):
        doc.text = content = content[1:]
        doc.bom = True
    if "\0" in content:
        _binary(doc, content, content.index("\0"))
        return doc, None
    return doc, content


def _character_problem(text: str) -> Problem | None:
    """The first character YAML does not allow, or that readers disagree is a line break."""
    bad = _BAD_CHARS.search(text)
    if bad:
        line, col = _line_col(text, bad.start())
        return Problem(line, col, (), "control-char",
                       f"control character U+{ord(bad.group()):04X} is not allowed in YAML text")
    odd = _ODD_BREAKS.search(text)
    if odd:
        line, col = _line_col(text, odd.start())
        ch = odd.group()
        return Problem(line, col, (), "line-separator",
                       f"character U+{ord(ch):04X} ({_ODD_BREAK_NAMES[ch]}): YAML 1.1 readers (PyYAML, LibYAML) "
                       "take it for a line break, YAML 1.2 readers and editors do not, so they read different "
                       "settings (a comment can hide a key); replace it with a newline or remove it")
    return None


def _syntax_problem(doc: YamlDoc, exc: yaml.MarkedYAMLError) -> Problem:
    """What a parse error means: a tab where YAML takes none, or a syntax error."""
    text = doc.text
    mark = exc.problem_mark or exc.context_mark
    line, col = (mark.line + 1, mark.column + 1) if mark is not None else (1, 1)
    starts = doc.line_starts()
    if (mark is not None and mark.line < len(starts)
            and text[starts[mark.line] + mark.column : starts[mark.line] + mark.column + 1] == "\t"):
        return Problem(line, col, (), "tab", TAB_MESSAGE)
    parts = [p for p in (exc.context, exc.problem) if p]
    message = "YAML syntax error: " + (", ".join(parts) if parts else "cannot parse")
    return Problem(line, col, (), "syntax", message)


def _could_nest_deeply(text: str) -> bool:
    """Cheap and sure: False only if no collection in ``text`` can be nested past MAX_NESTING.

    A level of nesting needs a flow bracket, a ``-`` or ``?`` indicator, or one
    more column of indentation, so their count plus the deepest indentation
    bounds the depth (indentation is spaces; a line starts after LF or CR).
    """
    left = MAX_NESTING - sum(text.count(c) for c in "[{-?")
    if left < 0:
        return True
    indent = " " * (left + 1)
    return text.startswith(indent) or "\n" + indent in text or "\r" + indent in text


def _too_deep(text: str) -> bool:
    """Whether collections nest past MAX_NESTING, from LibYAML's event stream (no recursion)."""
    depth = 0
    try:
        for event in yaml.parse(text, Loader=_BaseLoader):
            if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                depth += 1
                if depth > MAX_NESTING:
                    return True
            elif isinstance(event, (yaml.MappingEndEvent, yaml.SequenceEndEvent)):
                depth -= 1
    except yaml.YAMLError as exc:
        # LibYAML from PyYAML 6.0.5 refuses a flow level past 1000 itself (scanning ahead of
        # the events, so possibly before MAX_NESTING is seen): the same verdict
        if "maximum nesting depth" in str(exc):
            return True
        return False  # the composer reports the syntax error, at the same place
    return False


def _compose(doc: YamlDoc, text: str) -> Any:
    """The node tree of ``text``; None, with the problem noted, when it does not parse, is
    empty or nests too deeply to compose safely."""
    if _could_nest_deeply(text) and _too_deep(text):
        doc.problems.append(Problem(1, 1, (), "too-large", "document is too large or too deeply nested"))
        return None
    try:
        root = yaml.compose(text, Loader=_Loader)
    except yaml.MarkedYAMLError as exc:
        doc.problems.append(_syntax_problem(doc, exc))
        return None
    except yaml.YAMLError as exc:  # pragma: no cover - defensive
        doc.problems.append(Problem(1, 1, (), "syntax", f"YAML syntax error: {exc}"))
        return None
    if root is None:
        what = "empty file" if not text.strip() else "no YAML content (only comments or blank lines)"
        doc.problems.append(Problem(1, 1, (), "empty", f"{what}: expected a mapping with a 'kind' key"))
    return root


def _build_data(doc: YamlDoc, root: Any, text: str) -> bool:
    """Build :attr:`YamlDoc.data` from the node tree; False when it is refused or too large."""
    builder = _Builder(doc, check_aliases=("&" in text or "*" in text))
    try:
        doc.data = builder.build(root, ())
    except _Refused:
        doc.data = None
        return False
    except (_TooBig, RecursionError):
        doc.data = None
        doc.problems.append(Problem(1, 1, (), "too-large", "document is too large or too deeply nested"))
        return False
    return True


def _not_mapping(data: Any, root: Any) -> Problem:
    """The document is a list or a single value where a mapping of sections is wanted."""
    kind = "a list" if isinstance(data, list) else f"a single value ({type(data).__name__})"
    mark = root.start_mark
    return Problem(mark.line + 1, mark.column + 1, (), "not-mapping",
                   f"the document is {kind}, not a mapping of sections")


def load_yaml(content: str | bytes, source: str = "<string>", *, require_mapping: bool = True) -> YamlDoc:
    """Parse YAML text into a :class:`YamlDoc`; never raises for bad content.

    Text and bytes are read alike: the size limit is on the UTF-8 bytes, and a
    leading byte order mark is dropped from :attr:`YamlDoc.text` and noted in
    :attr:`YamlDoc.bom`.
    """
    doc, text = _start_doc(content, source)
    if text is None:
        return doc
    problem = _character_problem(text)
    if problem is not None:
        doc.problems.append(problem)
        return doc
    root = doc.root = _compose(doc, text)
    if root is None:
        return doc
    if "\t" in text and HAVE_LIBYAML:
        tab = _tab_problem(text)
        if tab is not None:
            doc.problems.append(tab)
    if not _build_data(doc, root, text):
        return doc
    if doc.problems and doc.data is not None:
        doc.problems[:] = label_problems(doc.data, doc.problems)
    if require_mapping and not isinstance(doc.data, dict):
        doc.problems.append(_not_mapping(doc.data, root))
    return doc


def read_yaml(path: str | os.PathLike[str], *, source: str | None = None) -> YamlDoc:
    """Read and parse a file; OS errors raise :class:`ParamFileError`."""
    name = source if source is not None else str(path)
    try:
        with open(path, "rb") as fh:
            raw = fh.read(MAX_BYTES + 1)
    except OSError as exc:
        raise ParamFileError(f"cannot read: {exc.strerror or exc}", path=name) from exc
    return load_yaml(raw, name)
