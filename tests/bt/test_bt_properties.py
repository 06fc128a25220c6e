"""Property: N agents ticked together get exactly the trace each gets alone.

Random trees of built-in composites and decorators (no Limit: it couples agents on
purpose) over Mock leaves (by run / by tick), a leaf whose script depends on the
agent's uid, so agents really diverge, and a leaf that raises for some agents (ERROR
must stay with those agents); each agent is ticked on its own random schedule.
Also checks that the summary arrays give the same visited order as the event stream.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from bt_support import make_registry
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btstudio.bt import Leaf, StateField, Status, Tree, TreeRunner, leaf_spec, register_leaf
from btstudio.bt.trace import TraceRecorder
from btstudio.doc.tree_data import NodeData
from btstudio.registry import NodeKind, ParamSpec, ParamType

STATUSES = ["SUCCESS", "FAILED", "RUNNING", "ERROR"]


@leaf_spec(
    "UidMock",
    NodeKind.ACTION,
    "Test",
    "statuses[(uid + ticks since start) % len]",
    params=(ParamSpec("statuses", ParamType.STATUS_LIST, "statuses"),),
    world_free=True,
)
class UidMock(Leaf):
    STATE = (StateField("n", np.int64, 0),)

    def setup(self) -> None:
        self.script = np.array([int(Status.parse(s)) for s in self.params["statuses"]], np.int8)

    def update(self, ctx, agents):  # type: ignore[no-untyped-def]
        n = self.memory(ctx)["n"]
        i = (ctx.agent_uids[agents].astype(np.int64) + n[agents]) % len(self.script)
        n[agents] += 1
        return self.script[i]


@leaf_spec(
    "Flaky",
    NodeKind.ACTION,
    "Test",
    "Raises for some (uid, tick) pairs, else RUNNING/SUCCESS",
    params=(ParamSpec("period", ParamType.INT, "raise when (uid + n) % period == 0"),),
    world_free=True,
)
class Flaky(Leaf):
    STATE = (StateField("n", np.int64, 0),)

    def update(self, ctx, agents):  # type: ignore[no-untyped-def]
        n = self.memory(ctx)["n"]
        key = ctx.agent_uids[agents].astype(np.int64) + n[agents]
        if (key % self.params["period"] == 0).any():
            raise RuntimeError("flaky")  # before any write: the retry is clean
        n[agents] += 1
        return np.where(key % 2 == 0, Status.SUCCESS, Status.RUNNING)


REGISTRY = make_registry()
register_leaf(REGISTRY, UidMock)
register_leaf(REGISTRY, Flaky)

status_lists = st.lists(st.sampled_from(STATUSES), min_size=1, max_size=4)
leaf = st.one_of(
    st.builds(
        lambda s, by: ("Mock", {"statuses": s, "by": by}, []),
        status_lists,
        st.sampled_from(["run", "tick"]),
    ),
    st.builds(lambda s: ("UidMock", {"statuses": s}, []), status_lists),
    st.builds(lambda p: ("Flaky", {"period": p}, []), st.integers(2, 5)),
)


def _composite(children: st.SearchStrategy[Any]) -> st.SearchStrategy[Any]:
    kids = st.lists(children, min_size=1, max_size=4)
    return st.one_of(
        st.builds(
            lambda c, m: ("PrioritySelector", {"mode": m}, c),
            kids,
            st.sampled_from(["resume", "reevaluate"]),
        ),
        st.builds(
            lambda c, e: ("PrioritySelector", {"every": e}, c),
            kids,
            st.sampled_from([0.0, 0.2, 0.3, 0.5]),
        ),
        st.builds(lambda c: ("Sequence", {}, c), kids),
        st.builds(
            lambda c, n: ("Loop", {} if n is None else {"count": n}, c),
            kids,
            st.one_of(st.none(), st.integers(1, 3)),
        ),
        kids.flatmap(
            lambda c: st.builds(
                lambda w: ("RandomSelector", {} if w is None else {"weights": w}, c),
                st.one_of(
                    st.none(),
                    st.lists(st.integers(1, 4).map(float), min_size=len(c), max_size=len(c)),
                ),
            )
        ),
        kids.flatmap(
            lambda c: st.builds(
                lambda t: ("Concurrent", {"failure_threshold": t}, c), st.integers(1, len(c))
            )
        ),
        st.builds(
            lambda c, s: ("ForceStatus", {"status": s}, [c]),
            children,
            st.sampled_from(["SUCCESS", "FAILED"]),
        ),
        st.builds(lambda c: ("FailAsRunning", {}, [c]), children),
        st.builds(lambda c, a: ("Retry", {"attempts": a}, [c]), children, st.integers(1, 3)),
        st.builds(
            lambda c, p: ("Cooldown", {"period": p}, [c]),
            children,
            st.sampled_from([0.0, 0.1, 0.25, 0.5]),
        ),
        st.builds(
            lambda c, w: ("Log", {"when": w, "message": "m"}, [c]),
            children,
            st.sampled_from(["change", "tick"]),
        ),
        st.builds(lambda c: ("Inverter", {}, [c]), children),
        st.builds(lambda c: ("Breakpoint", {}, [c]), children),
    )


trees = st.recursive(leaf, _composite, max_leaves=12)


def _to_data(spec: Any, counter: list[int]) -> NodeData:
    type_name, params, children = spec
    counter[0] += 1
    node_id = f"n{counter[0]}"
    return NodeData(
        node_id, type_name, params=dict(params), children=[_to_data(c, counter) for c in children]
    )


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    spec=trees,
    agents=st.integers(2, 5),
    ticks=st.integers(1, 10),
    seed=st.integers(0, 3),
    schedule_seed=st.integers(0, 2**16),
    dt=st.sampled_from([0.1, 0.25]),
)
def test_agents_together_equal_agents_alone(
    spec: Any, agents: int, ticks: int, seed: int, schedule_seed: int, dt: float
) -> None:
    root = _to_data(spec, [0])
    rng = np.random.default_rng(schedule_seed)
    schedule = rng.random((ticks, agents)) < 0.75
    together = TreeRunner(Tree.build(root, REGISTRY), agents, seed=seed)
    got = []
    for t in range(ticks):
        summary = together.tick(dt, agents=np.flatnonzero(schedule[t]))
        got.append(summary)
    for a in range(agents):
        alone = TreeRunner(Tree.build(root, REGISTRY), 1, seed=seed, uids=[a])
        recorder = TraceRecorder(0)
        alone.observers.append(recorder)
        for t in range(ticks):
            recorder.clear()
            mine = alone.tick(dt, agents=[0] if schedule[t, a] else [])
            assert mine.visited(0) == [tuple(v) for v in recorder.visited]
            assert mine.aborted_ids(0) == sorted(
                recorder.aborted, key=lambda i: alone.tree.node(i).index
            )
            assert got[t].visited(a) == mine.visited(0), (a, t)
            assert got[t].aborted_ids(a) == mine.aborted_ids(0), (a, t)
            assert got[t].status_of(a) == mine.status_of(0)
        assert (together.state.running[:, a] == alone.state.running[:, 0]).all()
        mine_log = [(r.tick, r.node_id, r.status) for r in alone.drain_log()]
        assert [(r.tick, r.node_id, r.status) for r in together.log if r.agent == a] == mine_log
        mine_errors = [(e.tick, e.node_id) for e in alone.ctx.errors]
        assert [(e.tick, e.node_id) for e in together.ctx.errors if e.agent == a] == mine_errors
