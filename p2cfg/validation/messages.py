"""jsonschema errors -> problems a person understands, at a line and column."""

from __future__ import annotations

import difflib
import math
from typing import Any

from p2cfg.validation.schema import Schema
from p2cfg.yamlio import Problem, YamlDoc

_ARTICLE = {
    "integer": "an integer",
    "number": "a number",
    "string": "a string",
    "boolean": "true or false",
    "object": "a mapping",
    "array": "a list",
    "null": "empty (null)",
}


def describe(value: Any) -> str:
    if value is None:
        return "empty (null)"
    if isinstance(value, bool):
        return "a boolean"
    if isinstance(value, int):
        return "an integer"
    if isinstance(value, float):
        return "a number"
    if isinstance(value, str):
        return "a string"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, dict):
        return "a mapping"
    return type(value).__name__


def _expected(types: Any) -> str:
    if isinstance(types, str):
        types = [types]
    words = [_ARTICLE.get(t, t) for t in types]
    return " or ".join(words)


def _shown(doc: YamlDoc, path: tuple[Any, ...], value: Any) -> str:
    """The value as the file wrote it, when it is a scalar; a short repr otherwise."""
    import yaml

    node = doc.node(path)
    if isinstance(node, yaml.ScalarNode):
        if node.style in ("'", '"', "|", ">"):  # quoted and block scalars: show where the text ends
            return repr(node.value)
        text = node.value
        return text if text else "(empty)"
    if isinstance(value, dict):
        return "a mapping"
    if isinstance(value, list):
        return "a list"
    return repr(value)


def _num(x: Any) -> str:
    if isinstance(x, float) and x.is_integer() and abs(x) < 1e15:
        return str(int(x))
    return str(x)


def _unit(schema: Any) -> str:
    if isinstance(schema, dict):
        unit = schema.get("x-unit") or schema.get("x-units")
        if isinstance(unit, str) and unit:
            return f" ({unit})"
    return ""


def _suggest(key: str, known: list[str]) -> str:
    lower = {k.lower(): k for k in known}
    if key.lower() in lower:
        return f" — did you mean {lower[key.lower()]}? (keys are written in ARIA's case)"
    match = difflib.get_close_matches(key.lower(), list(lower), n=1, cutoff=0.6)
    if match:
        return f" — did you mean {lower[match[0]]}?"
    return ""


def _count_leaves(error: Any) -> int:
    if not error.context:
        return 1
    return sum(_count_leaves(e) for e in error.context)


def _at(doc: YamlDoc, path: tuple[Any, ...], message: str, code: str, *, key: bool = False) -> Problem:
    """A problem at ``path``'s value (or its key) in the file."""
    line, col = doc.position(path, key=key)
    return Problem(line, col, path, code, message)


def _unknown_keys(doc: YamlDoc, schema: Schema, error: Any, path: tuple[Any, ...]) -> list[Problem]:
    """An ``additionalProperties`` error: one problem per key the schema does not know."""
    import re

    props = error.schema.get("properties", {})
    patterns = list(error.schema.get("patternProperties", {}))
    known = list(props) or schema.known_keys(path)
    out = []
    for key in error.instance:
        if key in props or any(re.search(p, key) for p in patterns):
            continue
        what = "unknown key" if path else "unknown section"
        out.append(_at(doc, path + (key,), f"{what}{_suggest(key, known)}", "unknown-key", key=True))
    return out


def _missing_keys(doc: YamlDoc, error: Any, path: tuple[Any, ...]) -> list[Problem]:
    """A ``required`` error: one problem per missing key, at the mapping's key."""
    out = []
    for key in error.validator_value:
        if key not in error.instance:
            line, col = doc.position(path, key=True) if path else (1, 1)
            out.append(Problem(line, col, path, "missing-key", f"missing required key {key}"))
    return out


def _best_alternative(doc: YamlDoc, schema: Schema, error: Any) -> list[Problem] | None:
    """An ``anyOf``/``oneOf`` error: the best-matching branch's first problem, with a count
    of the others; None when no branch is better than the error itself."""
    from jsonschema.exceptions import best_match

    best = best_match([error])
    if best is None or best is error:
        return None
    inner = error_problems(doc, schema, best)
    more = _count_leaves(error) - 1
    suffix = f" ({more} more error{'s' if more != 1 else ''})" if more > 0 else ""
    return [Problem(p.line, p.column, p.path, p.code, p.message + suffix) for p in inner[:1]]


#: messages about a bound: the value as the file shows it, the schema's number, its unit
_BOUND_MESSAGES = {
    "minimum": "{shown} is less than the minimum {limit}{unit}",
    "maximum": "{shown} is greater than the maximum {limit}{unit}",
    "exclusiveMinimum": "{shown} must be greater than {limit}{unit}",
    "exclusiveMaximum": "{shown} must be less than {limit}{unit}",
}
#: messages about a length: the text's characters or the list's entries, and the limit
_LENGTH_MESSAGES = {
    "maxLength": "text is {n} characters long; at most {limit} allowed",
    "minLength": "text is {n} characters long; at least {limit} needed",
    "minItems": "the list has {n} entries; at least {limit} needed",
    "maxItems": "the list has {n} entries; at most {limit} allowed",
}


#: what the patterns of p2cfg's schemas that carry no ``x-pattern-message`` allow, in words
PATTERN_WORDS = {
    "^[^\\u0000-\\u001f\\u007f]*$": "no control characters (line breaks, tabs, escapes)",
    "^[^\\u0000-\\u001f\\u007f]+$": "not empty, and no control characters (line breaks, tabs, escapes)",
    "^[!-~]([ -~]*[!-~])?$": "printable ASCII (letters, digits, spaces and punctuation), not empty, "
                             "without leading or trailing spaces",
    "^[^\\u0000-\\u001f\\u007f]*\\.(flash\\.yaml|yaml|yml|rop)$":
        "a file name ending in .flash.yaml, .yaml, .yml or .rop, without control characters",
}


def pattern_words(schema: Any) -> str | None:
    """What a schema's ``pattern`` allows, in words: its ``x-pattern-message``, else
    :data:`PATTERN_WORDS`; None for a pattern p2cfg does not know (a user's schema)."""
    if not isinstance(schema, dict):
        return None
    says = schema.get("x-pattern-message")
    return says if isinstance(says, str) and says else PATTERN_WORDS.get(schema.get("pattern", ""))


def _message(error: Any, shown: str, unit: str) -> str:
    """What one schema error says, in words, about the value as the file ``shown`` it."""
    v = error.validator
    want = error.validator_value
    if v in _BOUND_MESSAGES:
        return _BOUND_MESSAGES[v].format(shown=shown, limit=_num(want), unit=unit)
    if v in _LENGTH_MESSAGES:
        return _LENGTH_MESSAGES[v].format(n=len(error.instance), limit=want)
    if v == "type":
        if isinstance(error.instance, float) and not math.isfinite(error.instance):
            return f"{shown} is not a finite number (NaN and infinities are refused), expected {_expected(want)}"
        return f"{shown} is {describe(error.instance)}, expected {_expected(want)}"
    if v == "enum":
        choices = ", ".join(str(c) if not isinstance(c, str) else c for c in want[:12])
        ellipsis = " ..." if len(want) > 12 else ""
        return f"{shown} is not one of: {choices}{ellipsis}"
    if v == "const":
        return f"{shown} must be {want!r}"
    if v == "pattern":
        says = pattern_words(error.schema)
        return (f"{shown} is not allowed here: {says}" if says
                else f"{shown} does not match the pattern {want}")
    if v == "false" or v is False:
        return "not allowed here"
    return error.message


def plain_message(error: Any) -> str:
    """What one schema error says, in words, without a file to point into (a pattern in the
    words of its ``x-pattern-message``, never the regular expression)."""
    inst = error.instance
    shown = repr(inst) if isinstance(inst, str) else _num(inst) if isinstance(inst, (int, float)) \
        else describe(inst)
    return _message(error, shown, _unit(error.schema))


def error_problems(doc: YamlDoc, schema: Schema, error: Any) -> list[Problem]:
    """One jsonschema error -> one or more problems (one per unknown/missing key)."""
    path = tuple(error.absolute_path)
    v = error.validator
    inst = error.instance
    if v == "additionalProperties" and isinstance(inst, dict):
        unknown = _unknown_keys(doc, schema, error, path)
        if unknown:
            return unknown
    if v == "required" and isinstance(inst, dict):
        missing = _missing_keys(doc, error, path)
        if missing:
            return missing
    if v in ("anyOf", "oneOf") and error.context:
        best = _best_alternative(doc, schema, error)
        if best is not None:
            return best
    shown = _shown(doc, path, inst)
    unit = _unit(error.schema)
    return [_at(doc, path, _message(error, shown, unit), f"schema-{v}")]


def schema_problems(doc: YamlDoc, schema: Schema) -> list[Problem]:
    """Every schema problem of ``doc`` (already parsed), each once, in file order."""
    problems: list[Problem] = []
    seen: set[tuple[Any, ...]] = set()
    for error in schema.iter_errors(doc.data):
        for p in error_problems(doc, schema, error):
            ident = (p.path, p.message)
            if ident not in seen:
                seen.add(ident)
                problems.append(p)
    problems.sort(key=lambda p: (p.line, p.column))
    return problems
