"""Validating parameter files and FLASH images against p2cfg's JSON Schemas.

* :mod:`p2cfg.validation.schema` -- local schema loading (no network), the
  fast checker and full jsonschema errors;
* :mod:`p2cfg.validation.fast` -- the JSON Schema subset compiled to closures;
* :mod:`p2cfg.validation.messages` -- errors in words, at a line and column;
* :mod:`p2cfg.validation.runner` -- one document against its schema, walks, batches;
* :mod:`p2cfg.validation.report` -- text, JSON and GitHub renderings.

It knows no document kind: ``validate`` and every command check a file through the kinds'
registry (:func:`p2cfg.kinds.check_file`, :func:`p2cfg.kinds.check_doc`,
:func:`p2cfg.kinds.validate_paths`), which adds each kind's rules to this engine.
"""

from __future__ import annotations

from p2cfg.validation.runner import FileResult, Report, judge_doc

__all__ = ["FileResult", "Report", "judge_doc"]
