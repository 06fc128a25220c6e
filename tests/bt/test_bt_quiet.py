"""Property: the quiet ticks (no listener) are the generator tick.

The same random trees as ``test_bt_properties`` (all built-in composites and decorators,
Limit and Breakpoint included, over scripted, uid-dependent and raising leaves, plus the
hook-recording Probe), ticked for one population three times on the same random
schedules: compiled (:mod:`btstudio.bt.compiled`, the runner's quiet tick), as the
quiet closures alone (:mod:`btstudio.bt.quiet`) and while an observer listens (the
generator path, whose events the debugger and ``trace`` show). Every tick must give the
same root statuses, per-node statuses and aborts, and the runs the same RUNNING rows,
state fields, hook calls, log records and leaf errors - for small populations (intp
summaries, whole-population rows) and large ones (int8 summaries).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from bt_support import Probe
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from test_bt_properties import REGISTRY, _composite, _to_data, leaf

from btstudio.bt import Tree, TreeRunner, register_leaf
from btstudio.bt.quiet import compile_quiet
from btstudio.bt.runner import SMALL_POPULATION
from btstudio.doc.tree_data import NodeData

register_leaf(REGISTRY, Probe)

probe = st.builds(
    lambda s: ("Probe", {"statuses": s}, []),
    st.lists(st.sampled_from(["SUCCESS", "FAILED", "RUNNING"]), min_size=1, max_size=4),
)
limited = st.recursive(
    st.one_of(leaf, probe),
    lambda kids: st.one_of(
        _composite(kids),
        st.builds(lambda c, m: ("Limit", {"max_running": m}, [c]), kids, st.integers(1, 3)),
    ),
    max_leaves=12,
)


WAYS = ("compiled", "closures", "generators")


def _run(
    root: NodeData, agents: int, seed: int, schedule: np.ndarray, dt: float, way: str
) -> tuple[Any, ...]:
    hooks: list[Any] = []
    runner = TreeRunner(Tree.build(root, REGISTRY), agents, seed=seed, world=hooks)
    if way == "generators":
        runner.observers.append(lambda event: None)
    elif way == "closures":
        runner.compiled = False
    ticks = []
    for row in schedule:
        summary = runner.tick(dt, agents=np.flatnonzero(row))
        ticks.append(
            (
                summary.statuses.tolist(),
                summary.node_status.tolist(),
                summary.aborted.tolist(),
                runner.state.running.tolist(),
            )
        )
    fields = [{k: v.tolist() for k, v in f.items()} for f in runner.state.fields]
    log = [(r.tick, r.agent, r.node_id, r.status) for r in runner.drain_log()]
    errors = [(e.tick, e.agent, e.node_id, e.hook) for e in runner.drain_errors()]
    return ticks, fields, hooks, log, errors


@settings(max_examples=80, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    spec=limited,
    agents=st.sampled_from([1, 2, 3, 5, 9, SMALL_POPULATION + 3]),
    ticks=st.integers(1, 10),
    seed=st.integers(0, 3),
    schedule_seed=st.integers(0, 2**16),
    everyone=st.floats(0.0, 1.0),
    dt=st.sampled_from([0.1, 0.25]),
)
def test_quiet_tick_equals_generator_tick(
    spec: Any,
    agents: int,
    ticks: int,
    seed: int,
    schedule_seed: int,
    everyone: float,
    dt: float,
) -> None:
    root = _to_data(spec, [0])
    rng = np.random.default_rng(schedule_seed)
    schedule = rng.random((ticks, agents)) < 0.75
    schedule[rng.random(ticks) < everyone] = True  # whole-population ticks (the slices)
    heard = _run(root, agents, seed, schedule, dt, "generators")
    for way in WAYS[:2]:
        quiet = _run(root, agents, seed, schedule, dt, way)
        for t, (mine, theirs) in enumerate(zip(quiet[0], heard[0], strict=True)):
            assert mine == theirs, (way, t)
        assert quiet[1:] == heard[1:], way


def test_a_node_type_without_a_quiet_rule_runs_its_generator_tick() -> None:
    """A subclass of a built-in is not the built-in: it keeps its own rules."""
    from btstudio.bt.decorators import Inverter

    class Backwards(Inverter):
        def update(self, ctx, agents, starting):  # type: ignore[no-untyped-def]
            st = yield from self.child.tick(ctx, agents)
            return st  # transparent, unlike its base class

    tree = Tree.build(NodeData("m", "Mock", params={"statuses": ["SUCCESS"]}), REGISTRY)
    runner = TreeRunner(Tree(Backwards("b", "Inverter", {}, (tree.root,))), 3)
    assert runner.tick(0.1).statuses.tolist() == [1, 1, 1]  # quiet: the generator fallback
    assert compile_quiet(runner.tree.root)(runner.ctx, np.arange(3)).tolist() == [1, 1, 1]
    runner.observers.append(lambda event: None)
    assert runner.tick(0.1).statuses.tolist() == [1, 1, 1]


def _kitchen_sink() -> NodeData:
    """Every built-in node type at least once, with staggered per-agent scripts."""

    def n(i: str, t: str, *kids: NodeData, **params: Any) -> NodeData:
        return NodeData(i, t, params=params, children=list(kids))

    def uid(i: str, *s: str) -> NodeData:
        return n(i, "UidMock", statuses=list(s))

    return n(
        "root",
        "Concurrent",
        n(
            "ps",
            "PrioritySelector",
            n("cool", "Cooldown", uid("c1", "SUCCESS", "RUNNING", "FAILED"), period=0.25),
            n("retry", "Retry", uid("r1", "FAILED", "RUNNING", "SUCCESS"), attempts=2),
            n(
                "lim",
                "Limit",
                n("pr", "Probe", statuses=["RUNNING", "RUNNING", "SUCCESS"]),
                max_running=2,
            ),
            every=0.3,
        ),
        n(
            "loop",
            "Loop",
            n("log", "Log", n("inv", "Inverter", uid("i1", "SUCCESS", "FAILED", "RUNNING"))),
            n("force", "ForceStatus", uid("f1", "FAILED", "SUCCESS"), status="SUCCESS"),
            count=2,
        ),
        n(
            "rs",
            "RandomSelector",
            n("far", "FailAsRunning", uid("a1", "FAILED", "SUCCESS", "RUNNING")),
            n(
                "bp",
                "Breakpoint",
                n("seq", "Sequence", uid("s1", "SUCCESS", "RUNNING"), n("fl", "Flaky", period=3)),
            ),
        ),
        n(
            "resume",
            "PrioritySelector",
            uid("u1", "FAILED", "RUNNING"),
            uid("u2", "RUNNING"),
            mode="resume",
        ),
        failure_threshold=2,
    )


def test_every_built_in_ticks_the_same_quietly_on_staggered_schedules() -> None:
    root = _kitchen_sink()
    for agents in (1, 4, 7, SMALL_POPULATION + 1):
        for seed in range(6):
            rng = np.random.default_rng(seed)
            schedule = rng.random((40, agents)) < 0.7
            schedule[::5] = True
            heard = _run(root, agents, seed, schedule, 0.1, "generators")
            for way in WAYS[:2]:
                quiet = _run(root, agents, seed, schedule, 0.1, way)
                assert quiet == heard, (way, agents, seed)
            assert heard[3] and heard[2]  # the log and the hooks really ran
