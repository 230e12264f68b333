"""The registry of document kinds: one line per kind (see :mod:`p2cfg.kinds`).

Importing it gives the write guard the table (:func:`p2cfg.writeguard.use_kinds`).
"""

from __future__ import annotations

from p2cfg import writeguard
from p2cfg.kinds import aria_p, flash_image, fleet, robot_name, robot_type, rop, ros, svg
from p2cfg.kinds.base import Kind, Registry

#: every document kind, one line each
KINDS: tuple[Kind, ...] = (
    robot_type.KIND,
    robot_name.KIND,
    flash_image.KIND,
    rop.KIND,
    fleet.KIND,
    svg.KIND,
    aria_p.KIND,
    ros.URDF_KIND,
    ros.NAV2_KIND,
)
REGISTRY = Registry(KINDS)
writeguard.use_kinds(REGISTRY)

#: what ``validate DIR`` checks: ``*.yaml``, ``*.yml`` and the kinds with their own reader
WALK_SUFFIXES = REGISTRY.walk_suffixes()
