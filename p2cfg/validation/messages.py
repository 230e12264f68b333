"""jsonschema errors -> problems a person understands, at a line and column."""

from __future__ import annotations

import difflib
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


def error_problems(doc: YamlDoc, schema: Schema, error: Any) -> list[Problem]:
    """One jsonschema error -> one or more problems (one per unknown/missing key)."""
    from jsonschema.exceptions import best_match

    path = tuple(error.absolute_path)
    v = error.validator
    inst = error.instance
    label = path[-1] if path else None

    def at(p: tuple[Any, ...], message: str, code: str, *, key: bool = False) -> Problem:
        line, col = doc.position(p, key=key)
        return Problem(line, col, p, code, message)

    if v == "additionalProperties" and isinstance(inst, dict):
        import re

        props = error.schema.get("properties", {})
        patterns = list(error.schema.get("patternProperties", {}))
        known = list(props) or schema.known_keys(path)
        out = []
        for key in inst:
            if key in props or any(re.search(p, key) for p in patterns):
                continue
            what = "unknown key" if path else "unknown section"
            out.append(at(path + (key,), f"{what}{_suggest(key, known)}", "unknown-key", key=True))
        if out:
            return out
    if v == "required" and isinstance(inst, dict):
        out = []
        for key in error.validator_value:
            if key not in inst:
                line, col = doc.position(path, key=True) if path else (1, 1)
                out.append(Problem(line, col, path, "missing-key", f"missing required key {key}"))
        if out:
            return out
    if v in ("anyOf", "oneOf") and error.context:
        best = best_match([error])
        if best is not None and best is not error:
            inner = error_problems(doc, schema, best)
            more = _count_leaves(error) - 1
            suffix = f" ({more} more error{'s' if more != 1 else ''})" if more > 0 else ""
            return [Problem(p.line, p.column, p.path, p.code, p.message + suffix) for p in inner[:1]]
    shown = _shown(doc, path, inst)
    unit = _unit(error.schema)
    if v == "type":
        message = f"{shown} is {describe(inst)}, expected {_expected(error.validator_value)}"
    elif v == "minimum":
        message = f"{shown} is less than the minimum {_num(error.validator_value)}{unit}"
    elif v == "maximum":
        message = f"{shown} is greater than the maximum {_num(error.validator_value)}{unit}"
    elif v == "exclusiveMinimum":
        message = f"{shown} must be greater than {_num(error.validator_value)}{unit}"
    elif v == "exclusiveMaximum":
        message = f"{shown} must be less than {_num(error.validator_value)}{unit}"
    elif v == "enum":
        choices = ", ".join(str(c) if not isinstance(c, str) else c for c in error.validator_value[:12])
        ellipsis = " ..." if len(error.validator_value) > 12 else ""
        message = f"{shown} is not one of: {choices}{ellipsis}"
    elif v == "const":
        message = f"{shown} must be {error.validator_value!r}"
    elif v == "maxLength":
        message = f"text is {len(inst)} characters long; at most {error.validator_value} allowed"
    elif v == "minLength":
        message = f"text is {len(inst)} characters long; at least {error.validator_value} needed"
    elif v == "pattern":
        says = error.schema.get("x-pattern-message") if isinstance(error.schema, dict) else None
        message = (f"{shown} is not allowed here: {says}" if says
                   else f"{shown} does not match the pattern {error.validator_value}")
    elif v == "minItems":
        message = f"the list has {len(inst)} entries; at least {error.validator_value} needed"
    elif v == "maxItems":
        message = f"the list has {len(inst)} entries; at most {error.validator_value} allowed"
    elif v == "false" or error.validator is False:
        message = "not allowed here"
    else:
        message = error.message
    if label is None and not path:
        pass
    return [at(path, message, f"schema-{v}")]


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
