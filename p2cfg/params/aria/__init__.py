"""ARIA ``.p`` robot parameter files: reader (importer) and writer (exporter).

* :mod:`p2cfg.params.aria.values`  - ARIA's rules for tokens, keywords and numbers
* :mod:`p2cfg.params.aria.reader`  - :func:`read_p`, ARIA's reading of a file (both layouts)
* :mod:`p2cfg.params.aria.writer`  - :func:`write_p`, the layout of ARIA's writer
* :mod:`p2cfg.params.aria.convert` - :func:`import_file`, :func:`export_file`, batches

The names of ``__all__`` (and ``strtod_prefix``, ``format_value``) are
importable from ``p2cfg.params.aria`` itself.
"""

from __future__ import annotations

from p2cfg.params.aria.convert import (
    Batch,
    Converted,
    convert_all,
    expand_sources,
    export_file,
    import_file,
)
from p2cfg.params.aria.reader import ImportResult, read_p
from p2cfg.params.aria.reader import strtod_prefix as strtod_prefix
from p2cfg.params.aria.values import parse_bool, parse_double, parse_int, tokenize
from p2cfg.params.aria.writer import format_value as format_value
from p2cfg.params.aria.writer import write_p

__all__ = [
    "Batch",
    "Converted",
    "convert_all",
    "expand_sources",
    "export_file",
    "import_file",
    "ImportResult",
    "parse_bool",
    "parse_double",
    "parse_int",
    "read_p",
    "tokenize",
    "write_p",
]
