"""Leaves: vectorised and per-agent hooks, error isolation, registration, Mock."""

from __future__ import annotations

import numpy as np
from bt_support import M, N, build, make_registry, trace

from btstudio.bt import (
    AgentLeaf,
    BuildError,
    Leaf,
    StateField,
    Status,
    Tree,
    TreeRunner,
    condition,
    leaf_spec,
    register_leaf,
)
from btstudio.registry import NodeKind, ParamSpec, ParamType


class World:
    def __init__(self, hunger: list[float]) -> None:
        self.hunger = np.asarray(hunger)
        self.calls: list[tuple[str, list[int]]] = []


@condition(
    "IsHungry",
    "Fish/Needs",
    "Hunger above a threshold.",
    params=(ParamSpec("threshold", ParamType.FLOAT, "level", 0.5, 0.0, 1.0),),
)
def is_hungry(ctx, agents, params):  # type: ignore[no-untyped-def]
    return ctx.world.hunger[agents] > params["threshold"]


@leaf_spec("Fragile", NodeKind.ACTION, "Test", "Raises for agents with hunger < 0.")
class Fragile(Leaf):
    def on_start(self, ctx, agents):  # type: ignore[no-untyped-def]
        ctx.world.calls.append(("start", agents.tolist()))

    def update(self, ctx, agents):  # type: ignore[no-untyped-def]
        if (ctx.world.hunger[agents] < 0).any():
            raise ValueError("negative hunger")
        ctx.world.calls.append(("update", agents.tolist()))
        return Status.RUNNING

    def on_stop(self, ctx, agents):  # type: ignore[no-untyped-def]
        ctx.world.calls.append(("stop", agents.tolist()))


@leaf_spec("Counter", NodeKind.ACTION, "Test", "Per-agent leaf: succeeds on its 2nd tick.")
class Counter(AgentLeaf):
    STATE = (StateField("n", np.int64, 0),)

    def start(self, ctx, agent):  # type: ignore[no-untyped-def]
        ctx.world.calls.append(("start", [agent]))
        self.memory(ctx)["n"][agent] = 0

    def tick(self, ctx, agent):  # type: ignore[no-untyped-def]
        if ctx.world.hunger[agent] < 0:
            raise RuntimeError("bad fish")
        n = self.memory(ctx)["n"]
        n[agent] += 1
        return Status.SUCCESS if n[agent] >= 2 else Status.RUNNING

    def stop(self, ctx, agent):  # type: ignore[no-untyped-def]
        ctx.world.calls.append(("stop", [agent]))


def _registry():  # type: ignore[no-untyped-def]
    registry = make_registry()
    for leaf in (is_hungry, Fragile, Counter):
        register_leaf(registry, leaf)
    return registry


def test_condition_is_one_vectorised_comparison() -> None:
    registry = _registry()
    tree = Tree.build(N("h", "IsHungry", threshold=0.6), registry)
    runner = TreeRunner(tree, 4, world=World([0.1, 0.7, 0.6, 0.9]))
    assert runner.tick().statuses.tolist() == [
        Status.FAILED,
        Status.SUCCESS,
        Status.FAILED,
        Status.SUCCESS,
    ]
    spec = registry.get("IsHungry")
    assert spec.kind is NodeKind.CONDITION and spec.category == "Fish/Needs"
    assert spec.extra["world_free"] is False


def test_vectorised_exception_gives_error_only_to_failing_agents() -> None:
    world = World([0.5, -1.0, 0.5])
    runner = TreeRunner(Tree.build(N("f", "Fragile"), _registry()), 3, world=world)
    summary = runner.tick()
    assert summary.statuses.tolist() == [Status.RUNNING, Status.ERROR, Status.RUNNING]
    # batch failed, then retried one agent at a time; agent 1 is stopped after ERROR
    assert world.calls == [("start", [0, 1, 2]), ("update", [0]), ("update", [2]), ("stop", [1])]
    [error] = runner.ctx.errors
    assert (error.tick, error.node_id, error.agent, error.hook) == (1, "f", 1, "update")
    assert error.message.startswith("ValueError: negative hunger")
    # the run goes on
    assert runner.tick().statuses.tolist() == [Status.RUNNING, Status.ERROR, Status.RUNNING]


def test_per_agent_leaf_hooks_and_isolation() -> None:
    world = World([0.5, -1.0])
    runner = TreeRunner(Tree.build(N("c", "Counter"), _registry()), 2, world=world)
    assert runner.tick().statuses.tolist() == [Status.RUNNING, Status.ERROR]
    assert runner.tick().statuses.tolist() == [Status.SUCCESS, Status.ERROR]
    assert world.calls == [
        ("start", [0]),
        ("start", [1]),
        ("stop", [1]),
        ("start", [1]),
        ("stop", [0]),
        ("stop", [1]),
    ]
    assert [e.agent for e in runner.ctx.errors] == [1, 1]


def test_world_free_only_replaces_world_leaves_with_failed() -> None:
    registry = _registry()
    root = N("s", "PrioritySelector", N("h", "IsHungry"), M("m", "SUCCESS"))
    tree = Tree.build(root, registry, world_free_only=True)
    assert trace(tree, 1) == [
        ("SUCCESS", [("s", "SUCCESS"), ("h", "FAILED"), ("m", "SUCCESS")], [])
    ]
    assert registry.get("Mock").extra["world_free"] is True


def test_build_reports_unknown_types_bad_params_and_arity_by_node_id() -> None:
    registry = make_registry()
    try:
        Tree.build(
            N(
                "root",
                "Sequence",
                N("x", "Sequenz"),
                N("r", "Retry", M("m", "SUCCESS")),
                N("b", "Breakpoint", M("n", "SUCCESS"), condition="__import__('os')"),
            ),
            registry,
        )
    except BuildError as exc:
        assert [str(p) for p in exc.problems] == [
            "node 'x': unknown node type 'Sequenz' (did you mean 'Sequence'?)",
            "node 'r': missing required parameter 'attempts' (int)",
            "node 'b': condition \"__import__('os')\": function calls are not allowed in a "
            "condition (at column 1)",
        ]
    else:  # pragma: no cover
        raise AssertionError("expected BuildError")


def test_nodes_keep_ids_and_names_and_params_are_normalised() -> None:
    tree = build(N("root", "Cooldown", M("m", "SUCCESS"), period=2))
    assert tree.ids == ["root", "m"]
    assert tree.node("root").params == {"period": 2.0}
    assert tree.node("m").params == {"statuses": ["SUCCESS"], "by": "run"}


def test_mock_by_run_counts_since_start_by_tick_since_run_began() -> None:
    by_run = N(
        "p",
        "PrioritySelector",
        M("gate", "FAILED", "SUCCESS", "FAILED", by="tick"),
        M("m", "RUNNING", "SUCCESS", "FAILED"),
    )
    assert [t[1][-1] for t in trace(by_run, 4)] == [
        ("m", "RUNNING"),
        ("gate", "SUCCESS"),
        ("m", "RUNNING"),
        ("m", "SUCCESS"),
    ]
    by_tick = N(
        "p",
        "PrioritySelector",
        M("gate", "FAILED", "SUCCESS", "FAILED", by="tick"),
        M("m", "RUNNING", "SUCCESS", "FAILED", "RUNNING", by="tick"),
    )
    # by tick, m's index is the tick number regardless of when it started; then it repeats
    assert [t[1][-1] for t in trace(by_tick, 6)] == [
        ("m", "RUNNING"),
        ("gate", "SUCCESS"),
        ("m", "FAILED"),
        ("m", "RUNNING"),
        ("m", "RUNNING"),
        ("m", "RUNNING"),
    ]


def test_world_free_only_also_stops_plugin_decorators_that_need_a_world() -> None:
    from btstudio.bt import Node
    from btstudio.registry import NodeSpec

    class NeedsWorld(Node):
        def update(self, ctx, agents, starting):  # type: ignore[no-untyped-def]
            ctx.world.crash()  # would raise without a world
            return (yield from self.children[0].tick(ctx, agents))

    registry = make_registry()
    registry.register(NodeSpec("NeedsWorld", NodeKind.DECORATOR, "Test", "x", factory=NeedsWorld))
    root = N("s", "Sequence", M("a", "SUCCESS"), N("w", "NeedsWorld", M("b", "SUCCESS")))
    tree = Tree.build(root, registry, world_free_only=True)
    assert trace(tree, 1) == [("FAILED", [("s", "FAILED"), ("a", "SUCCESS"), ("w", "FAILED")], [])]
    assert all(registry.get(n).extra["world_free"] for n in ("Sequence", "Retry", "Mock"))
