"""Loading JSON Schemas, locally, and checking documents against them.

A :class:`Schema` holds one schema document plus every other schema document
it may ``$ref`` (all ``*.json`` next to it), a compiled fast checker
(:mod:`p2cfg.validation.fast`) and, built only when needed, a full jsonschema
validator with a ``referencing.Registry`` (no network).  jsonschema is
imported only when a document fails the fast check, when the schema uses
keywords outside the fast subset, or when a user schema is checked against
the metaschema -- so validating valid files never pays for it.
"""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

from p2cfg.errors import SchemaError
from p2cfg.memo import once
from p2cfg.validation import fast

KIND_RE = re.compile(r"[a-z][a-z0-9-]{0,63}\Z")


def _load_json(path: Path) -> Any:
    try:
        with open(path, "rb") as fh:
            return json.loads(fh.read())
    except FileNotFoundError as exc:
        raise SchemaError(f"schema not found: {path}") from exc
    except OSError as exc:
        raise SchemaError(f"cannot read schema {path}: {exc.strerror or exc}") from exc
    except ValueError as exc:
        raise SchemaError(f"schema {path} is not valid JSON: {exc}") from exc
    except RecursionError as exc:
        raise SchemaError(f"schema {path} is nested too deeply to read") from exc


def validator_class(base: Any = None) -> Any:
    """``base`` (Draft 2020-12 by default) with JSON Schema's "number" type made finite: NaN
    and the infinities (YAML's ``.nan``, ``.inf``) fail ``type: number`` in every schema, as
    they do in the fast checker (:mod:`p2cfg.validation.fast`)."""
    import jsonschema

    return _finite(base or jsonschema.Draft202012Validator)


@once()
def _finite(base: Any) -> Any:
    import math

    import jsonschema

    def number(checker: Any, v: Any) -> bool:
        return bool(base.TYPE_CHECKER.is_type(v, "number")) and not (
            isinstance(v, float) and not math.isfinite(v))

    return jsonschema.validators.extend(base, type_checker=base.TYPE_CHECKER.redefine("number", number))


class Schema:
    """A loaded schema: fast boolean check, full jsonschema errors on demand."""

    def __init__(self, path: Path, *, check_metaschema: bool = False) -> None:
        self.path = Path(path)
        self.uri = self.path.resolve().as_uri()
        self.document = _load_json(self.path)
        if not isinstance(self.document, (dict, bool)):
            raise SchemaError(f"schema {path} must be a JSON object")
        self._documents: dict[str, Any] | None = None
        self._validator: Any = None
        if check_metaschema:
            self.check_metaschema()
        try:
            self.fast: fast.Check | None = fast.compile_schema(self.document, self.uri, self.documents())
        except fast.Unsupported:
            self.fast = None
        except RecursionError as exc:
            raise SchemaError(f"schema {path} is nested too deeply to use") from exc
        except (re.error, KeyError, TypeError, ValueError, IndexError) as exc:
            if check_metaschema:
                raise SchemaError(f"schema {path} cannot be used: {exc}") from exc
            self.fast = None

    # -- documents and registry --

    def documents(self) -> dict[str, Any]:
        """URI -> schema document for this schema and its neighbours (for ``$ref``)."""
        if self._documents is None:
            docs: dict[str, Any] = {self.uri: self.document}
            for other in sorted(self.path.resolve().parent.glob("*.json")):
                uri = other.as_uri()
                if uri in docs:
                    continue
                try:
                    with open(other, "rb") as fh:
                        docs[uri] = json.loads(fh.read())
                except (OSError, ValueError, RecursionError):
                    continue
            for uri, doc in list(docs.items()):
                if isinstance(doc, dict) and isinstance(doc.get("$id"), str):
                    docs.setdefault(doc["$id"].rstrip("#"), doc)
                docs.setdefault(uri.rsplit("/", 1)[-1], doc)
            self._documents = docs
        return self._documents

    def validator(self) -> Any:
        """A full jsonschema validator (Draft 2020-12 unless ``$schema`` says otherwise)."""
        if self._validator is None:
            import jsonschema
            from referencing import Registry, Resource
            from referencing.jsonschema import DRAFT202012

            resources = []
            for uri, doc in self.documents().items():
                resources.append((uri, Resource.from_contents(doc, default_specification=DRAFT202012)))
            registry: Any = Registry().with_resources(resources)
            cls = validator_class(jsonschema.validators.validator_for(
                self.document, default=jsonschema.Draft202012Validator))
            document = self.document
            if isinstance(document, dict) and "$id" not in document:
                document = dict(document, **{"$id": self.uri})
            self._validator = cls(document, registry=registry, format_checker=cls.FORMAT_CHECKER)
        return self._validator

    def check_metaschema(self) -> None:
        import jsonschema

        cls = jsonschema.validators.validator_for(self.document, default=jsonschema.Draft202012Validator)
        try:
            cls.check_schema(self.document)
        except RecursionError as exc:
            raise SchemaError(f"schema {self.path} is nested too deeply to use") from exc
        except jsonschema.exceptions.SchemaError as exc:
            where = "/".join(str(p) for p in exc.absolute_path) or "(root)"
            raise SchemaError(f"{self.path} is not a valid JSON Schema at {where}: {exc.message}") from exc

    # -- checking --

    def is_valid(self, instance: Any) -> bool:
        if self.fast is not None:
            return self.fast(instance)
        from referencing.exceptions import Unresolvable

        try:
            return bool(self.validator().is_valid(instance))
        except Unresolvable as exc:
            raise self._unresolvable(exc) from exc

    def iter_errors(self, instance: Any) -> list[Any]:
        from referencing.exceptions import Unresolvable

        try:
            return list(self.validator().iter_errors(instance))
        except Unresolvable as exc:
            raise self._unresolvable(exc) from exc

    def _unresolvable(self, exc: Exception) -> SchemaError:
        from referencing.exceptions import PointerToNowhere

        ref = getattr(exc, "ref", None) or str(exc)
        if isinstance(exc, PointerToNowhere) or isinstance(getattr(exc, "_wrapped", None), PointerToNowhere):
            what = f"the pointer {ref!r} names nothing in the schema"
        else:
            what = f"{ref!r} is not a schema p2cfg can load"
        return SchemaError(
            f"schema {self.path}: cannot resolve $ref: {what}",
            hint="p2cfg resolves $ref only within the schema and to *.json schemas in the same "
            "directory (never over the network)",
        )

    # -- looking things up in the schema (for messages and editing) --

    def resolve(self, node: Any, base: str | None = None) -> tuple[Any, str]:
        """Follow ``$ref`` chains (local or to a neighbour) to a concrete subschema."""
        from urllib.parse import urldefrag, urljoin

        base = base or self.uri
        seen = 0
        while isinstance(node, dict) and "$ref" in node and seen < 50:
            seen += 1
            url, fragment = urldefrag(urljoin(base, node["$ref"]))
            doc = self.documents().get(url or base)
            if doc is None:
                break
            base = url or base
            try:
                target = fast._pointer(doc, fragment)
            except (fast.Unsupported, KeyError, IndexError, ValueError):
                break
            merged = {k: v for k, v in node.items() if k != "$ref"}
            if isinstance(target, dict):
                node = {**target, **merged} if merged else target
            else:
                node = target
        return node, base

    def subschema(self, path: tuple[Any, ...]) -> Any:
        """The schema that applies at ``path`` (via properties, patternProperties,
        additionalProperties, items, allOf branches); None if unknown."""
        node, base = self.resolve(self.document)
        for elem in path:
            node, base = self.resolve(node, base)
            if not isinstance(node, dict):
                return None
            nxt = _child(node, elem)
            if nxt is None:
                for branch in node.get("allOf", ()):
                    branch, _ = self.resolve(branch, base)
                    if isinstance(branch, dict):
                        nxt = _child(branch, elem)
                        if nxt is not None:
                            break
            if nxt is None:
                return None
            node = nxt
        node, _ = self.resolve(node, base)
        return node

    def known_keys(self, path: tuple[Any, ...]) -> list[str]:
        """The property names the schema names at ``path`` (for "did you mean")."""
        node = self.subschema(path)
        keys: list[str] = []
        if isinstance(node, dict):
            keys.extend(node.get("properties", {}))
            for branch in node.get("allOf", ()):
                branch, _ = self.resolve(branch)
                if isinstance(branch, dict):
                    keys.extend(branch.get("properties", {}))
        return keys


def _child(node: dict[str, Any], elem: Any) -> Any:
    if isinstance(elem, int):
        items = node.get("items")
        prefix = node.get("prefixItems")
        if isinstance(prefix, list) and elem < len(prefix):
            return prefix[elem]
        return items
    props = node.get("properties", {})
    if elem in props:
        return props[elem]
    for pattern, sub in node.get("patternProperties", {}).items():
        try:
            if re.search(pattern, elem):
                return sub
        except re.error:
            continue
    extra = node.get("additionalProperties")
    if isinstance(extra, dict):
        return extra
    return None


def schemas_dir() -> Path:
    from p2cfg.resources import schemas_dir as _sd

    return _sd()


@once(maxsize=32)
def _schema_for_path(path: str, check: bool) -> Schema:
    return Schema(Path(path), check_metaschema=check)


def schema_for_kind(kind: str, directory: Path | None = None) -> Schema:
    """The shipped schema ``schemas/<kind>.schema.json`` (cached per process)."""
    if not KIND_RE.match(kind):
        raise SchemaError(f"{kind!r} is not a kind name")
    base = directory if directory is not None else schemas_dir()
    path = base / f"{kind}.schema.json"
    if not path.is_file():
        raise SchemaError(f"no schema for kind {kind!r} ({path} does not exist)")
    return _schema_for_path(str(path), False)


def schema_from_file(path: str | Path) -> Schema:
    """A user-given schema, checked against its metaschema first."""
    return _schema_for_path(str(Path(path).resolve()), True)


def known_kinds(directory: Path | None = None) -> list[str]:
    base = directory if directory is not None else schemas_dir()
    try:
        return sorted(p.name[: -len(".schema.json")] for p in base.glob("*.schema.json"))
    except OSError:
        return []
