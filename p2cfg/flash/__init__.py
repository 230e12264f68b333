"""FLASH images and the robot's CONFIG values: show, pull, push, rename.

The controller reports its FLASH parameters (or the *working* values a client
changed in this session) in the CONFIG packet.  This package

* describes every CONFIG field from ``schemas/flash-image.schema.json``, the
  single source of truth for their types, units, ranges, groups and the
  client commands that change their working values (:func:`field_specs`);
* reads, validates and writes FLASH image files (YAML, one per robot;
  format in ``docs/flash-images.md``);
* plans and runs a *push*: the change-working-value commands for the fields
  that differ, range-checked against the schema and the robot's own Top
  limits before anything is sent, then verified by reading CONFIG back;
* renames a robot in an image and its parameter override file.

What it never does: write a real controller's FLASH.  No public source
documents how the vendor tools (ARCOScf, uARCScf, AROScf) do that, so p2cfg
only sets working values -- a reset restores FLASH; whether a real
controller keeps them after the client disconnects is not documented -- and
prints the values to enter in the vendor's tool.

Modules: :mod:`.fields` (the CONFIG field table from the schema), :mod:`.image`
(FLASH image files), :mod:`.push` (wanted values, differences, push planning and
running), :mod:`.rename` (naming), :mod:`.vendor` (the vendor's tools).  The names
below are re-exported so callers import them from ``p2cfg.flash``; :mod:`.pull` (the
files ``robot pull`` and :meth:`p2cfg.Robot.pull` write), :mod:`.convert` and :mod:`.merge`
(what a pull over an existing file keeps, or why it refuses) are imported by name, and so is
:func:`.rename.rename` (``p2cfg.flash.rename`` is the module: the names here are loaded on
first use, and loading a submodule binds its name in the package).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from .fields import (
    IMAGE_KIND,
    IMAGE_VERSION,
    SCHEMA_FILE,
    FieldSpec,
    Value,
    field_specs,
    grouped_names,
    groups,
    image_problems,
    image_schema,
    iter_fields,
    safe_range,
    schema_path,
    working_value_problems,
)

if TYPE_CHECKING:
    from .image import (
        IMAGE_SUFFIX,
        MAX_STEM,
        Image,
        atomic_write,
        default_image_name,
        image_from_data,
        image_values,
        pull_text,
        read_image,
        render_image,
        safe_stem,
        write_new,
        yaml_str,
    )
    from .image import _parse_text as _parse_text
    from .push import (
        OK_STATUSES,
        PARAMS_KEYS,
        PARAMS_MOVEMENT,
        PARAMS_PID,
        READBACKS,
        STATUS_ABSENT,
        STATUS_CHANGED,
        STATUS_NOT_SENT,
        STATUS_NOT_SETTABLE,
        STATUS_ORDER,
        STATUS_REFUSED,
        STATUS_UNCHANGED,
        STATUS_UNVERIFIED,
        STATUS_WOULD_SEND,
        WORKING_NOTE,
        Difference,
        Plan,
        PushReport,
        Step,
        Wanted,
        differences,
        plan_push,
        read_config,
        read_wanted,
        run_push,
        wanted_from_params,
    )
    from .rename import (
        MAX_NAME,
        NAME_BYTES,
        RenameResult,
        check_robot_name,
    )
    from .vendor import (
        PARTIAL_CAVEAT,
        cf_tool,
        vendor_step,
    )

#: the names of the domain modules, loaded on first use: ``p2cfg.flash.fields`` is a format
#: that lower layers (the simulator, the command table) import, and Python runs this
#: ``__init__`` first, so it loads nothing above them (tests/test_layers.py)
_LAZY = {
    "IMAGE_SUFFIX": "image",
    "MAX_STEM": "image",
    "Image": "image",
    "atomic_write": "image",
    "default_image_name": "image",
    "image_from_data": "image",
    "image_values": "image",
    "pull_text": "image",
    "read_image": "image",
    "render_image": "image",
    "safe_stem": "image",
    "write_new": "image",
    "yaml_str": "image",
    "_parse_text": "image",
    "OK_STATUSES": "push",
    "PARAMS_KEYS": "push",
    "PARAMS_MOVEMENT": "push",
    "PARAMS_PID": "push",
    "READBACKS": "push",
    "STATUS_ABSENT": "push",
    "STATUS_CHANGED": "push",
    "STATUS_NOT_SENT": "push",
    "STATUS_NOT_SETTABLE": "push",
    "STATUS_ORDER": "push",
    "STATUS_REFUSED": "push",
    "STATUS_UNCHANGED": "push",
    "STATUS_UNVERIFIED": "push",
    "STATUS_WOULD_SEND": "push",
    "WORKING_NOTE": "push",
    "Difference": "push",
    "Plan": "push",
    "PushReport": "push",
    "Step": "push",
    "Wanted": "push",
    "differences": "push",
    "plan_push": "push",
    "read_config": "push",
    "read_wanted": "push",
    "run_push": "push",
    "wanted_from_params": "push",
    "MAX_NAME": "rename",
    "NAME_BYTES": "rename",
    "RenameResult": "rename",
    "check_robot_name": "rename",
    "PARTIAL_CAVEAT": "vendor",
    "cf_tool": "vendor",
    "vendor_step": "vendor",
}

__all__ = [
    "Difference",
    "FieldSpec",
    "IMAGE_KIND",
    "IMAGE_SUFFIX",
    "IMAGE_VERSION",
    "Image",
    "MAX_NAME",
    "MAX_STEM",
    "NAME_BYTES",
    "OK_STATUSES",
    "PARAMS_KEYS",
    "PARAMS_MOVEMENT",
    "PARAMS_PID",
    "Plan",
    "PushReport",
    "READBACKS",
    "RenameResult",
    "SCHEMA_FILE",
    "STATUS_ABSENT",
    "STATUS_CHANGED",
    "STATUS_NOT_SENT",
    "STATUS_NOT_SETTABLE",
    "STATUS_ORDER",
    "STATUS_REFUSED",
    "STATUS_UNCHANGED",
    "STATUS_UNVERIFIED",
    "STATUS_WOULD_SEND",
    "Step",
    "Value",
    "WORKING_NOTE",
    "Wanted",
    "atomic_write",
    "PARTIAL_CAVEAT",
    "cf_tool",
    "vendor_step",
    "check_robot_name",
    "default_image_name",
    "differences",
    "field_specs",
    "grouped_names",
    "groups",
    "image_from_data",
    "image_problems",
    "image_schema",
    "image_values",
    "safe_range",
    "working_value_problems",
    "iter_fields",
    "plan_push",
    "pull_text",
    "read_config",
    "read_image",
    "read_wanted",
    "render_image",
    "run_push",
    "safe_stem",
    "schema_path",
    "wanted_from_params",
    "write_new",
    "yaml_str",
]


def __getattr__(name: str) -> Any:
    """A name of :data:`_LAZY` (or a submodule), imported on first use and kept."""
    import importlib

    module = _LAZY.get(name)
    if module is None:
        try:
            return importlib.import_module(f"{__name__}.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"{__name__}.{name}":
                raise
            raise AttributeError(f"module {__name__!r} has no attribute {name!r}") from None
    value = getattr(importlib.import_module(f"{__name__}.{module}"), name)
    globals()[name] = value
    return value
