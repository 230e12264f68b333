"""A JSON Schema subset compiled into plain Python closures: valid or not, fast.

:func:`compile_schema` turns a schema into ``check(instance) -> bool``.  It
supports the keywords p2cfg's schemas use -- ``type``, ``enum``, ``const``,
``minimum``/``maximum`` (and the exclusive forms),
``minLength``/``maxLength``, ``pattern``, ``properties``,
``patternProperties``, ``additionalProperties``, ``required``,
``minProperties``/``maxProperties``, ``propertyNames``, ``items``,
``prefixItems``, ``minItems``/``maxItems``, ``uniqueItems``, ``allOf``/``anyOf``/``oneOf``/``not``,
``if``/``then``/``else``, ``dependentRequired`` and ``$ref`` (local or to
another loaded document) -- with Draft 2020-12 semantics as jsonschema
implements them, plus the annotation keywords (``title``, ``description``,
``x-*`` ...).  For any other keyword it raises :class:`Unsupported`; callers
then use jsonschema for every instance.

The checker only answers valid/invalid.  Messages always come from jsonschema
(on the few instances that fail), so they are exact; a test proves both agree.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from typing import Any
from urllib.parse import urldefrag, urljoin

Check = Callable[[Any], bool]
DRAFT_2020_12 = "https://json-schema.org/draft/2020-12/schema"

ANNOTATIONS = frozenset(
    [
        "$schema", "$id", "$comment", "$defs", "definitions", "title", "description",
        "default", "examples", "deprecated", "readOnly", "writeOnly", "contentMediaType",
        "contentEncoding", "$vocabulary",
    ]
)


class Unsupported(Exception):
    """The schema uses a keyword the fast checker does not implement."""


def _is_number(v: Any) -> bool:
    return (type(v) is int or type(v) is float) or (isinstance(v, (int, float)) and not isinstance(v, bool))


def _is_finite_number(v: Any) -> bool:
    """JSON Schema's "number", as p2cfg means it: NaN and the infinities are not numbers (JSON
    has no way to write them, and no robot parameter can hold one)."""
    return _is_number(v) and not (isinstance(v, float) and not math.isfinite(v))


_TYPES: dict[str, Check] = {
    "null": lambda v: v is None,
    "boolean": lambda v: v is True or v is False,
    "integer": lambda v: (isinstance(v, int) and not isinstance(v, bool))
    or (isinstance(v, float) and v.is_integer()),
    "number": _is_finite_number,
    "string": lambda v: isinstance(v, str),
    "array": lambda v: isinstance(v, list),
    "object": lambda v: isinstance(v, dict),
}


def json_equal(a: Any, b: Any) -> bool:
    """Equality as JSON Schema means it: booleans are not numbers, 1 == 1.0."""
    if isinstance(a, bool) or isinstance(b, bool):
        return isinstance(a, bool) and isinstance(b, bool) and a is b
    if _is_number(a) and _is_number(b):
        return bool(a == b)
    if isinstance(a, str) or isinstance(b, str):
        return isinstance(a, str) and isinstance(b, str) and a == b
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(json_equal(x, y) for x, y in zip(a, b, strict=False))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(json_equal(a[k], b[k]) for k in a)
    return a is None and b is None


def _freeze(v: Any) -> Any:
    """A hashable form of a JSON value, equal exactly when :func:`json_equal` is."""
    if isinstance(v, bool):
        return ("b", v)
    if isinstance(v, (int, float)):
        return ("n", v)
    if isinstance(v, str):
        return ("s", v)
    if isinstance(v, list):
        return ("l", tuple(_freeze(x) for x in v))
    if isinstance(v, dict):
        return ("d", frozenset((k, _freeze(x)) for k, x in v.items()))
    return ("z", None)


def _pointer(doc: Any, fragment: str) -> Any:
    node = doc
    if fragment in ("", "/"):
        return doc if fragment == "" else doc.get("", None)
    if not fragment.startswith("/"):
        raise Unsupported(f"anchor reference #{fragment}")
    for part in fragment[1:].split("/"):
        part = part.replace("~1", "/").replace("~0", "~")
        if isinstance(node, list):
            node = node[int(part)]
        elif isinstance(node, dict) and part in node:
            node = node[part]
        else:
            raise Unsupported(f"unresolvable reference #{fragment}")
    return node


class _Compiler:
    def __init__(self, documents: dict[str, Any]) -> None:
        self.documents = documents
        self.memo: dict[tuple[str, str], Check] = {}

    def ref(self, base: str, ref: str) -> Check:
        url, fragment = urldefrag(urljoin(base, ref) if base else ref)
        if not url:
            url = base
        key = (url, fragment)
        if key in self.memo:
            return self.memo[key]
        doc = self.documents.get(url)
        if doc is None:
            raise Unsupported(f"reference to an unknown document {url!r}")
        target = _pointer(doc, fragment)
        cell: list[Check] = []

        def deferred(v: Any) -> bool:
            return cell[0](v)

        self.memo[key] = deferred
        compiled = self.compile(target, url)
        cell.append(compiled)
        self.memo[key] = compiled
        return compiled

    def compile(self, schema: Any, base: str) -> Check:
        if schema is True:
            return lambda v: True
        if schema is False:
            return lambda v: False
        if not isinstance(schema, dict):
            raise Unsupported("a schema must be an object or a boolean")
        checks: list[Check] = []
        # dict-level and list-level checks are grouped so each instance is dispatched once
        for key in schema:
            if key in ANNOTATIONS or key.startswith("x-"):
                continue
            if key not in _HANDLED:
                raise Unsupported(key)
        if "$id" in schema and base and schema is not self.documents.get(base):
            raise Unsupported("embedded $id")

        if "$ref" in schema:
            checks.append(self.ref(base, schema["$ref"]))
        if "type" in schema:
            types = schema["type"]
            if isinstance(types, str):
                checks.append(_TYPES[types])
            else:
                tchecks = [_TYPES[t] for t in types]

                def any_type(v: Any, tc: list[Check] = tchecks) -> bool:
                    return any(t(v) for t in tc)

                checks.append(any_type)
        if "enum" in schema:
            values = schema["enum"]
            if values and all(isinstance(e, str) for e in values):
                strs = frozenset(values)

                def str_enum(v: Any, s: frozenset[str] = strs) -> bool:
                    return isinstance(v, str) and v in s

                checks.append(str_enum)
            else:

                def enum(v: Any, e: Any = values) -> bool:
                    return any(json_equal(v, x) for x in e)

                checks.append(enum)
        if "const" in schema:
            const = schema["const"]
            if isinstance(const, str):

                def str_const(v: Any, c: str = const) -> bool:
                    return isinstance(v, str) and v == c

                checks.append(str_const)
            else:

                def any_const(v: Any, c: Any = const) -> bool:
                    return json_equal(v, c)

                checks.append(any_const)
        self._numbers(schema, checks)
        self._strings(schema, checks)
        self._objects(schema, base, checks)
        self._arrays(schema, base, checks)
        self._logic(schema, base, checks)

        if not checks:
            return lambda v: True
        if len(checks) == 1:
            return checks[0]
        if len(checks) == 2:
            a, b = checks
            return lambda v: a(v) and b(v)
        return lambda v: all(c(v) for c in checks)

    def _numbers(self, s: dict[str, Any], checks: list[Check]) -> None:
        lo, hi = s.get("minimum"), s.get("maximum")
        xlo, xhi = s.get("exclusiveMinimum"), s.get("exclusiveMaximum")
        if lo is None and hi is None and xlo is None and xhi is None:
            return

        def check(v: Any) -> bool:
            if not _is_number(v):
                return True
            if lo is not None and v < lo:
                return False
            if hi is not None and v > hi:
                return False
            if xlo is not None and v <= xlo:
                return False
            return not (xhi is not None and v >= xhi)

        checks.append(check)

    def _strings(self, s: dict[str, Any], checks: list[Check]) -> None:
        lo, hi, pat = s.get("minLength"), s.get("maxLength"), s.get("pattern")
        if lo is None and hi is None and pat is None:
            return
        rx = re.compile(pat) if pat is not None else None

        def check(v: Any) -> bool:
            if not isinstance(v, str):
                return True
            if lo is not None and len(v) < lo:
                return False
            if hi is not None and len(v) > hi:
                return False
            return not (rx is not None and rx.search(v) is None)

        checks.append(check)

    def _objects(self, s: dict[str, Any], base: str, checks: list[Check]) -> None:
        keys = ("properties", "patternProperties", "additionalProperties", "required",
                "minProperties", "maxProperties", "propertyNames", "dependentRequired")
        if not any(k in s for k in keys):
            return
        props = {k: self.compile(v, base) for k, v in s.get("properties", {}).items()}
        patterns = [(re.compile(p), self.compile(v, base)) for p, v in s.get("patternProperties", {}).items()]
        additional_schema = s.get("additionalProperties", True)
        additional = None if additional_schema is True else self.compile(additional_schema, base)
        required = frozenset(s.get("required", ()))
        min_p, max_p = s.get("minProperties"), s.get("maxProperties")
        names = self.compile(s["propertyNames"], base) if "propertyNames" in s else None
        dep_req = {k: frozenset(v) for k, v in s.get("dependentRequired", {}).items()}
        simple = not patterns and additional is None

        def check(v: Any) -> bool:
            if not isinstance(v, dict):
                return True
            if required and not required <= v.keys():
                return False
            if min_p is not None and len(v) < min_p:
                return False
            if max_p is not None and len(v) > max_p:
                return False
            if simple:
                for k, item in v.items():
                    sub = props.get(k)
                    if sub is not None and not sub(item):
                        return False
            else:
                for k, item in v.items():
                    matched = False
                    sub = props.get(k)
                    if sub is not None:
                        matched = True
                        if not sub(item):
                            return False
                    for rx, psub in patterns:
                        if rx.search(k) is not None:
                            matched = True
                            if not psub(item):
                                return False
                    if not matched and additional is not None and not additional(item):
                        return False
            if names is not None and not all(names(k) for k in v):
                return False
            for k, needed in dep_req.items():
                if k in v and not needed <= v.keys():
                    return False
            return True

        checks.append(check)

    def _arrays(self, s: dict[str, Any], base: str, checks: list[Check]) -> None:
        if not any(k in s for k in ("items", "prefixItems", "minItems", "maxItems", "uniqueItems")):
            return
        unique = s.get("uniqueItems") is True
        prefix = [self.compile(x, base) for x in s.get("prefixItems", ())]
        items = self.compile(s["items"], base) if "items" in s else None
        lo, hi = s.get("minItems"), s.get("maxItems")
        n_prefix = len(prefix)

        def check(v: Any) -> bool:
            if not isinstance(v, list):
                return True
            if lo is not None and len(v) < lo:
                return False
            if hi is not None and len(v) > hi:
                return False
            for sub, item in zip(prefix, v, strict=False):
                if not sub(item):
                    return False
            if items is not None:
                for item in v[n_prefix:] if n_prefix else v:
                    if not items(item):
                        return False
            if unique and len(v) > 1:
                try:
                    return len({_freeze(x) for x in v}) == len(v)
                except TypeError:  # pragma: no cover - unhashable oddities
                    return all(not json_equal(a, b) for i, a in enumerate(v) for b in v[i + 1 :])
            return True

        checks.append(check)

    def _logic(self, s: dict[str, Any], base: str, checks: list[Check]) -> None:
        if "allOf" in s:
            subs = [self.compile(x, base) for x in s["allOf"]]
            checks.append(lambda v: all(c(v) for c in subs))
        if "anyOf" in s:
            any_subs = [self.compile(x, base) for x in s["anyOf"]]
            checks.append(lambda v: any(c(v) for c in any_subs))
        if "oneOf" in s:
            one_subs = [self.compile(x, base) for x in s["oneOf"]]
            checks.append(lambda v: sum(1 for c in one_subs if c(v)) == 1)
        if "not" in s:
            neg = self.compile(s["not"], base)
            checks.append(lambda v: not neg(v))
        if "if" in s:
            cond = self.compile(s["if"], base)
            then = self.compile(s.get("then", True), base)
            other = self.compile(s.get("else", True), base)
            checks.append(lambda v: then(v) if cond(v) else other(v))


_HANDLED = frozenset(
    [
        "$ref", "type", "enum", "const", "minimum", "maximum", "exclusiveMinimum",
        "exclusiveMaximum", "minLength", "maxLength", "pattern",
        "properties", "patternProperties", "additionalProperties", "required",
        "minProperties", "maxProperties", "propertyNames", "dependentRequired",
        "items", "prefixItems", "minItems", "maxItems", "uniqueItems", "allOf", "anyOf", "oneOf",
        "not", "if", "then", "else",
    ]
)


def compile_schema(schema: Any, base_uri: str = "", documents: dict[str, Any] | None = None) -> Check:
    """Compile ``schema`` (a document known as ``base_uri``) into a boolean checker.

    ``documents`` maps URIs to other schema documents that ``$ref`` may name.
    Raises :class:`Unsupported` for keywords outside the subset.
    """
    dialect = schema.get("$schema") if isinstance(schema, dict) else None
    if dialect not in (None, DRAFT_2020_12, DRAFT_2020_12 + "#"):
        raise Unsupported(f"dialect {dialect}")
    docs = dict(documents or {})
    docs.setdefault(base_uri, schema)
    return _Compiler(docs).compile(schema, base_uri)
