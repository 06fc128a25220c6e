"""The JSON Schema of ``scenario/1`` files, generated from the loader's own tables (keys,
metrics, comparators, event types), so ordinary YAML editors validate and complete
scenario files; ``btstudio schema --scenario`` prints it. The loader stays the authority
(it also checks species names, files and windows against the run)."""

from __future__ import annotations

from typing import Any

from btstudio.engine.user_events import EVENT_TYPES
from btstudio.scenario.metrics import METRICS
from btstudio.scenario.scenario_file import (
    COMPARATORS,
    FORMAT_TAG,
    MAX_SECONDS,
    MAX_SEEDS,
    NEED_NAMES,
)
from btstudio.sim.food import FOOD_KINDS

_NUMBER = {"type": "number"}
_SECONDS = {"type": "number", "minimum": 0, "maximum": MAX_SECONDS}


def _event() -> dict[str, Any]:
    """One user event (the events-file format, :mod:`btstudio.engine.user_events`)."""
    return {
        "type": "object",
        "required": ["time", "type", "point"],
        "properties": {
            "time": _SECONDS,
            "type": {"enum": list(EVENT_TYPES)},
            "point": {"type": "array", "items": _NUMBER, "minItems": 3, "maxItems": 3},
            "strength": {"type": "number", "exclusiveMinimum": 0},
            "count": {"type": "integer", "minimum": 1, "maximum": 1000},
            "kind": {"enum": list(FOOD_KINDS)},
        },
        "additionalProperties": False,
    }


def scenario_schema() -> dict[str, Any]:
    """The schema as plain data (draft 2020-12)."""
    expectation: dict[str, Any] = {
        "type": "object",
        "required": ["metric"],
        "properties": {
            "name": {"type": "string"},
            "species": {"type": "string"},
            "all": {"const": True},
            "metric": {
                "enum": list(METRICS),
                "description": "; ".join(f"{m.name}: {m.doc}" for m in METRICS.values()),
            },
            "branch": {"type": "string"},
            **{op: _NUMBER for op in COMPARATORS},
            "from": _SECONDS,
            "to": _SECONDS,
            "by": _SECONDS,
            "after_event": {"enum": list(EVENT_TYPES)},
            "within": _SECONDS,
        },
        "patternProperties": {"^x-": {}},
        "additionalProperties": False,
        "oneOf": [{"required": [op]} for op in COMPARATORS],
    }
    needs = {
        "type": "object",
        "additionalProperties": {
            "type": "object",
            "properties": {n: {"type": "number", "minimum": 0, "maximum": 1} for n in NEED_NAMES},
            "additionalProperties": False,
        },
    }
    return {
        "$schema": "https://json-schema.org/draft/2020-12/schema",
        "title": "btstudio scenario file",
        "type": "object",
        "required": ["btstudio", "name", "expect"],
        "properties": {
            "btstudio": {"const": FORMAT_TAG},
            "name": {"type": "string", "minLength": 1},
            "description": {"type": "string"},
            "aquarium": {"type": "string"},
            "fish": {"type": "object", "additionalProperties": {"type": "integer", "minimum": 0}},
            "trees": {"type": "object", "additionalProperties": {"type": "string"}},
            "start_hour": {"type": "number", "minimum": 0, "maximum": 24},
            "needs": needs,
            "seconds": {"type": "number", "exclusiveMinimum": 0, "maximum": MAX_SECONDS},
            "seeds": {
                "oneOf": [
                    {"type": "integer", "minimum": 1, "maximum": MAX_SEEDS},
                    {
                        "type": "array",
                        "items": {"type": "integer", "minimum": 0},
                        "minItems": 1,
                        "maxItems": MAX_SEEDS,
                    },
                ]
            },
            "events": {"type": "array", "items": _event()},
            "expect": {"type": "array", "minItems": 1, "items": expectation},
        },
        "patternProperties": {"^x-": {}},
        "additionalProperties": False,
    }
