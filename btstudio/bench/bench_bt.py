"""``bt.*`` benchmarks: tick throughput of a 30-node tree against py_trees.

The tree (composites, decorators, Mock leaves) is described once as plain data and
built twice: as our shared population tree, and as one py_trees tree per agent (the
first-generation design py_trees stands for), with node types mapped to their py_trees
counterparts (Selector without memory = reevaluate PrioritySelector, Sequence with
memory, Parallel, FailureIsRunning, FailureIsSuccess, Retry, a scripted leaf). Both are
ticked for the same agents; the figure is agent-ticks per second, the ratio is
py_trees' time over ours. py_trees is imported only here.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.bt import Tree, TreeRunner, register_builtins
from btstudio.doc.tree_data import NodeData
from btstudio.registry import Registry

Spec = tuple[str, str, dict[str, Any], list[Any]]  # (id, type, params, children)
PATTERN_LENGTH = 240


def _cycle(pattern: list[str]) -> list[str]:
    """A by-tick script repeating ``pattern`` (Mock repeats only its last entry)."""
    return (pattern * (PATTERN_LENGTH // len(pattern) + 1))[:PATTERN_LENGTH]


def _mock(node_id: str, statuses: list[str], by: str = "run") -> Spec:
    if by == "tick":
        statuses = _cycle(statuses)
    return (node_id, "Mock", {"statuses": statuses, "by": by}, [])


F, S, R = "FAILED", "SUCCESS", "RUNNING"

TREE: Spec = (
    "root",
    "PrioritySelector",
    {"mode": "reevaluate"},
    [
        (
            "flee",
            "Sequence",
            {},
            [
                _mock("threatened", [F] * 11 + [S, S, S], by="tick"),
                _mock("dash", [R, R, S]),
            ],
        ),
        (
            "feed",
            "Sequence",
            {},
            [
                _mock("hungry", [F, F, F, S, S, S, S, S, F, F], by="tick"),
                ("find", "Retry", {"attempts": 3}, [_mock("look", [R, F, R, S])]),
                ("go", "FailAsRunning", {}, [_mock("swim", [R, R, S])]),
                _mock("eat", [R, S]),
            ],
        ),
        (
            "rest",
            "Sequence",
            {},
            [
                _mock("tired", [F, F, F, F, F, S, S, F], by="tick"),
                ("settle", "ForceStatus", {"status": "SUCCESS"}, [_mock("find_spot", [R, F])]),
                (
                    "doze",
                    "Concurrent",
                    {"failure_threshold": 1},
                    [
                        _mock("safe", [S]),
                        _mock("sleep", [R, R, R, S]),
                    ],
                ),
            ],
        ),
        (
            "patrol",
            "Concurrent",
            {"failure_threshold": 1},
            [
                ("watch", "ForceStatus", {"status": "SUCCESS"}, [_mock("scan", [F, S], by="tick")]),
                (
                    "route",
                    "Sequence",
                    {},
                    [
                        _mock("wp1", [R, S]),
                        ("wp2", "Retry", {"attempts": 2}, [_mock("wp2_go", [R, F])]),
                        _mock("wp3", [R, R, S]),
                    ],
                ),
            ],
        ),
        (
            "wander",
            "Sequence",
            {},
            [
                ("turn", "FailAsRunning", {}, [_mock("pick", [S])]),
                _mock("roam", [R, R, S]),
            ],
        ),
    ],
)


def _count(spec: Spec) -> int:
    return 1 + sum(_count(c) for c in spec[3])


def _to_data(spec: Spec) -> NodeData:
    node_id, type_name, params, children = spec
    return NodeData(
        node_id, type_name, params=dict(params), children=[_to_data(c) for c in children]
    )


def build_ours() -> Tree:
    registry = Registry()
    register_builtins(registry)
    return Tree.build(_to_data(TREE), registry)


def _py_trees_factory() -> Any:
    """Build one py_trees tree per call (imports py_trees lazily: bench-only extra)."""
    import py_trees

    common = py_trees.common
    by_name = {
        "SUCCESS": common.Status.SUCCESS,
        "FAILED": common.Status.FAILURE,
        "RUNNING": common.Status.RUNNING,
    }

    class ScriptedLeaf(py_trees.behaviour.Behaviour):
        """Mock: statuses by ticks since initialise (run) or since the first tick."""

        def __init__(self, name: str, statuses: list[str], by: str, clock: list[int]):
            super().__init__(name)
            self.script = [by_name[s] for s in statuses]
            self.by_tick = by == "tick"
            self.clock = clock
            self.count = 0

        def initialise(self) -> None:
            self.count = 0

        def update(self) -> Any:
            i = self.clock[0] - 1 if self.by_tick else self.count
            self.count += 1
            return self.script[min(i, len(self.script) - 1)]

    def make(spec: Spec, clock: list[int]) -> Any:
        node_id, type_name, params, children = spec
        kids = [make(c, clock) for c in children]
        if type_name == "Mock":
            return ScriptedLeaf(node_id, params["statuses"], params["by"], clock)
        if type_name == "PrioritySelector":
            return py_trees.composites.Selector(node_id, memory=False, children=kids)
        if type_name == "Sequence":
            return py_trees.composites.Sequence(node_id, memory=True, children=kids)
        if type_name == "Concurrent":
            policy = common.ParallelPolicy.SuccessOnAll(synchronise=False)
            return py_trees.composites.Parallel(node_id, policy=policy, children=kids)
        if type_name == "FailAsRunning":
            return py_trees.decorators.FailureIsRunning(node_id, kids[0])
        if type_name == "ForceStatus":
            return py_trees.decorators.FailureIsSuccess(node_id, kids[0])
        if type_name == "Retry":
            return py_trees.decorators.Retry(node_id, kids[0], params["attempts"])
        raise ValueError(type_name)

    def build() -> tuple[Any, list[int]]:
        clock = [0]
        return make(TREE, clock), clock

    return build


class PyTreesPopulation:
    """One py_trees tree per agent, each ticked once per tick."""

    def __init__(self, agents: int) -> None:
        build = _py_trees_factory()
        self.trees = [build() for _ in range(agents)]

    def tick(self, only: np.ndarray | None = None) -> None:
        trees = self.trees if only is None else [self.trees[i] for i in only]
        for root, clock in trees:
            clock[0] += 1
            root.tick_once()


def check_equivalence(ticks: int = 100) -> None:
    """Both trees must behave alike: same root status and same set of RUNNING nodes each
    tick for one agent (raises AssertionError otherwise), so the race is fair."""
    import py_trees

    runner, population = TreeRunner(build_ours(), 1), PyTreesPopulation(1)
    names = {"SUCCESS": "SUCCESS", "FAILURE": "FAILED", "RUNNING": "RUNNING"}
    root = population.trees[0][0]
    for tick in range(1, ticks + 1):
        summary = runner.tick(0.1)
        population.tick()
        status = summary.status_of(0)
        ours = {n.id for n in runner.tree.nodes if runner.state.running[n.index, 0]}
        theirs = {b.name for b in root.iterate() if b.status == py_trees.common.Status.RUNNING}
        if status is None or status.name != names[root.status.name] or ours != theirs:
            raise AssertionError(f"py_trees baseline diverges at tick {tick}: {ours ^ theirs}")


def _warm_up(runner: TreeRunner, population: PyTreesPopulation, diverse: bool) -> None:
    """Tick both 20 times; ``diverse`` ticks a seeded random 60 % of the agents each
    time, so agents end up in different branches and phases (a real population)."""
    rng = np.random.default_rng(1)
    for _ in range(20):
        if diverse:
            chosen = np.flatnonzero(rng.random(runner.agent_count) < 0.6)
            runner.tick(0.1, agents=chosen)
            population.tick(chosen[chosen < len(population.trees)])
        else:
            runner.tick(0.1)
            population.tick()


SIZES = (1, 100, 1_000, 10_000)
QUICK_SIZES = (1, 100, 1_000)
BASELINE_CAP = 1_000  # py_trees' cost per agent does not depend on the population


def _goal(agents: int) -> str | None:
    if agents == 1:
        return ">= 0.5x (no worse than 2x slower)"
    if agents == 1_000:
        return ">= 20x"
    return None


def _measure(ctx: BenchContext, agents: int, diverse: bool) -> Record:
    sample = min(agents, BASELINE_CAP)
    runner = TreeRunner(build_ours(), agents)
    population = PyTreesPopulation(sample)
    _warm_up(runner, population, diverse)
    ours = ctx.median_seconds(lambda: runner.tick(0.1), number=_number(agents))
    theirs = ctx.median_seconds(population.tick, number=_number(sample)) * agents / sample
    kind = "tick_diverse" if diverse else "tick"
    return Record(
        name=f"bt.{kind}.agents_{agents}",
        value=agents / ours,
        unit="agent-ticks/s",
        baseline="py_trees" + ("" if sample == agents else f" (rate of {sample} trees)"),
        baseline_value=agents / theirs,
        ratio=theirs / ours,
        goal=None if diverse else _goal(agents),
    )


@benchmark("bt.tick")
def bench_tick(ctx: BenchContext) -> Iterator[Record]:
    """Agent-ticks per second of the 30-node tree for 1 .. 10,000 agents in lockstep."""
    assert _count(TREE) == len(build_ours().nodes) == 30
    check_equivalence()
    for agents in QUICK_SIZES if ctx.quick else SIZES:
        yield _measure(ctx, agents, diverse=False)


@benchmark("bt.tick_diverse")
def bench_tick_diverse(ctx: BenchContext) -> Iterator[Record]:
    """The same with agents spread over branches and phases (staggered warm-up)."""
    for agents in (1_000,) if ctx.quick else (100, 1_000, 10_000):
        yield _measure(ctx, agents, diverse=True)


def _number(agents: int) -> int:
    return max(1, 200 // max(1, agents // 10))


@benchmark("bt.observed")
def bench_observed(ctx: BenchContext) -> Iterator[Record]:
    """What listening costs: a tick with an observer (events materialised) vs without."""
    for agents in (1, 1_000):
        plain = TreeRunner(build_ours(), agents)
        watched = TreeRunner(build_ours(), agents)
        seen: list[object] = []
        watched.observers.append(seen.append)
        for _ in range(20):
            plain.tick(0.1)
            watched.tick(0.1)

        def observed(runner: TreeRunner = watched, events: list[object] = seen) -> None:
            events.clear()
            runner.tick(0.1)

        def unobserved(runner: TreeRunner = plain) -> None:
            runner.tick(0.1)

        base = ctx.median_seconds(unobserved, number=_number(agents))
        ours = ctx.median_seconds(observed, number=_number(agents))
        yield Record(
            name=f"bt.observed.agents_{agents}",
            value=agents / ours,
            unit="agent-ticks/s",
            baseline="same tick unobserved",
            baseline_value=agents / base,
            ratio=base / ours,
        )
