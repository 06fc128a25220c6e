"""JSON Schema (draft 2020-12) of tree files, generated from a node registry.

Ordinary YAML editors (e.g. VS Code with the YAML extension) use it to validate and
complete tree files: node types with their one-line docs, each type's parameters with
type, range, choices, default and doc, and the arity rules. Relations the schema cannot
express (e.g. ``weights`` needing one entry per child) are left to ``btstudio validate``.

Editors that read ``markdownDescription`` (VS Code) show each type's and parameter's
docs on hover. To use it, map the schema to ``trees/*.yaml`` in the editor's YAML
settings, or put ``# yaml-language-server: $schema=<path to tree_schema.json>`` at the top
of a file.

The copy for the default registry ships as ``tree_schema.json`` next to this module;
a test keeps it equal to the generated one. Regenerate it with
``btstudio schema > btstudio/doc/tree_schema.json``.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from btstudio.doc.tree_data import FORMAT_TAG
from btstudio.registry import NodeKind, NodeSpec, ParamSpec, ParamType, Registry
from btstudio.registry.params import STATUS_NAMES

SCHEMA_PATH = Path(__file__).with_name("tree_schema.json")
SCHEMA_ID = "urn:btstudio:schema:tree-1"

_ID_REGEX = "^[A-Za-z_][A-Za-z0-9_.-]*$"
_EXTRA = "^x-"


def _number_range(spec: ParamSpec, out: dict[str, Any]) -> dict[str, Any]:
    low = spec.minimum
    if spec.type is ParamType.DURATION and low is None:
        low = 0.0
    if low is not None:
        out["minimum"] = low
    if spec.maximum is not None:
        out["maximum"] = spec.maximum
    return out


def _value_schema(spec: ParamSpec) -> dict[str, Any]:
    """The schema of one parameter value (without doc and default)."""
    t = spec.type
    if t is ParamType.BOOL:
        return {"type": "boolean"}
    if t is ParamType.INT:
        return _number_range(spec, {"type": "integer"})
    if t in (ParamType.FLOAT, ParamType.DURATION):
        return _number_range(spec, {"type": "number"})
    if t is ParamType.STRING:
        return {"type": "string"}
    if t in (ParamType.PROFILE, ParamType.EXPRESSION):
        return {"type": "string", "pattern": "\\S"}
    if t is ParamType.ENUM:
        return {"enum": list(spec.choices or ())}
    if t is ParamType.STATUS:
        return {"enum": list(spec.choices or STATUS_NAMES)}
    if t is ParamType.STATUS_LIST:
        statuses = list(spec.choices or STATUS_NAMES)
        return {"type": "array", "minItems": 1, "items": {"enum": statuses}}
    if t is ParamType.FLOAT_LIST:
        return {"type": "array", "items": _number_range(spec, {"type": "number"})}
    if t is ParamType.POINT:
        return {"type": "array", "minItems": 3, "maxItems": 3, "items": {"type": "number"}}
    return {}  # pragma: no cover - every ParamType is handled above


def param_schema(spec: ParamSpec) -> dict[str, Any]:
    """Schema of one parameter, with its doc and default for editor tooltips."""
    schema = _value_schema(spec)
    if spec.default is None:
        schema = {"anyOf": [schema, {"type": "null"}]}
    schema["description"] = spec.doc
    details = [f"`{spec.type.value}`"]
    if spec.required:
        details.append("required")
    else:
        schema["default"] = spec.default
        details.append(f"default `{json.dumps(spec.default)}`")
    if spec.describe_range():
        details.append(f"range {spec.describe_range()}")
    if spec.choices:
        details.append("one of " + ", ".join(f"`{c}`" for c in spec.choices))
    schema["markdownDescription"] = f"{spec.doc} ({'; '.join(details)})"
    return schema


def node_type_schema(spec: NodeSpec) -> dict[str, Any]:
    """What a node of type ``spec`` must look like beyond the common node shape."""
    params: dict[str, Any] = {
        "type": "object",
        "properties": {p.name: param_schema(p) for p in spec.params},
        "additionalProperties": False,
    }
    required_params = [p.name for p in spec.params if p.required]
    out: dict[str, Any] = {"description": spec.doc, "properties": {"params": params}}
    if required_params:
        params["required"] = required_params
        out["required"] = ["params"]
    else:
        params["type"] = ["object", "null"]
    arity = spec.children
    children: dict[str, Any] = {"type": "array", "minItems": arity.minimum}
    if arity.maximum is not None:
        children["maxItems"] = arity.maximum
    if arity.minimum > 0:
        out.setdefault("required", []).append("children")
    else:
        children["type"] = ["array", "null"]
    out["properties"]["children"] = children
    return out


def _kind_label(kind: NodeKind) -> str:
    return kind.value


def _type_markdown(spec: NodeSpec) -> str:
    """Hover text for editors: type, kind, category, children, doc and description."""
    head = (
        f"**{spec.type_name}** - {_kind_label(spec.kind)}, {spec.category}, "
        f"{spec.children.describe()}"
    )
    parts = [head, spec.doc]
    if spec.description:
        parts.append(spec.description)
    return "\n\n".join(parts)


def tree_schema(registry: Registry) -> dict[str, Any]:
    """The JSON Schema of tree files whose nodes use ``registry``'s types."""
    specs = list(registry)
    per_type = [
        {
            "if": {"properties": {"type": {"const": s.type_name}}, "required": ["type"]},
            "then": {"$ref": f"#/$defs/types/{s.type_name}"},
        }
        for s in specs
    ]
    node = {
        "type": "object",
        "description": "A node: a unique id, a registered type, its params and children.",
        "required": ["id", "type"],
        "properties": {
            "id": {
                "type": "string",
                "pattern": _ID_REGEX,
                "description": "unique in the file; breakpoints, traces and logs use it",
            },
            "type": {
                "anyOf": [
                    {
                        "const": s.type_name,
                        "description": f"{_kind_label(s.kind)}: {s.doc}",
                        "markdownDescription": _type_markdown(s),
                    }
                    for s in specs
                ],
                "description": "a registered node type",
            },
            "name": {"type": "string", "description": "display name (defaults to the id)"},
            "params": {"type": ["object", "null"], "description": "the type's parameters"},
            "ui": {
                "type": ["object", "null"],
                "description": "the editor's data: position, collapsed, comment",
            },
            "children": {
                "type": ["array", "null"],
                "items": {"$ref": "#/$defs/node"},
                "description": "composites: 1 or more; decorators: exactly 1; leaves: none",
            },
        },
        "patternProperties": {_EXTRA: {"description": "custom data, kept verbatim"}},
        "additionalProperties": False,
        "allOf": per_type,
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "$id": SCHEMA_ID,
        "$comment": "Generated from the node registry by `btstudio schema`; do not edit.",
        "title": f"btstudio behaviour tree ({FORMAT_TAG})",
        "description": "A btstudio behaviour-tree file (FORMATS.md section 1).",
        "type": "object",
        "required": ["btstudio", "name", "root"],
        "properties": {
            "btstudio": {"const": FORMAT_TAG, "description": "format tag and version"},
            "name": {"type": "string", "minLength": 1, "description": "the tree's name"},
            "description": {"type": ["string", "null"], "description": "free text"},
            "root": {"$ref": "#/$defs/node"},
            "steering": {
                "type": ["object", "null"],
                "additionalProperties": {"type": "object"},
                "description": "steering profiles: name -> profile settings",
            },
        },
        "patternProperties": {_EXTRA: {"description": "custom data, kept verbatim"}},
        "additionalProperties": False,
        "$defs": {"node": node, "types": {s.type_name: node_type_schema(s) for s in specs}},
    }


def schema_text(schema: dict[str, Any]) -> str:
    """The schema as written to the package file and by ``btstudio schema``."""
    return json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def shipped_tree_schema() -> dict[str, Any]:
    """The schema shipped in the package (for the default registry)."""
    result: dict[str, Any] = json.loads(SCHEMA_PATH.read_text(encoding="utf-8"))
    return result
