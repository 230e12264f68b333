"""ARIA ``.p`` files to p2cfg YAML files and back: one file, or a batch with a summary.

:func:`import_file` reads a ``.p`` file (:mod:`p2cfg.params.aria.reader`) and
writes its YAML form; :func:`export_file` writes a YAML parameter file in
ARIA's layout (:mod:`p2cfg.params.aria.writer`); :func:`convert_all` runs either
on many files, and :class:`Batch` counts what happened.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from p2cfg.errors import P2cfgError, ParamFileError
from p2cfg.params.aria.reader import NOTE_KINDS, Note, read_p
from p2cfg.params.aria.writer import write_p
from p2cfg.params.model import KIND_NAME, KINDS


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
