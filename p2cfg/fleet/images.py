"""The files a robot depends on, read and checked once: its FLASH image (YAML or ``.rop``,
with positions for messages) and the validation of parameter files (:class:`_FileCache`)."""

from __future__ import annotations

import threading
from concurrent.futures import Future
from pathlib import Path
from typing import Any

from p2cfg.errors import P2cfgError
from p2cfg.fleet.results import FileProblem


class _FileCache:
    """Validation results of parameter files, shared by the robots of one audit.

    Each file is checked once: the first robot to ask checks it while the others
    wait for that result (the robots of a fleet mostly share one type file, and
    sixteen threads checking it at once would each parse it).
    """

    def __init__(self) -> None:
        self.lock = threading.Lock()
        self.results: dict[str, Future[Any]] = {}

    def check(self, path: str) -> Any:
        from p2cfg.kinds import check_file

        with self.lock:
            found = self.results.get(path)
            first = found is None
            if found is None:
                found = self.results[path] = Future()
        if first:
            try:
                found.set_result(check_file(path))
            except BaseException as exc:
                found.set_exception(exc)
        return found.result()


def _problems_of(path: str, problems: list[Any]) -> list[FileProblem]:
    return [FileProblem(path, p.line, p.column, p.message, p.dotted, p.severity) for p in problems]


class _RopPositions:
    """Where a ``.rop`` file sets a CONFIG field: ``position(("flash", NAME))``, as a YamlDoc says it."""

    def __init__(self, rop: Any) -> None:
        self.rop = rop

    def position(self, path: tuple[str, ...]) -> tuple[int, int]:
        from p2cfg.flash.keys import by_config

        name = "Name" if tuple(path) == ("identity", "name") else path[-1] if path else ""
        spec = by_config().get(name)
        entry = self.rop.entry(spec.key) if spec is not None else None
        return (entry.line, entry.column) if entry is not None else (1, 1)


def _image_of_rop(rop: Any, where: str) -> tuple[Any, Any, list[FileProblem]]:
    """A vendor ``.rop`` file as an image of the CONFIG values it sets (its other keys are FLASH only)."""
    from p2cfg.flash import Image
    from p2cfg.flash.convert import wanted_from_rop

    problems = _problems_of(where, rop.problems)
    if rop.errors:
        return None, None, problems
    values, _flash_only = wanted_from_rop(rop)
    # its Type/SubType/Name lines are its identity, as an image's identity block is
    identity = {k: values[f] for k, f in (("class", "Type"), ("subclass", "SubType"), ("name", "Name"))
                if isinstance(values.get(f), str) and values[f]}
    return Image(values, identity, path=where), _RopPositions(rop), problems


def load_image(path: Path) -> tuple[Any, Any, list[FileProblem]]:
    """A FLASH image (or ``.rop`` file) judged as ``p2cfg validate`` does: (Image or None, its
    document -- anything with ``position(path)`` -- and its problems)."""
    from p2cfg.flash.rop import is_rop, read_rop
    from p2cfg.yamlio import read_yaml

    where = str(path)
    if not path.exists():
        return None, None, [FileProblem(where, 1, 1, "no such image; 'p2cfg fleet pull' writes it")]
    if is_rop(path):
        try:
            return _image_of_rop(read_rop(path), where)
        except P2cfgError as exc:
            return None, None, [FileProblem(where, 1, 1, getattr(exc, "bare_message", str(exc)))]
    try:
        doc = read_yaml(path)
    except P2cfgError as exc:
        return None, None, [FileProblem(where, 1, 1, getattr(exc, "bare_message", str(exc)))]
    return _image_of_doc(doc, where)


def _image_of_doc(doc: Any, where: str) -> tuple[Any, Any, list[FileProblem]]:
    from p2cfg.flash import IMAGE_KIND, Image
    from p2cfg.kinds import check_doc
    from p2cfg.text import safe

    problems = _problems_of(where, check_doc(doc))
    if any(p.severity == "error" for p in problems):
        return None, doc, problems
    if doc.kind != IMAGE_KIND:
        return None, doc, problems + [FileProblem(
            where, 1, 1, f"kind {safe(str(doc.kind))!r}, expected a FLASH image (kind: {IMAGE_KIND})")]
    # check_doc judged it (image_from_data would check it again, with jsonschema: slowly)
    data = doc.data
    image = Image(dict(data.get("flash", {})), dict(data.get("identity", {})),
                  dict(data.get("source", {})), where, data.get("comment"))
    return image, doc, problems
