"""``p2cfg validate`` and every command that reads a file: the engine plus each kind's rules.

The engine (:mod:`p2cfg.validation.runner`) reads YAML, picks the schema by ``kind:``,
checks and reports; it knows no kind.  This module adds what the registry says of each:
which kind reads a file itself (a ``.rop``), what a kind needs beyond its schema, whose
robot a file is for, and the rules across files (two override files for one robot; a FLASH
image whose robot has no name file).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from p2cfg.kinds.registry import REGISTRY, WALK_SUFFIXES
from p2cfg.yamlio import Problem, read_yaml  # the one reader (this module is loaded lazily)

if TYPE_CHECKING:
    from p2cfg.validation.runner import FileResult, Report
    from p2cfg.validation.schema import Schema
    from p2cfg.yamlio import YamlDoc

#: a robot's names seen so far: (group, name) -> (path, line, column)
Names = dict[tuple[str, str], tuple[str, int, int]]


def check_doc(doc: YamlDoc, schema: Schema | None = None, schema_dir: Path | None = None) -> list[Problem]:
    """Every problem of one parsed document: YAML-level ones, then schema ones, then (for a
    file judged by its ``kind``) what its kind needs beyond the schema (:attr:`Kind.check`):
    the one verdict validate and every command that reads the file give."""
    from p2cfg.validation.runner import judge_doc

    beyond: list[Problem] = []
    if schema is None and isinstance(doc.data, dict):
        kind = REGISTRY.get(doc.data.get("kind"))
        if kind is not None and kind.check is not None:
            beyond = kind.check(doc)
    return judge_doc(doc, schema, schema_dir, beyond=beyond)


def check_file(path: str, schema: Schema | None = None, schema_dir: Path | None = None) -> FileResult:
    """Read and check one file: by the kind that reads it (a ``.rop``), else as YAML."""
    from p2cfg.errors import ParamFileError
    from p2cfg.validation.runner import FileResult

    reader = REGISTRY.reader_for(path)
    if reader is not None and reader.check_path is not None:
        return reader.check_path(path)
    try:
        doc = read_yaml(path)
    except ParamFileError as exc:
        return FileResult(path, [Problem(1, 1, (), "unreadable", exc.bare_message)])
    problems = check_doc(doc, schema, schema_dir)
    name = doc.kind if schema is None or isinstance(doc.data, dict) else None
    kind = REGISTRY.get(name)
    robot, pos = (None, (1, 1))
    if kind is not None and kind.robot_name is not None:
        robot, pos = kind.robot_name(doc, path)
    return FileResult(path, problems, name, robot, pos)


def validate_paths(paths: Iterable[str], *, schema_file: str | None = None,
                   schema_dir: Path | None = None, jobs: int | None = None) -> Report:
    """Validate files and directories; cross-check robot names across them all.

    Raises :class:`p2cfg.errors.SchemaError` only for a broken ``schema_file``.
    """
    from p2cfg.validation.runner import FileResult, Report, check_all, iter_targets
    from p2cfg.validation.schema import schema_from_file

    schema = schema_from_file(schema_file) if schema_file else None
    report = Report()
    files: list[str] = []
    for path, problem in iter_targets(paths, WALK_SUFFIXES):
        if problem is not None:
            report.results.append(FileResult(path, [problem]))
        else:
            files.append(path)
    names: Names = {}
    images: list[FileResult] = []
    params_seen = False
    for result in check_all(files, check_file, schema, schema_dir, jobs):
        report.files_checked += 1
        kind = REGISTRY.get(result.kind)
        if result.robot_name is not None and kind is not None:
            _check_second(result, names)
        if result.problems:
            report.results.append(result)
        if kind is not None and kind.params:
            params_seen = True
        if kind is not None and kind.wants_name_file and result.robot_name is not None:
            images.append(result)
    if params_seen:
        _flag_images_without_name_file(report, images, names)
    return report


def _check_second(result: FileResult, names: Names) -> None:
    """A second override file for one robot is an error (ARIA loads one); a second FLASH image
    (YAML or .rop) is a warning: a dated backup beside the image is normal, and which image a
    robot uses is the fleet file's to say (one per robot)."""
    from p2cfg.text import safe

    kind = REGISTRY.get(result.kind)
    assert result.robot_name is not None and kind is not None
    key = ("image" if kind.image else kind.name, result.robot_name)
    first = names.get(key)
    if first is None:
        names[key] = (result.path, *result.name_pos)
        return
    line, col = result.name_pos
    if kind.image:
        result.problems.append(Problem(
            line, col, kind.name_path, "second-image",
            f"another FLASH image for robot {safe(result.robot_name)!r} (the first is "
            f"{first[0]}:{first[1]}): fine for a backup; a fleet file names the one it uses",
            severity="warning"))
        return
    result.problems.append(Problem(
        line, col, kind.name_path, "duplicate-name",
        f"a second override file for robot {safe(result.robot_name)!r}; the first is {first[0]}:{first[1]}"))


def _flag_images_without_name_file(report: Report, images: list[FileResult], names: Names) -> None:
    """Across a fleet directory: a FLASH image whose robot has no name (override) file.

    ARIA would then use the type file alone for that robot; that is legal, so it
    is a warning, not an error.  Only checked when parameter files were given too.
    """
    from p2cfg.kinds.robot_name import ROBOT_NAME
    from p2cfg.text import safe

    for image in images:
        assert image.robot_name is not None
        if (ROBOT_NAME, image.robot_name) in names:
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
