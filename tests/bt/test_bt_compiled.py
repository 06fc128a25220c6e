"""The compiled tick's own concerns (:mod:`btstudio.bt.compiled`): its packed fields follow
agents added and removed, snapshots restored and fields replaced; two threads tick two
runners of one tree at once; a tick that raised leaves nothing behind. Each run is
compared with the same run on the quiet closures (``runner.compiled = False``), the rules
themselves with the generator tick in ``test_bt_quiet``."""

from __future__ import annotations

import threading
from collections.abc import Callable
from typing import Any

import numpy as np
import pytest
from bt_support import M, N, P, build, probe_registry

from btstudio.bt import Tree, TreeRunner
from btstudio.bt.compiled import SEQ, interpreter
from btstudio.bt.leaves import Leaf
from btstudio.doc.tree_data import NodeData

REGISTRY = probe_registry()


def _tree() -> NodeData:
    """Every node type the kernel walks, over plain and hooked leaves, with staggered
    scripts (so agents sit in different children)."""
    return N(
        "root",
        "PrioritySelector",
        N(
            "guard",
            "Sequence",
            M("g1", "SUCCESS", "SUCCESS", "FAILED", "SUCCESS", by="tick"),
            N("cool", "Cooldown", P("act", "RUNNING", "SUCCESS"), period=0.3),
        ),
        N(
            "plan",
            "PrioritySelector",
            N("pick", "RandomSelector", P("r1", "RUNNING", "SUCCESS"), M("r2", "RUNNING")),
            M("fallback", "RUNNING"),
            every=0.25,
        ),
        N("resume", "PrioritySelector", M("u1", "FAILED", "RUNNING"), mode="resume"),
    )


def _state(runner: TreeRunner, summaries: list[Any]) -> tuple[Any, ...]:
    fields = [{k: v.tolist() for k, v in f.items()} for f in runner.state.fields]
    return (
        [(s.statuses.tolist(), s.node_status.tolist(), s.aborted.tolist()) for s in summaries],
        runner.state.running.tolist(),
        runner.state.uids.tolist(),
        fields,
        runner.ctx.world,
    )


def _both(script: Callable[[TreeRunner], list[Any]]) -> None:
    """``script`` on a compiled runner and on a closure runner: the same run."""
    runs = []
    for compiled in (True, False):
        runner = TreeRunner(Tree.build(_tree(), REGISTRY), 6, seed=3, world=[])
        runner.compiled = compiled
        runs.append(_state(runner, script(runner)))
    assert runs[0] == runs[1]


def test_the_fields_follow_agents_added_and_removed() -> None:
    def script(runner: TreeRunner) -> list[Any]:
        out = [runner.tick(0.1, agents=[0, 1, 3]) for _ in range(2)]
        out += [runner.tick(0.1) for _ in range(3)]
        runner.add_agents(3)
        out += [runner.tick(0.1) for _ in range(3)]
        out += [runner.tick(0.1, agents=[0, 6, 7]) for _ in range(2)]
        runner.remove_agents([0, 4])
        out += [runner.tick(0.1, agents=[1, 2, 5]) for _ in range(3)]
        runner.reset_agents([1])
        out += [runner.tick(0.1) for _ in range(4)]
        return out

    _both(script)


def test_a_restored_snapshot_and_replaced_fields_are_packed_again() -> None:
    def script(runner: TreeRunner) -> list[Any]:
        out = [runner.tick(0.1, agents=[0, 2, 3]) for _ in range(2)]
        out += [runner.tick(0.1) for _ in range(3)]
        snap = runner.snapshot()
        out += [runner.tick(0.1) for _ in range(3)]
        runner.restore(snap)  # new field arrays: the views are gone
        out += [runner.tick(0.1) for _ in range(3)]
        current = runner.state.fields[runner.tree.node("guard").index]
        current["current"] = current["current"].copy()  # replaced by hand
        out += [runner.tick(0.1) for _ in range(3)]
        return out

    _both(script)


def test_the_packed_fields_are_the_dicts_arrays() -> None:
    runner = TreeRunner(Tree.build(_tree(), REGISTRY), 4, world=[])
    runner.tick(0.1)
    interp = interpreter(runner.tree, runner.state)
    guard = runner.tree.node("guard").index
    assert interp.program.tab[guard * 8] == SEQ
    current = runner.state.fields[guard]["current"]
    assert np.shares_memory(current, interp.ints)
    assert np.shares_memory(runner.state.uids, interp.ints)
    current[:] = 1  # a closure's write is the kernel's value
    assert interp.ints[interp.program.tab[guard * 8 + 3]].tolist() == [1, 1, 1, 1]


def test_two_threads_tick_two_runners_of_one_tree_at_once() -> None:
    tree = Tree.build(_tree(), REGISTRY)
    alone = TreeRunner(tree, 9, seed=1, world=[])
    expected = [alone.tick(0.1).node_status.tolist() for _ in range(300)]
    runners = [TreeRunner(tree, 9, seed=1, world=[]) for _ in range(2)]
    got: list[list[Any]] = [[], []]
    start = threading.Barrier(2)

    def run(k: int) -> None:
        start.wait()
        got[k] = [runners[k].tick(0.1).node_status.tolist() for _ in range(300)]

    threads = [threading.Thread(target=run, args=(k,)) for k in range(2)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert got == [expected, expected]


class _Boom(Leaf):
    """Raises from outside its hooks' isolation (its statuses are not statuses at all)."""

    TRUSTED_OUTPUT = True
    armed = False

    def update(self, ctx: Any, agents: Any) -> Any:
        if _Boom.armed:
            raise KeyboardInterrupt  # not an Exception: it leaves the tick
        return np.full(len(agents), 3, dtype=np.intp)


def test_a_tick_that_raised_leaves_the_next_tick_whole() -> None:
    from btstudio.bt import leaf_spec, register_leaf
    from btstudio.registry import NodeKind

    registry = probe_registry()
    register_leaf(registry, leaf_spec("Boom", NodeKind.ACTION, "Test", "raises")(_Boom))
    root = N("s", "Sequence", M("a", "SUCCESS"), N("p", "PrioritySelector", N("b", "Boom")))
    runners = [TreeRunner(build(root, registry), 3) for _ in range(2)]
    runners[1].compiled = False
    for runner in runners:
        runner.tick(0.1)
        _Boom.armed = True
        with pytest.raises(KeyboardInterrupt):
            runner.tick(0.1)
        _Boom.armed = False
    # both resume the Sequence at its RUNNING child (a is not visited again)
    after = [[3] * 3, [0] * 3, [3] * 3, [3] * 3]
    assert [r.tick(0.1).node_status.tolist() for r in runners] == [after, after]
