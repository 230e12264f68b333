"""Robot parameter files: the YAML form, ARIA ``.p`` import/export, and lookup.

* :mod:`p2cfg.params.model`  - key catalog (from the schemas), YAML rendering, merging
* :mod:`p2cfg.params.io`     - :func:`load_param_file` (the one YAML reader), atomic writes
* :mod:`p2cfg.params.aria`   - ARIA ``.p`` reader and writer, file conversion
* :mod:`p2cfg.params.lookup` - which files apply to a robot, as ARIA decides
* :mod:`p2cfg.params.subtypes` - ARIA's subtypes and built-in defaults (shared by the two above)
* :mod:`p2cfg.params.names`  - robot names to file names, safely

The format is described in ``docs/params-format.md``.  Submodules are imported
on first use, so importing this package is cheap.
"""

from __future__ import annotations

import importlib
from typing import Any

# the domain gives the write guard the document kinds (it lies below them: p2cfg.writeguard)
from p2cfg import kinds as _kinds  # noqa: F401

_EXPORTS = {
    "load_param_file": "p2cfg.params.io",
    "atomic_write": "p2cfg.params.io",
    "read_p": "p2cfg.params.aria",
    "write_p": "p2cfg.params.aria",
    "import_file": "p2cfg.params.aria",
    "export_file": "p2cfg.params.aria",
    "lookup": "p2cfg.params.lookup",
    "LookupResult": "p2cfg.params.lookup",
    "check_name": "p2cfg.params.names",
    "name_to_stem": "p2cfg.params.names",
    "load_catalog": "p2cfg.params.model",
    "load_schema": "p2cfg.params.model",
    "schema_errors": "p2cfg.params.model",
    "dump_yaml": "p2cfg.params.model",
    "merge": "p2cfg.params.model",
}

__all__ = sorted(_EXPORTS)


def __getattr__(name: str) -> Any:
    module = _EXPORTS.get(name)
    if module is None:
        raise AttributeError(f"module 'p2cfg.params' has no attribute {name!r}")
    return getattr(importlib.import_module(module), name)
