"""The JSON Schema: shipped copy is current, accepts valid files, rejects broken ones."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import jsonschema
import pytest

from btstudio.doc.tree_file import SCHEMA_PATH, schema_text, shipped_tree_schema, tree_schema
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import load_located, loads_located

REGISTRY = make_registry()
ROOT = Path(__file__).resolve().parents[2]
DATA = ROOT / "tests" / "data" / "trees"
# Every tree the project ships, plus the hand-written valid test files.
VALID = [*sorted((ROOT / "trees").glob("*.yaml")), *sorted(DATA.glob("valid_*.yaml"))]
# Broken files the schema can see (duplicate ids and cross-checks need `btstudio validate`).
BROKEN = [
    "bad_unknown_type",
    "bad_arity",
    "bad_params",
    "bad_unknown_key",
    "bad_version",
    "bad_missing_root",
    "bad_id",
]


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft202012Validator:
    schema = tree_schema(REGISTRY)
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


def _errors(validator: jsonschema.Draft202012Validator, data: Any) -> list[str]:
    return sorted(e.message for e in validator.iter_errors(data))


def test_shipped_schema_is_the_generated_one() -> None:
    generated = tree_schema(REGISTRY)
    assert SCHEMA_PATH.read_text(encoding="utf-8") == schema_text(generated), (
        "the node registry changed: refresh the shipped schema with "
        "`btstudio schema --output btstudio/doc/tree_schema.json`"
    )
    assert shipped_tree_schema() == generated


def test_schema_text_is_sorted_and_indented() -> None:
    text = schema_text(tree_schema(REGISTRY))
    assert text.startswith('{\n  "$comment": "Generated from the node registry')
    assert text.endswith("}\n")


def test_every_registered_type_has_a_definition() -> None:
    schema = tree_schema(REGISTRY)
    assert sorted(schema["$defs"]["types"]) == sorted(REGISTRY.names())
    retry = schema["$defs"]["types"]["Retry"]
    assert retry["required"] == ["params", "children"]
    assert retry["properties"]["children"] == {"type": "array", "minItems": 1, "maxItems": 1}
    assert retry["properties"]["params"]["properties"]["attempts"] == {
        "type": "integer",
        "minimum": 1,
        "description": "failures allowed in total",
        "markdownDescription": "failures allowed in total (`int`; required; range >= 1)",
    }


@pytest.mark.parametrize("path", VALID, ids=lambda p: p.name)
def test_schema_accepts_valid_files(validator: jsonschema.Draft202012Validator, path: Path) -> None:
    assert _errors(validator, load_located(path).data) == []


@pytest.mark.parametrize("name", BROKEN)
def test_schema_rejects_broken_files(validator: jsonschema.Draft202012Validator, name: str) -> None:
    assert _errors(validator, load_located(DATA / f"{name}.yaml").data) != []


@pytest.mark.parametrize(
    ("node", "expected"),
    [
        (
            "{id: a, type: Loop, params: {count: null}, children: [{id: b, type: Mock, "
            "params: {statuses: [SUCCESS]}}]}",
            [],
        ),
        ("{id: a, type: Mock, params: {statuses: [SUCCESS]}, x-anything: [1], ui: {x: 1}}", []),
        (
            "{id: a, type: Mock, params: {statuses: [MAYBE]}}",
            ["'MAYBE' is not one of ['SUCCESS', 'RUNNING', 'FAILED', 'ERROR']"],
        ),
        ("{id: a, type: Mock}", ["'params' is a required property"]),
        (
            "{id: a, type: Mock, params: {statuses: [SUCCESS]}, children: [{id: b, type: Mock, "
            "params: {statuses: [SUCCESS]}}]}",
            [
                "[{'id': 'b', 'type': 'Mock', 'params': {'statuses': ['SUCCESS']}}] is expected "
                "to be empty"
            ],
        ),
        (
            "{id: a, type: Cooldown, params: {period: -1}, children: [{id: b, type: Mock, "
            "params: {statuses: [SUCCESS]}}]}",
            ["-1 is less than the minimum of 0.0"],
        ),
    ],
)
def test_schema_checks_nodes(
    validator: jsonschema.Draft202012Validator, node: str, expected: list[str]
) -> None:
    data = loads_located(f"btstudio: tree/1\nname: t\nroot: {node}\n").data
    assert _errors(validator, data) == expected
