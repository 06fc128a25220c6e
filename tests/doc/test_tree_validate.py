"""The in-memory validator of the editor's live panel: same checks, located by node id."""

from __future__ import annotations

from pathlib import Path

from btstudio.bt import register_builtins
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import load_tree, loads_tree, read_tree, validate_tree
from btstudio.engine.node_types import make_registry
from btstudio.registry import NodeKind, NodeSpec, ParamSpec, ParamType, Registry
from btstudio.yamlio import LoadError, Problem

REGISTRY = make_registry()
ROOT = Path(__file__).resolve().parents[2]


def _mock(node_id: str, *statuses: str) -> NodeData:
    return NodeData(node_id, "Mock", params={"statuses": list(statuses or ("SUCCESS",))})


def test_valid_trees_have_no_problems() -> None:
    for path in [
        ROOT / "trees" / "example_patrol.yaml",
        *sorted((ROOT / "tests" / "data" / "trees").glob("valid_*.yaml")),
    ]:
        assert validate_tree(load_tree(path, REGISTRY), REGISTRY) == [], path


def test_problems_name_node_and_field() -> None:
    tree = TreeData(
        name="t",
        root=NodeData(
            "root",
            "Sequence",
            children=[
                NodeData("retry", "Retry", params={"attempts": 0}, children=[_mock("a")]),
                NodeData("a", "Mock", params={"statuses": ["SUCCESS"], "speed": 2}),
                NodeData("x y", "Sequense", children=[_mock("b")]),
                NodeData(
                    "pick", "RandomSelector", params={"weights": [1.0, 2.0]}, children=[_mock("c")]
                ),
                NodeData("deco", "Log"),
            ],
        ),
    )
    assert validate_tree(tree, REGISTRY, file="t.yaml") == [
        Problem("t.yaml", 0, 0, "'attempts' must be >= 1, got 0", "retry", "params.attempts"),
        Problem("t.yaml", 0, 0, "duplicate node id 'a'; used by another node", "a", "id"),
        Problem(
            "t.yaml",
            0,
            0,
            "unknown parameter 'speed' for Mock (expected: statuses, by)",
            "a",
            "params.speed",
        ),
        Problem(
            "t.yaml",
            0,
            0,
            "node id 'x y' is not valid: use letters, digits, '_', '.' or "
            "'-', starting with a letter or '_'",
            None,
            "id",
        ),
        Problem(
            "t.yaml", 0, 0, "unknown node type 'Sequense'; did you mean 'Sequence'?", None, "type"
        ),
        Problem(
            "t.yaml",
            0,
            0,
            "'weights' needs one entry per child (1), got 2",
            "pick",
            "params.weights",
        ),
        Problem("t.yaml", 0, 0, "Log takes exactly 1 child, has none", "deco", "children"),
    ]


def test_problem_text_for_in_memory_trees() -> None:
    tree = TreeData(name="t", root=NodeData("r", "Retry", children=[_mock("a")]))
    (problem,) = validate_tree(tree, REGISTRY)
    assert str(problem) == "<tree>:0:0: [node 'r'] missing required parameter 'attempts' (int)"
    assert problem.field == "params"


def test_tree_level_fields() -> None:
    tree = TreeData(name=" ", root=_mock("a"), steering={"calm": 3}, extras={"tool": 1})
    assert [(p.message, p.field) for p in validate_tree(tree, REGISTRY)] == [
        ("the tree needs a 'name' (text)", "name"),
        ("extra key 'tool' must start with 'x-'", "tool"),
        ("steering profile 'calm' must be a mapping", "steering"),
    ]


def test_breakpoint_condition_checked_in_memory() -> None:
    tree = TreeData(
        name="t",
        root=NodeData("bp", "Breakpoint", params={"condition": "agent =="}, children=[_mock("a")]),
    )
    (problem,) = validate_tree(tree, REGISTRY)
    assert (problem.node_id, problem.field) == ("bp", "params.condition")
    assert problem.message.startswith("condition 'agent ==': not a valid condition")


def test_same_checks_as_loading() -> None:
    path = ROOT / "tests" / "data" / "trees" / "bad_params.yaml"
    _, loaded = read_tree(path, REGISTRY)
    tree = TreeData(
        name="bad_params",
        root=NodeData(
            "root",
            "Cooldown",
            params={"period": -1},
            children=[NodeData("a", "Mock", params={"statuses": ["SUCCESS"], "by": "sometimes"})],
        ),
    )
    in_memory = validate_tree(tree, REGISTRY, file=str(path))
    assert [(p.message, p.node_id, p.field) for p in in_memory] == [
        (p.message, p.node_id, p.field) for p in loaded
    ]


def test_read_tree_returns_tree_and_problems_for_the_editor() -> None:
    path = ROOT / "tests" / "data" / "trees" / "bad_unknown_type.yaml"
    tree, problems = read_tree(path, REGISTRY)
    assert tree is not None and tree.root.type == "Sequense"
    assert [str(p) for p in problems] == [
        f"{path}:5:9: [node 'root'] unknown node type 'Sequense'; did you mean 'Sequence'?"
    ]
    tree, problems = read_tree(
        ROOT / "tests" / "data" / "trees" / "bad_missing_root.yaml", REGISTRY
    )
    assert tree is None and len(problems) == 1


def _swim_registry() -> Registry:
    registry = Registry()
    register_builtins(registry)
    registry.register(
        NodeSpec(
            "Swim",
            NodeKind.ACTION,
            "Test",
            "swims",
            params=(ParamSpec("profile", ParamType.PROFILE, "p", "school"),),
        )
    )
    return registry


def test_profile_params_must_name_a_defined_profile() -> None:
    registry = _swim_registry()
    source = (
        "btstudio: tree/1\nname: t\nroot:\n  id: root\n  type: Sequence\n  children:\n"
        "    - {id: a, type: Swim, params: {profile: cruise}}\n"
        "    - {id: b, type: Swim, params: {profile: school}}\n"
        "    - {id: c, type: Swim}\n"
        "    - {id: d, type: Swim, params: {profile: crusie}}\n"
        "steering:\n  cruise:\n    behaviours: [{type: wander}]\n"
    )
    try:
        loads_tree(source, registry, "t.yaml")
    except LoadError as exc:
        assert exc.lines() == [
            "t.yaml:10:45: [node 'd'] steering profile 'crusie' is not defined in the tree's "
            "'steering:' section nor built in; did you mean 'cruise'?"
        ]
    else:
        raise AssertionError("a typo in a profile name must not load")
    tree = TreeData(name="t", root=NodeData("a", "Swim", params={"profile": "nope"}))
    (problem,) = validate_tree(tree, registry)
    assert (problem.node_id, problem.field) == ("a", "params.profile")
    assert problem.message.startswith("steering profile 'nope' is not defined")
