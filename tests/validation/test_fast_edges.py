"""The compiled checker against jsonschema (the outside reference) at the edges of each
numeric and length keyword: the bound itself, and one step either side.  The documents the
suite already compares (shipped files, cases) never sit on an exclusive bound."""

from __future__ import annotations

import jsonschema
import pytest

from p2cfg.validation.fast import compile_schema

KEYWORDS = ["minimum", "maximum", "exclusiveMinimum", "exclusiveMaximum"]
VALUES = [-1, -0.5, 0, 0.0, 0.5, 1, True, "0", None]


@pytest.mark.parametrize("keyword", KEYWORDS)
@pytest.mark.parametrize("value", VALUES, ids=repr)
def test_numeric_bounds_agree_with_jsonschema(keyword: str, value: object) -> None:
    schema = {"type": ["number", "string", "boolean", "null"], keyword: 0}
    want = jsonschema.Draft202012Validator(schema).is_valid(value)
    assert compile_schema(schema, "urn:edge")(value) is want


@pytest.mark.parametrize("keyword", ["minLength", "maxLength"])
@pytest.mark.parametrize("value", ["", "a", "ab", "abc"])
def test_length_bounds_agree_with_jsonschema(keyword: str, value: str) -> None:
    schema = {"type": "string", keyword: 2}
    want = jsonschema.Draft202012Validator(schema).is_valid(value)
    assert compile_schema(schema, "urn:edge")(value) is want


def test_the_exclusive_minimum_itself_is_refused() -> None:
    """By hand, from the JSON Schema rule: exclusiveMinimum 0 refuses 0, accepts 0.5."""
    check = compile_schema({"type": "number", "exclusiveMinimum": 0}, "urn:edge")
    assert (check(0), check(0.5), check(-1)) == (False, True, False)
