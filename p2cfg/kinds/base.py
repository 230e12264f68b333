"""What a document kind is (:class:`Kind`) and the table of them (:class:`Registry`).

A kind's module builds one :class:`Kind`; :mod:`p2cfg.kinds` lists them, one line each.
Everything that depends on the kind of a file asks the registry: the write guard (what a
file at a target is, what a name says), ``validate`` (how a file is read and what it needs
beyond its schema, whose robot it names), every command that reads one.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from p2cfg.validation.runner import FileResult
    from p2cfg.yamlio import Problem, YamlDoc

#: what the write guard learns of a file's bytes: (kind, identity, why it does not read)
Recognised = tuple[str, dict[str, str], str]
#: the name a YAML name says when it says no kind: any YAML kind
ANY_YAML = "yaml"
YAML_SUFFIXES = (".yaml", ".yml")
#: the rest of a start tag after its name (``<svg``, ``<robot``), attribute by attribute: a
#: mark must follow the tag's ``>``, not a ``>`` in a quoted value or a ``/>`` (attackpolish #1)
START_TAG_REST = rb"""(?:\s+[^\s=/>"']+\s*=\s*(?:"[^"]*"|'[^']*'))*\s*>"""


@dataclass(frozen=True)
class Kind:
    """One document kind: how it is recognised, read, checked beyond its schema, written."""

    #: the ``kind:`` of a YAML document, or the name writers give ``p2cfg.fileio``'s ``kind=``
    name: str
    #: in words, for messages ("a FLASH image")
    what: str
    #: file names that say this kind (lower case, longest tried first)
    suffixes: tuple[str, ...] = ()
    #: a YAML document with ``kind: NAME`` (a ``*.yaml`` name may hold it)
    yaml: bool = True
    #: not a ``kind:`` document, but written under a ``*.yaml`` name (a Nav2 snippet)
    yaml_name: bool = False
    #: never replaced by a file of another kind, not even with ``--force``
    precious: bool = False
    #: a file of this kind (by its ``kind:`` or its name) that does not read is kept
    #: ("unreadable": it may hold what the new file would lose)
    strict: bool = False
    #: how to get one when an edit finds none (the write guard's hint)
    new_hint: str | None = None
    #: what the write guard calls a file under this kind's name that does not read
    noun: str = "the file"
    #: the content of a file whose name says this kind (a kind that is not YAML)
    recognise: Callable[[str, bytes], Recognised] | None = None
    #: content that says a kind whatever the name (a mark p2cfg writes first): the kind or None
    mark: Callable[[bytes], str | None] | None = None
    #: the robot a YAML document of this kind is for, as the write guard compares it
    identity: Callable[[dict[str, Any]], dict[str, str]] | None = None
    #: what the schema cannot say (validate and every command that reads one)
    check: Callable[[YamlDoc], list[Problem]] | None = None
    #: whose robot the file is, and where that is written: ``(name, (line, column))``
    robot_name: Callable[[YamlDoc, str], tuple[str | None, tuple[int, int]]] | None = None
    #: where :attr:`robot_name` is, for the problems that point at it
    name_path: tuple[str, ...] = ("name",)
    #: read and check a file of this kind that is not YAML (validate)
    check_path: Callable[[str], FileResult] | None = None
    #: a robot's FLASH image: a second one for a robot is a warning (a backup), not an error
    image: bool = False
    #: a robot parameter file (ARIA reads it): with one among the files, a FLASH image whose
    #: robot has no name file is worth a warning
    params: bool = False
    #: a FLASH image wants a name (override) file for its robot when parameter files are checked
    wants_name_file: bool = False

    @property
    def name_hint(self) -> str:
        """A name that says this kind (the write guard's hint)."""
        return f"*{self.suffixes[0]}" if self.suffixes else "another name"


class Registry:
    """The document kinds, by name and by the file names that say them."""

    def __init__(self, kinds: Sequence[Kind]) -> None:
        self.kinds = tuple(kinds)
        self.by_name = {k.name: k for k in self.kinds}
        if len(self.by_name) != len(self.kinds):
            raise ValueError("two document kinds with one name")
        named = [(s, k.name) for k in self.kinds for s in k.suffixes]
        named += [(s, ANY_YAML) for s in YAML_SUFFIXES]
        self._suffixes = sorted(named, key=lambda pair: -len(pair[0]))

    def get(self, name: object) -> Kind | None:
        return self.by_name.get(name) if isinstance(name, str) else None

    def names(self) -> list[str]:
        return [k.name for k in self.kinds]

    def walk_suffixes(self) -> tuple[str, ...]:
        """What ``validate DIR`` checks: YAML files and the kinds with a reader of their own."""
        return (*YAML_SUFFIXES, *(s for k in self.kinds if k.check_path for s in k.suffixes))

    def reader_for(self, path: str) -> Kind | None:
        """The kind that reads ``path`` itself (not YAML), by its name."""
        kind = self.get(self.name_kind(path))
        return kind if kind is not None and kind.check_path is not None else None

    def name_kind(self, path: str | os.PathLike[str]) -> str | None:
        """The kind a file name says: a kind, ``"yaml"`` (any YAML kind) or ``None`` (any)."""
        low = Path(path).name.lower()
        return next((kind for suffix, kind in self._suffixes if low.endswith(suffix)), None)

    def kind_of(self, path: str | os.PathLike[str], raw: bytes) -> Recognised:
        """What ``raw`` (the bytes at ``path``) is: (kind, identity, why it is unreadable).

        The kind is a kind's name, another YAML ``kind:``, ``"empty"``, ``"unreadable"``
        (the name or content says a kind, but it does not read) or ``"other"`` (not a
        file p2cfg writes).
        """
        if not raw.strip():
            return "empty", {}, ""
        said = self.name_kind(path)
        kind = self.get(said)
        if kind is None or kind.recognise is None:
            marked = self.marked(raw)
            return (marked, {}, "") if marked else self.yaml_kind(path, raw, said)
        found = kind.recognise(str(path), raw)
        if found[0] == "unreadable":  # a YAML file that says its kind, under (say) a .rop name
            there = self.yaml_kind(path, raw, None)[0]
            if there not in ("other", "unreadable"):
                return there, {}, ""
        return found

    def marked(self, raw: bytes) -> str | None:
        """The kind whose mark ``raw`` begins with (:attr:`Kind.mark`), if any."""
        marks = {k.mark for k in self.kinds if k.mark is not None}
        return next((found for mark in marks if (found := mark(raw))), None)

    def yaml_kind(self, path: str | os.PathLike[str], raw: bytes, said: str | None) -> Recognised:
        """What ``raw`` is as a YAML document (``said``: the kind its name says)."""
        from p2cfg.yamlio import load_yaml

        doc = load_yaml(raw, str(path))
        errors = [p for p in doc.problems if p.severity == "error"]
        data = doc.data
        name = data.get("kind") if isinstance(data, dict) else None
        kind, named = self.get(name), self.get(said)
        if (kind is not None and kind.strict and errors) or (
                name is None and named is not None and named.strict):
            return "unreadable", {}, errors[0].message if errors else f"no 'kind: {said}'"
        if not isinstance(name, str):
            return "other", {}, ""
        if kind is None or kind.identity is None:
            return name, {}, ""
        assert isinstance(data, dict)
        return name, kind.identity(data), ""


def first_name(doc: YamlDoc, paths: Iterable[tuple[str, ...]]) -> tuple[str | None, tuple[int, int]]:
    """The first of ``paths`` in ``doc`` that holds a string, and where."""
    for path in paths:
        node: Any = doc.data
        for key in path:
            node = node.get(key) if isinstance(node, dict) else None
        if isinstance(node, str):
            return node, doc.position(path)
    return None, (1, 1)
