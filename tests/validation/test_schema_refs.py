"""``validate --schema S.json`` where S has a ``$ref`` that cannot be resolved: a clear error
(exit 1), never a traceback; p2cfg never fetches a schema over the network."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from click.testing import CliRunner

from p2cfg.cli import cli

HINT = ("  hint: p2cfg resolves $ref only within the schema and to *.json schemas in the same "
        "directory (never over the network)\n")


@pytest.mark.parametrize("ref,what", [
    ("https://example.com/x.json", "'https://example.com/x.json' is not a schema p2cfg can load"),
    ("missing.json", "'missing.json' is not a schema p2cfg can load"),
    ("#/$defs/x", "the pointer '/$defs/x' names nothing in the schema"),
])
def test_unresolvable_ref_is_a_clear_error(tmp_path: Path, ref: str, what: str) -> None:
    schema = tmp_path / "s.json"
    schema.write_text(json.dumps({"$schema": "https://json-schema.org/draft/2020-12/schema",
                                  "properties": {"a": {"$ref": ref}}}))
    data = tmp_path / "d.yaml"
    data.write_text("a: 1\n")
    r = CliRunner().invoke(cli, ["validate", "--schema", str(schema), str(data)])
    assert r.exit_code == 1
    assert r.stdout == ""
    assert r.stderr == f"p2cfg: error: schema {schema}: cannot resolve $ref: {what}\n" + HINT
    j = CliRunner().invoke(cli, ["validate", "--schema", str(schema), str(data), "-o", "json"])
    assert json.loads(j.stdout)["error"]["code"] == "schema-error"
