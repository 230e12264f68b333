"""Rendering a validation :class:`~p2cfg.validation.runner.Report`."""

from __future__ import annotations

import json
from collections.abc import Iterator
from typing import Any

from p2cfg.text import safe
from p2cfg.validation.runner import Report
from p2cfg.yamlio import Problem


def problem_text(path: str, p: Problem) -> str:
    where = f"{safe(path)}:{p.line}:{p.column}: " + ("warning: " if p.severity == "warning" else "")
    key = safe(p.dotted)
    return where + (f"{key}: " if key else "") + safe(p.message)


def text_lines(report: Report, *, quiet: bool = False, color: bool = False) -> Iterator[str]:
    for result in report.results:
        for p in result.problems:
            if quiet and p.severity != "error":
                continue
            line = problem_text(result.path, p)
            if color:
                head, _, rest = line.partition(": ")
                line = f"\x1b[1m{head}:\x1b[0m \x1b[31m{rest}\x1b[0m"
            yield line
    if not quiet:
        yield summary_line(report)


def summary_line(report: Report) -> str:
    """The last line of a run: ``ok: N files valid`` or ``N problems in M files (K checked)``."""
    n_files = report.files_checked
    if report.ok:
        w = report.warning_count
        extra = f" ({w} warning{'s' if w != 1 else ''})" if w else ""
        return f"ok: {n_files} file{'s' if n_files != 1 else ''} valid{extra}"
    n = report.problem_count
    bad = len(report.results)
    return (f"{n} problem{'s' if n != 1 else ''} in {bad} file{'s' if bad != 1 else ''} "
            f"({n_files} checked)")


def as_json(report: Report) -> dict[str, Any]:
    return {
        "valid": report.ok,
        "files_checked": report.files_checked,
        "problem_count": report.problem_count,
        "problems": [
            {
                "file": r.path,
                "line": p.line,
                "column": p.column,
                "path": p.dotted,
                "code": p.code,
                "severity": p.severity,
                "message": p.message,
            }
            for r in report.results
            for p in r.problems
        ],
    }


def _gh_data(s: str) -> str:
    return s.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _gh_prop(s: str) -> str:
    return _gh_data(s).replace(":", "%3A").replace(",", "%2C")


def github_lines(report: Report) -> Iterator[str]:
    """GitHub Actions workflow commands (``::error file=F,line=L,col=C::message``), then the
    summary line."""
    for r in report.results:
        for p in r.problems:
            key = p.dotted
            msg = (f"{key}: " if key else "") + p.message
            yield (f"::{p.severity} file={_gh_prop(safe(r.path))},line={p.line},col={p.column}::"
                   f"{_gh_data(safe(msg))}")
    yield summary_line(report)  # a plain line: the job's log shows it, also when all is well


def json_text(report: Report) -> str:
    return json.dumps(as_json(report), indent=2, ensure_ascii=True)
