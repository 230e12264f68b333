"""``kind: robot-name``: one robot's override file (``params/Rover.yaml``), layered on its type.

Written by ``p2cfg name`` and ``p2cfg params set`` (:mod:`p2cfg.flash.rename`,
:mod:`p2cfg.editing`).  It names its robot with ``name:`` or, as ARIA looks it up
(``params/<name>.p``), by its file name; two for one robot are an error (ARIA loads one).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from p2cfg.kinds.base import YAML_SUFFIXES, Kind, first_name

if TYPE_CHECKING:
    from p2cfg.yamlio import YamlDoc

ROBOT_NAME = "robot-name"


def robot_name(doc: YamlDoc, path: str) -> tuple[str | None, tuple[int, int]]:
    """``name:``, else the file name without ``.yaml``."""
    name, pos = first_name(doc, [("name",)])
    if name is not None:
        return name, pos
    stem = Path(path).name
    for suffix in YAML_SUFFIXES:
        if stem.endswith(suffix):
            stem = stem[: -len(suffix)]
    return stem, (1, 1)


KIND = Kind(ROBOT_NAME, "a robot-name parameter file", robot_name=robot_name, params=True)
