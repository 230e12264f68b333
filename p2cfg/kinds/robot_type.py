"""``kind: robot-type``: the parameter file of one robot type (``params/p3dx-sh.yaml``).

Read with :func:`p2cfg.yamlio.read_yaml` (:mod:`p2cfg.params.io` loads the shipped set);
written by ``p2cfg params set`` and ``p2cfg aria import`` (:mod:`p2cfg.editing`,
:mod:`p2cfg.params.aria`).  Its schema says everything; the write guard never replaces one
with a file of another kind.
"""

from __future__ import annotations

from p2cfg.kinds.base import Kind

ROBOT_TYPE = "robot-type"

KIND = Kind(ROBOT_TYPE, "a robot-type parameter file", precious=True, params=True)
