"""The document kinds: one module each, and this registry, the one place that lists them.

A kind's module (:mod:`.robot_type`, :mod:`.robot_name`, :mod:`.flash_image`, :mod:`.rop`,
:mod:`.fleet`, :mod:`.svg`, :mod:`.aria_p`, :mod:`.ros`) says, in one :class:`Kind`, how a file of the
kind is recognised, read, checked beyond its schema and written.  Nothing else names a
kind's rules: the validation engine (:mod:`p2cfg.validation`) knows schemas, not kinds;
the write guard (:mod:`p2cfg.writeguard`) gets the table when this package is imported
(:func:`p2cfg.writeguard.use_kinds`), since it lies below the kinds; ``validate`` and
every command reach a kind through :data:`REGISTRY` (:mod:`.registry`) and the functions
below (:mod:`.check`).

Adding a kind: its module, and its line in :data:`p2cfg.kinds.registry.KINDS`
(docs/development.md).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from p2cfg.kinds.aria_p import ARIA
from p2cfg.kinds.base import Kind
from p2cfg.kinds.flash_image import FLASH
from p2cfg.kinds.fleet import FLEET
from p2cfg.kinds.registry import KINDS, REGISTRY, WALK_SUFFIXES
from p2cfg.kinds.robot_name import ROBOT_NAME
from p2cfg.kinds.robot_type import ROBOT_TYPE
from p2cfg.kinds.rop import ROP
from p2cfg.kinds.ros import NAV2, URDF
from p2cfg.kinds.svg import SVG

if TYPE_CHECKING:
    from collections.abc import Iterable
    from pathlib import Path

    from p2cfg.validation.runner import FileResult, Report
    from p2cfg.validation.schema import Schema
    from p2cfg.yamlio import Problem, YamlDoc


def get(name: object) -> Kind | None:
    """The kind called ``name`` (``None``: not one p2cfg knows)."""
    return REGISTRY.get(name)


def check_doc(doc: YamlDoc, schema: Schema | None = None, schema_dir: Path | None = None) -> list[Problem]:
    """Every problem of one parsed document (:func:`p2cfg.kinds.check.check_doc`)."""
    from p2cfg.kinds.check import check_doc as check

    return check(doc, schema, schema_dir)


def check_file(path: str, schema: Schema | None = None, schema_dir: Path | None = None) -> FileResult:
    """Read and check one file (:func:`p2cfg.kinds.check.check_file`)."""
    from p2cfg.kinds.check import check_file as check

    return check(path, schema, schema_dir)


def validate_paths(paths: Iterable[str], *, schema_file: str | None = None,
                   schema_dir: Path | None = None, jobs: int | None = None) -> Report:
    """``p2cfg validate``: files and directories (:func:`p2cfg.kinds.check.validate_paths`)."""
    from p2cfg.kinds.check import validate_paths as validate

    return validate(paths, schema_file=schema_file, schema_dir=schema_dir, jobs=jobs)


__all__ = ["ARIA", "FLASH", "FLEET", "KINDS", "NAV2", "REGISTRY", "ROBOT_NAME", "ROBOT_TYPE", "ROP", "SVG", "URDF",
           "WALK_SUFFIXES", "Kind", "check_doc", "check_file", "get", "validate_paths"]
