"""The validation engine: one document against its schema, directory walks, batches.

It knows schemas, not document kinds: which kind reads a file, what a kind needs beyond
its schema and the rules across files are the kinds' (:mod:`p2cfg.kinds.check`, which
``validate`` and every command call).  Files are streamed: each is read, checked and
dropped; only problems are kept.  Large batches use every core (``fork`` start method)
with results in input order, so the output does not depend on the number of processes.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from p2cfg.errors import SchemaError
from p2cfg.validation.schema import Schema, known_kinds, schema_for_kind
from p2cfg.yamlio import Problem, YamlDoc, label_problems

#: below this many files, one process is faster than a pool
PARALLEL_THRESHOLD = 64


@dataclass
class FileResult:
    path: str
    problems: list[Problem] = field(default_factory=list)
    kind: str | None = None
    robot_name: str | None = None
    name_pos: tuple[int, int] = (1, 1)


#: how a batch checks one file: ``check(path, schema, schema_dir)``
Check = Callable[[str, "Schema | None", "Path | None"], FileResult]


@dataclass
class Report:
    files_checked: int = 0
    results: list[FileResult] = field(default_factory=list)  # only files with problems

    @property
    def problem_count(self) -> int:
        return sum(len(r.problems) for r in self.results)

    @property
    def warning_count(self) -> int:
        return sum(1 for r in self.results for p in r.problems if p.severity == "warning")

    @property
    def ok(self) -> bool:
        """Valid: no problem of severity "error" (warnings do not fail a run)."""
        return self.problem_count == self.warning_count


_VALUE_PROBLEMS = frozenset(["ambiguous-scalar", "tag"])


def judge_doc(doc: YamlDoc, schema: Schema | None = None, schema_dir: Path | None = None, *,
              beyond: Sequence[Problem] = ()) -> list[Problem]:
    """Every problem of one parsed document: YAML-level ones, then ``beyond`` (what its kind
    needs beyond the schema: the caller's, :func:`p2cfg.kinds.check_doc`), then schema ones;
    without ``schema``, the one its ``kind:`` names."""
    problems = list(doc.problems)
    if not isinstance(doc.data, dict):
        return problems
    problems += beyond
    if schema is None:
        kind = doc.data.get("kind")
        if kind is None:
            kinds = ", ".join(known_kinds(schema_dir))
            problems.insert(0, Problem(1, 1, (), "no-kind", "missing 'kind' key"
                                       + (f" (one of: {kinds})" if kinds else "")))
            return problems
        line, col = doc.position(("kind",))
        if not isinstance(kind, str):
            problems.append(Problem(line, col, ("kind",), "bad-kind", "'kind' must be a name such as robot-type"))
            return problems
        try:
            schema = schema_for_kind(kind, schema_dir)
        except SchemaError:
            import difflib

            from p2cfg.text import safe

            kinds_list = known_kinds(schema_dir)
            close = difflib.get_close_matches(kind, kinds_list, n=1)
            hint = f" — did you mean {close[0]}?" if close else (
                f" (known kinds: {', '.join(kinds_list)})" if kinds_list else "")
            problems.append(Problem(line, col, ("kind",), "bad-kind", f"unknown kind {safe(kind)!r}{hint}"))
            return problems
    try:
        problems += _schema_check(doc, schema, problems)
    except RecursionError:  # a schema that recurses (``$ref``) into data nested hundreds deep
        problems.append(Problem(1, 1, (), "too-large",
                                "document is nested too deeply to check against its schema"))
    problems.sort(key=lambda p: (p.line, p.column))
    return problems


def _schema_check(doc: YamlDoc, schema: Schema, problems: list[Problem]) -> list[Problem]:
    """The schema's problems with ``doc`` (``problems``: what the YAML level already said)."""
    from p2cfg.validation.messages import schema_problems

    repeated = unique_by_problems(doc, schema)
    if schema.is_valid(doc.data):
        return repeated
    # a value the YAML level already reported as unreadable (kept as its text) is not
    # reported again by the schema; other YAML problems (a duplicate key, ...) leave the
    # value that is there to be checked; a list with a repeated index is not reported
    # again as having two equal entries
    flagged = {p.path for p in problems if p.code in _VALUE_PROBLEMS}
    same_entries = {p.path[:2] for p in repeated}
    found = schema_problems(doc, schema)
    if not found:
        # the fast checker said invalid and jsonschema found nothing: never let that pass
        found = [Problem(1, 1, (), "schema", "the schema rejects this file, but jsonschema names no "
                         "error (the fast checker and jsonschema disagree; please report this)")]
    return repeated + [p for p in label_problems(doc.data, found) if p.path not in flagged
                       and not (p.code == "schema-uniqueItems" and p.path in same_entries)]


def unique_by_problems(doc: YamlDoc, schema: Schema) -> list[Problem]:
    """Lists whose schema says ``x-unique-by: FIELD`` (SonarUnit, IRUnit: ``index``) with
    one value of FIELD twice.  ARIA keeps one unit per number, so the later entry would
    silently overwrite the earlier one."""
    out: list[Problem] = []
    data = doc.data if isinstance(doc.data, dict) else {}
    for section, body in data.items():
        if not isinstance(body, dict):
            continue
        for key, value in body.items():
            if not isinstance(value, list) or not value:
                continue
            sub = schema.subschema((section, key))
            name = sub.get("x-unique-by") if isinstance(sub, dict) else None
            if isinstance(name, str):
                out.extend(_repeated(doc, (section, key), value, name))
    return label_problems(doc.data, out) if out else out


def _repeated(doc: YamlDoc, where: tuple[str, str], items: list[object], name: str) -> list[Problem]:
    from p2cfg.text import safe

    first: dict[tuple[str, object], int] = {}
    out = []
    for i, item in enumerate(items):
        if not isinstance(item, dict) or name not in item:
            continue
        value = item[name]
        if isinstance(value, (dict, list)):
            continue  # the schema reports the type
        seen = first.setdefault((type(value).__name__, value), i)
        if seen == i:
            continue
        line, col = doc.position((*where, i, name))
        at, _ = doc.position((*where, seen, name))
        out.append(Problem(line, col, (*where, i, name), "duplicate-index",
                           f"{name} {safe(str(value))} is given twice in {safe(where[1])} (first at "
                           f"line {at}); ARIA keeps one entry per {name}, the later overwriting the "
                           f"earlier: give each {name} once"))
    return out


def iter_targets(paths: Iterable[str], suffixes: tuple[str, ...]) -> Iterator[tuple[str, Problem | None]]:
    """Files to check: given files as they are, directories recursed for files named
    ``*SUFFIX`` (:data:`p2cfg.kinds.WALK_SUFFIXES`: *.yaml, *.yml, *.rop; hidden entries skipped), in sorted order.  A file reached twice (given twice, or
    through a directory and by name, or through a link) is checked once, under the
    first path that reached it.

    Links to directories are not followed (so a link loop cannot trap the walk); in
    a directory, a FIFO, socket or device named *.yaml is skipped with a warning, as
    reading it could block for ever.
    """
    seen: set[str] = set()
    for path, problem in _walk_targets(paths, suffixes):
        if problem is None:
            real = os.path.realpath(path)
            if real in seen:
                continue
            seen.add(real)
        yield path, problem


def _walk_targets(paths: Iterable[str], suffixes: tuple[str, ...]) -> Iterator[tuple[str, Problem | None]]:
    import stat

    for given in paths:
        if os.path.isdir(given):
            found = False
            for root, dirs, files in os.walk(given):
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for name in sorted(files):
                    if name.lower().endswith(suffixes) and not name.startswith("."):
                        found = True
                        full = os.path.join(root, name)
                        try:
                            mode = os.stat(full).st_mode
                        except OSError:
                            mode = stat.S_IFREG  # reading it reports why it cannot be read
                        if not stat.S_ISREG(mode):
                            yield full, Problem(1, 1, (), "not-a-file",
                                                "not a regular file (a FIFO, socket or device); skipped",
                                                severity="warning")
                            continue
                        yield full, None
            if not found:
                yield given, Problem(1, 1, (), "no-files", f"no {_listed(suffixes)} files in this directory")
        elif os.path.exists(given):
            yield given, None
        else:
            yield given, Problem(1, 1, (), "missing", "no such file or directory")


def _listed(suffixes: tuple[str, ...]) -> str:
    """``*.yaml, *.yml or *.rop``"""
    names = [f"*{s}" for s in suffixes]
    return ", ".join(names[:-1]) + f" or {names[-1]}" if len(names) > 1 else names[0]


#: what a worker of :func:`check_all` calls: (check, schema, schema_dir), set before the fork
_WORKER: tuple[Check, Schema | None, Path | None] | None = None


def _work(path: str) -> FileResult:
    assert _WORKER is not None
    check, schema, schema_dir = _WORKER
    return check(path, schema, schema_dir)


def check_all(files: list[str], check: Check, schema: Schema | None, schema_dir: Path | None,
              jobs: int | None) -> Iterator[FileResult]:
    """``check(path, schema, schema_dir)`` for each file, in order; a large batch on every core."""
    global _WORKER
    if jobs is None:
        jobs = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if jobs > 1 and len(files) >= PARALLEL_THRESHOLD:
        import multiprocessing

        try:
            ctx = multiprocessing.get_context("fork")
        except ValueError:  # pragma: no cover - no fork on this platform
            ctx = None
        if ctx is not None:
            _WORKER = (check, schema, schema_dir)
            try:
                with ctx.Pool(processes=min(jobs, 8)) as pool:
                    chunk = max(1, min(32, len(files) // (jobs * 8)))
                    yield from pool.imap(_work, files, chunksize=chunk)
                return
            finally:
                _WORKER = None
    for path in files:
        yield check(path, schema, schema_dir)
