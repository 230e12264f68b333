"""Validating files and directories: per-file checks, cross-file checks, batches.

Files are streamed: each is read, checked and dropped; only problems are kept.
Large batches use every core (``fork`` start method) with results in input
order, so the output does not depend on the number of processes.
"""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path

from p2cfg.errors import SchemaError
from p2cfg.validation.schema import Schema, known_kinds, schema_for_kind, schema_from_file
from p2cfg.yamlio import Problem, YamlDoc, label_problems, read_yaml

KINDS_WITH_NAMES = ("robot-name", "flash-image")
YAML_SUFFIXES = (".yaml", ".yml")
ROP_SUFFIX = ".rop"
#: what a directory walk checks
WALK_SUFFIXES = (*YAML_SUFFIXES, ROP_SUFFIX)
#: below this many files, one process is faster than a pool
PARALLEL_THRESHOLD = 64


@dataclass
class FileResult:
    path: str
    problems: list[Problem] = field(default_factory=list)
    kind: str | None = None
    robot_name: str | None = None
    name_pos: tuple[int, int] = (1, 1)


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


def robot_name_of(doc: YamlDoc, kind: str | None, path: str) -> tuple[str | None, tuple[int, int]]:
    """The robot name an override file or FLASH image is for, and where it is written.

    ``name:`` at the top level; for FLASH images also ``robot: {name: ...}`` or a
    ``Name`` key of any section.  A robot-name file without ``name:`` is named by
    its file name, as ARIA looks it up (``params/<name>.p``).
    """
    data = doc.data if isinstance(doc.data, dict) else {}
    name = data.get("name")
    if isinstance(name, str):
        return name, doc.position(("name",))
    if kind == "flash-image":
        robot = data.get("robot")
        if isinstance(robot, dict) and isinstance(robot.get("name"), str):
            return robot["name"], doc.position(("robot", "name"))
        for section, body in data.items():
            if isinstance(body, dict) and isinstance(body.get("Name"), str):
                return body["Name"], doc.position((section, "Name"))
        return None, (1, 1)
    if kind == "robot-name":
        stem = Path(path).name
        for suffix in YAML_SUFFIXES:
            if stem.endswith(suffix):
                stem = stem[: -len(suffix)]
        return stem, (1, 1)
    return None, (1, 1)


_VALUE_PROBLEMS = frozenset(["ambiguous-scalar", "tag"])


def _fleet_problems(doc: YamlDoc) -> list[Problem]:
    from p2cfg.fleet.model import fleet_problems

    return fleet_problems(doc)


def _image_problems(doc: YamlDoc) -> list[Problem]:
    from p2cfg.flash.fields import whole_number_problems

    if not isinstance(doc.data, dict):
        return []
    return [Problem(*doc.position(path), path, "not-integer", message)
            for path, message in whole_number_problems(doc.data)]


#: checks a kind needs beyond its schema (what JSON Schema cannot say)
KIND_CHECKS = {"fleet": _fleet_problems, "flash-image": _image_problems}


def check_doc(doc: YamlDoc, schema: Schema | None = None, schema_dir: Path | None = None) -> list[Problem]:
    """Every problem of one parsed document: YAML-level ones, then schema ones, then (for a
    file judged by its ``kind``) what its kind needs beyond the schema (:data:`KIND_CHECKS`):
    the one verdict validate and every command that reads the file give."""
    problems = list(doc.problems)
    if not isinstance(doc.data, dict):
        return problems
    if schema is None and doc.data.get("kind") in KIND_CHECKS:
        problems += KIND_CHECKS[doc.data["kind"]](doc)
    if schema is None:
        kind = doc.data.get("kind")
        if kind is None:
            kinds = ", ".join(known_kinds(schema_dir)) or "robot-type, robot-name, flash-image"
            problems.insert(0, Problem(1, 1, (), "no-kind", f"missing 'kind' key (one of: {kinds})"))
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


def check_file(path: str, schema: Schema | None = None, schema_dir: Path | None = None) -> FileResult:
    from p2cfg.errors import ParamFileError

    if path.lower().endswith(ROP_SUFFIX):
        return _check_rop(path)
    try:
        doc = read_yaml(path)
    except ParamFileError as exc:
        return FileResult(path, [Problem(1, 1, (), "unreadable", exc.bare_message)])
    problems = check_doc(doc, schema, schema_dir)
    kind = doc.kind if schema is None or isinstance(doc.data, dict) else None
    name, pos = (None, (1, 1))
    if kind in KINDS_WITH_NAMES:
        name, pos = robot_name_of(doc, kind, path)
    return FileResult(path, problems, kind, name, pos)


def _check_rop(path: str) -> FileResult:
    """A vendor ``.rop`` file: its grammar, keys and ranges (p2cfg.flash.rop)."""
    from p2cfg.errors import ParamFileError
    from p2cfg.flash.rop import read_rop

    try:
        rop = read_rop(path)
    except ParamFileError as exc:
        return FileResult(path, [Problem(1, 1, (), "unreadable", exc.bare_message)])
    # its Name, for the same check as an image's (two for one robot: a warning)
    entry = rop.entry("Name")
    pos = (entry.line, entry.column) if entry is not None else (1, 1)
    return FileResult(path, sorted(rop.problems, key=lambda p: (p.line, p.column)), "rop",
                      rop.name, pos)


def iter_targets(paths: Iterable[str]) -> Iterator[tuple[str, Problem | None]]:
    """Files to check: given files as they are, directories recursed for *.yaml / *.yml /
    *.rop (hidden entries skipped), in sorted order.  A file reached twice (given twice, or
    through a directory and by name, or through a link) is checked once, under the
    first path that reached it.

    Links to directories are not followed (so a link loop cannot trap the walk); in
    a directory, a FIFO, socket or device named *.yaml is skipped with a warning, as
    reading it could block for ever.
    """
    seen: set[str] = set()
    for path, problem in _walk_targets(paths):
        if problem is None:
            real = os.path.realpath(path)
            if real in seen:
                continue
            seen.add(real)
        yield path, problem


def _walk_targets(paths: Iterable[str]) -> Iterator[tuple[str, Problem | None]]:
    import stat

    for given in paths:
        if os.path.isdir(given):
            found = False
            for root, dirs, files in os.walk(given):
                dirs[:] = sorted(d for d in dirs if not d.startswith("."))
                for name in sorted(files):
                    if name.lower().endswith(WALK_SUFFIXES) and not name.startswith("."):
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
                yield given, Problem(1, 1, (), "no-files", "no *.yaml, *.yml or *.rop files in this directory")
        elif os.path.exists(given):
            yield given, None
        else:
            yield given, Problem(1, 1, (), "missing", "no such file or directory")


_WORKER_SCHEMA: Schema | None = None
_WORKER_DIR: Path | None = None


def _work(path: str) -> FileResult:
    return check_file(path, _WORKER_SCHEMA, _WORKER_DIR)


def _results(files: list[str], schema: Schema | None, schema_dir: Path | None, jobs: int | None) -> Iterator[FileResult]:
    global _WORKER_SCHEMA, _WORKER_DIR
    if jobs is None:
        jobs = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else (os.cpu_count() or 1)
    if jobs > 1 and len(files) >= PARALLEL_THRESHOLD:
        import multiprocessing

        try:
            ctx = multiprocessing.get_context("fork")
        except ValueError:  # pragma: no cover - no fork on this platform
            ctx = None
        if ctx is not None:
            _WORKER_SCHEMA, _WORKER_DIR = schema, schema_dir
            try:
                with ctx.Pool(processes=min(jobs, 8)) as pool:
                    chunk = max(1, min(32, len(files) // (jobs * 8)))
                    yield from pool.imap(_work, files, chunksize=chunk)
                return
            finally:
                _WORKER_SCHEMA = _WORKER_DIR = None
    for path in files:
        yield check_file(path, schema, schema_dir)


def validate_paths(
    paths: Iterable[str],
    *,
    schema_file: str | None = None,
    schema_dir: Path | None = None,
    jobs: int | None = None,
) -> Report:
    """Validate files and directories; cross-check robot names across them all.

    Raises :class:`SchemaError` only for a broken ``schema_file``.
    """
    schema = schema_from_file(schema_file) if schema_file else None
    report = Report()
    files: list[str] = []
    for path, problem in iter_targets(paths):
        if problem is not None:
            report.results.append(FileResult(path, [problem]))
        else:
            files.append(path)
    names: dict[tuple[str, str], tuple[str, int, int]] = {}
    images: list[FileResult] = []
    params_seen = False
    for result in _results(files, schema, schema_dir, jobs):
        report.files_checked += 1
        if result.robot_name is not None and result.kind is not None:
            _check_second(result, names)
        if result.problems:
            report.results.append(result)
        if result.kind in ("robot-name", "robot-type"):
            params_seen = True
        if result.kind == "flash-image" and result.robot_name is not None:
            images.append(result)
    if params_seen:
        _flag_images_without_name_file(report, images, names)
    return report


#: the kinds that are a robot's FLASH image: a .rop and a FLASH image count alike
IMAGE_KINDS = ("flash-image", "rop")


def _check_second(result: FileResult, names: dict[tuple[str, str], tuple[str, int, int]]) -> None:
    """A second override file for one robot is an error (ARIA loads one); a second FLASH image
    (YAML or .rop) is a warning: a dated backup beside the image is normal, and which image a
    robot uses is the fleet file's to say (one per robot)."""
    from p2cfg.text import safe

    assert result.robot_name is not None and result.kind is not None
    image = result.kind in IMAGE_KINDS
    key = ("image" if image else result.kind, result.robot_name)
    first = names.get(key)
    if first is None:
        names[key] = (result.path, *result.name_pos)
        return
    line, col = result.name_pos
    where = ("Name",) if result.kind == "rop" else ("name",)
    if image:
        result.problems.append(Problem(
            line, col, where, "second-image",
            f"another FLASH image for robot {safe(result.robot_name)!r} (the first is "
            f"{first[0]}:{first[1]}): fine for a backup; a fleet file names the one it uses",
            severity="warning"))
        return
    result.problems.append(Problem(
        line, col, where, "duplicate-name",
        f"a second override file for robot {safe(result.robot_name)!r}; the first is {first[0]}:{first[1]}"))


def _flag_images_without_name_file(
    report: Report, images: list[FileResult], names: dict[tuple[str, str], tuple[str, int, int]]
) -> None:
    """Across a fleet directory: a FLASH image whose robot has no name (override) file.

    ARIA would then use the type file alone for that robot; that is legal, so it
    is a warning, not an error.  Only checked when parameter files were given too.
    """
    from p2cfg.text import safe

    for image in images:
        assert image.robot_name is not None
        if ("robot-name", image.robot_name) in names:
            continue
        line, col = image.name_pos
        image.problems.append(
            Problem(line, col, ("name",), "no-name-file",
                    f"no name (override) file for robot {safe(image.robot_name)!r} among the files "
                    "checked; ARIA will use the type file alone (p2cfg name NEW --image FILE "
                    "creates one)", severity="warning")
        )
        if image not in report.results:
            report.results.append(image)
