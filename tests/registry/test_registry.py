"""Registry and spec behaviour: lookup, suggestions, arity, parameter checking."""

from __future__ import annotations

import pytest

from btstudio.bt import register_builtins
from btstudio.registry import (
    REQUIRED,
    Arity,
    NodeKind,
    NodeSpec,
    ParamError,
    ParamSpec,
    ParamType,
    Registry,
    UnknownNodeType,
)


@pytest.fixture()
def registry() -> Registry:
    reg = Registry()
    register_builtins(reg)
    return reg


def test_builtins_are_all_registered_with_their_kinds(registry: Registry) -> None:
    kinds = {spec.type_name: spec.kind for spec in registry}
    assert kinds == {
        "PrioritySelector": NodeKind.COMPOSITE,
        "Sequence": NodeKind.COMPOSITE,
        "Loop": NodeKind.COMPOSITE,
        "RandomSelector": NodeKind.COMPOSITE,
        "Concurrent": NodeKind.COMPOSITE,
        "ForceStatus": NodeKind.DECORATOR,
        "FailAsRunning": NodeKind.DECORATOR,
        "Retry": NodeKind.DECORATOR,
        "Cooldown": NodeKind.DECORATOR,
        "Limit": NodeKind.DECORATOR,
        "Breakpoint": NodeKind.DECORATOR,
        "Log": NodeKind.DECORATOR,
        "Inverter": NodeKind.DECORATOR,
        "Mock": NodeKind.ACTION,
        "SubTree": NodeKind.ACTION,
    }


def test_registering_twice_is_refused_unless_replacing(registry: Registry) -> None:
    spec = registry.get("Sequence")
    count = len(registry)
    with pytest.raises(ValueError, match="already registered"):
        registry.register(spec)
    registry.register(spec, replace=True)
    assert len(registry) == count and registry.names().count("Sequence") == 1


def test_unknown_type_raises_and_suggests(registry: Registry) -> None:
    with pytest.raises(UnknownNodeType):
        registry.get("Sequense")
    assert registry.suggest("Sequense") == "Sequence"
    assert registry.suggest("priorityselector") == "PrioritySelector"
    assert registry.suggest("Zebra") is None


def test_categories_group_and_sort(registry: Registry) -> None:
    cats = registry.categories()
    assert list(cats) == sorted(cats)
    assert [s.type_name for s in cats["Composites"]] == [
        "Concurrent",
        "Loop",
        "PrioritySelector",
        "RandomSelector",
        "Sequence",
    ]


def test_arity_by_kind() -> None:
    assert Arity.for_kind(NodeKind.COMPOSITE).accepts(5)
    assert not Arity.for_kind(NodeKind.COMPOSITE).accepts(0)
    assert Arity.for_kind(NodeKind.DECORATOR).describe() == "exactly 1 child"
    assert Arity.for_kind(NodeKind.ACTION).describe() == "no children"
    assert Arity(1, None).describe() == "1 or more children"


def test_check_params_merges_defaults_and_reports_problems(registry: Registry) -> None:
    spec = registry.get("PrioritySelector")
    values, problems = spec.check_params({})
    assert values == {"mode": "reevaluate", "every": 0.0} and problems == []
    _, problems = spec.check_params({"mode": "sideways", "speed": 3})
    assert problems == [
        ("mode", "'mode' must be one of reevaluate, resume, got 'sideways'"),
        ("speed", "unknown parameter 'speed' for PrioritySelector (expected: mode, every)"),
    ]
    _, problems = registry.get("Retry").check_params({})
    assert problems == [(None, "missing required parameter 'attempts' (int)")]


def test_cross_checks_run_with_child_count(registry: Registry) -> None:
    spec = registry.get("RandomSelector")
    _, problems = spec.check_params({"weights": [1, 2]}, child_count=3)
    assert problems == [("weights", "'weights' needs one entry per child (3), got 2")]
    _, problems = registry.get("Concurrent").check_params({"failure_threshold": 4}, 2)
    assert problems[0][0] == "failure_threshold"


@pytest.mark.parametrize(
    ("ptype", "value", "message"),
    [
        (ParamType.INT, 1.5, "'p' must be a whole number, got 1.5"),
        (ParamType.INT, True, "'p' must be a whole number, got True"),
        (ParamType.FLOAT, "x", "'p' must be a number, got 'x'"),
        (ParamType.DURATION, -1, "'p' must be >= 0, got -1"),
        (ParamType.BOOL, "yes", "'p' must be true or false, got 'yes'"),
        (ParamType.STATUS_LIST, [], "'p' must be a non-empty list of statuses"),
        (
            ParamType.STATUS_LIST,
            ["SUCCESS", "OK"],
            "'p' must be one of SUCCESS, RUNNING, FAILED, ERROR, got 'OK'",
        ),
        (ParamType.POINT, [1, 2], "'p' must be a point [x, y, z], got [1, 2]"),
        (
            ParamType.POINT,
            [10**400, 0, 0],
            "'p' must be within ±1e+09 (the limit of every parameter), got a number",
        ),
        (ParamType.POINT, [0.0, float("nan"), 0], "'p' must be a finite number, got nan"),
    ],
)
def test_param_type_errors(ptype: ParamType, value: object, message: str) -> None:
    with pytest.raises(ParamError) as info:
        ParamSpec("p", ptype, "doc").check(value)
    assert str(info.value) == message


def test_ranges_and_normalisation() -> None:
    spec = ParamSpec("w", ParamType.FLOAT, "doc", 1.0, 0.0, 2.0)
    assert spec.check(2) == 2.0 and isinstance(spec.check(2), float)
    with pytest.raises(ParamError, match=r"'w' must be 0 \.\. 2, got 3"):
        spec.check(3)
    with pytest.raises(ParamError, match="finite"):
        spec.check(float("nan"))
    assert ParamSpec("o", ParamType.INT, "doc", None, 1).check(None) is None
    assert ParamSpec("r", ParamType.INT, "doc").default is REQUIRED


def test_spec_manifest_is_json_friendly(registry: Registry) -> None:
    manifest = registry.get("Cooldown").to_dict()
    assert manifest["children"] == {"min": 1, "max": 1}
    assert manifest["params"] == [
        {"name": "period", "type": "duration", "doc": "seconds of simulation time"}
    ]
    leaf = NodeSpec("X", NodeKind.CONDITION, "C", "doc")
    assert leaf.to_dict()["children"] == {"min": 0, "max": 0}


def test_huge_integers_are_refused_not_crashed() -> None:
    spec = ParamSpec("n", ParamType.INT, "doc", 1, 1, 100)
    with pytest.raises(ParamError, match="'n' must be 1 .. 100, got a number"):
        spec.check(10**400)
    with pytest.raises(ParamError, match="must be within ±1e[+]09 .the limit of every parameter"):
        ParamSpec("f", ParamType.FLOAT, "doc", 1.0).check(10**400)
    assert ParamSpec("d", ParamType.DURATION, "doc").check(5) == 5.0
