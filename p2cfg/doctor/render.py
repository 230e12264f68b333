"""The doctor's report as text lines, GitHub annotations and one JSON document (pure)."""

from __future__ import annotations

from typing import Any

from p2cfg.doctor.model import FAIL, OK, WARN, Check, Report

WIDTH = 13  # "not reported" + 1


def _safe(text: Any) -> str:
    from p2cfg.text import safe

    return safe(str(text))


def check_line(check: Check) -> str:
    """``battery      ok            13.0 V on a 12 V system``: one line per check."""
    return f"{check.name:<{WIDTH}}{check.verdict:<{WIDTH}}{_safe(check.summary)}".rstrip()


def text_lines(report: Report, *, verbose: bool = False) -> list[str]:
    """One line per check; under a check that is not ok (or every one, ``verbose``) its
    evidence and hint, indented; then the summary."""
    out = []
    for check in report.checks:
        out.append(check_line(check))
        if verbose or check.verdict in (WARN, FAIL):
            out += [f"    {_safe(e.text())}" for e in check.evidence]
        if check.hint and check.verdict != OK or (verbose and check.hint):
            out.append(f"    hint: {_safe(check.hint)}")
    out.append(summary_line(report))
    return out


def summary_line(report: Report) -> str:
    r = report.robot
    counts = report.counts()
    parts = ", ".join(f"{n} {v}" for v, n in counts.items())
    return (f"{_safe(r['name'])} ({_safe(r['subclass'])}) on {_safe(r['port'])}: {parts} "
            f"({report.seconds:.1f} s, {report.sips} SIPs)")


def _gh(text: str, prop: bool = False) -> str:
    out = _safe(text).replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
    return out.replace(":", "%3A").replace(",", "%2C") if prop else out


def github_lines(report: Report) -> list[str]:
    """GitHub Actions annotations: ``::error`` for a fail, ``::warning`` for a warn; the
    other checks as plain lines."""
    out = []
    name = report.robot["name"]
    for check in report.checks:
        if check.verdict in (FAIL, WARN):
            level = "error" if check.verdict == FAIL else "warning"
            evidence = "; ".join(e.text() for e in check.evidence)
            hint = f" (hint: {check.hint})" if check.hint else ""
            out.append(f"::{level} title={_gh(f'doctor {check.name}', True)}::"
                       + _gh(f"{name}: {check.name}: {check.summary}; {evidence}{hint}"))
        else:
            out.append(check_line(check))
    out.append(summary_line(report))
    return out


def json_document(report: Report) -> dict[str, Any]:
    """``ok`` first and, with a fail, the error object; then the report."""
    doc = report.as_dict()
    head: dict[str, Any] = {"ok": report.ok}
    if not report.ok:
        failed = [c.name for c in report.checks if c.verdict == FAIL]
        head["error"] = {"code": "unhealthy", "message": f"failed: {', '.join(failed)}",
                         "exit": report.exit_code()}
    return {**head, **{k: v for k, v in doc.items() if k != "ok"}}
