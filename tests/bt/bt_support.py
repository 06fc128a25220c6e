"""Helpers for the bt tests: compact tree construction and per-tick traces."""

from __future__ import annotations

from typing import Any

from btstudio.bt import Tree, TreeRunner, register_builtins
from btstudio.bt.trace import TraceRecorder
from btstudio.doc.tree_data import NodeData
from btstudio.registry import Registry

Tick = tuple[str, list[tuple[str, str]], list[str]]


def N(node_id: str, type_name: str, *children: NodeData, **params: Any) -> NodeData:
    """A node of tree data: ``N("s", "Sequence", N("a", "Mock", statuses=["SUCCESS"]))``."""
    return NodeData(node_id, type_name, params=params, children=list(children))


def M(node_id: str, *statuses: str, by: str = "run") -> NodeData:
    """A Mock leaf returning ``statuses`` in turn."""
    params: dict[str, Any] = {"statuses": list(statuses)}
    if by != "run":
        params["by"] = by
    return NodeData(node_id, "Mock", params=params)


def make_registry() -> Registry:
    """Only the built-in node types (the bt layer's own tests need nothing else)."""
    registry = Registry()
    register_builtins(registry)
    return registry


def build(root: NodeData, registry: Registry | None = None) -> Tree:
    return Tree.build(root, registry or make_registry())


def trace(
    root: NodeData | Tree,
    ticks: int,
    dt: float = 0.1,
    registry: Registry | None = None,
    runner: TreeRunner | None = None,
) -> list[Tick]:
    """(root status, visited [(id, status)], sorted aborted ids) per tick, one agent."""
    if runner is None:
        tree = root if isinstance(root, Tree) else build(root, registry)
        runner = TreeRunner(tree, 1)
    recorder = TraceRecorder(0)
    runner.observers.append(recorder)
    out: list[Tick] = []
    for _ in range(ticks):
        recorder.clear()
        summary = runner.tick(dt)
        status = summary.status_of(0)
        out.append(
            (
                status.name if status else "NONE",
                [(a, b) for a, b in recorder.visited],
                sorted(recorder.aborted),
            )
        )
    runner.observers.remove(recorder)
    return out


# -- a leaf that records its hooks into the world (a list), scripted like Mock ----------
import numpy as np  # noqa: E402

from btstudio.bt import Leaf, StateField, Status, leaf_spec, register_leaf  # noqa: E402
from btstudio.registry import NodeKind, ParamSpec, ParamType  # noqa: E402


@leaf_spec(
    "Probe",
    NodeKind.ACTION,
    "Test",
    "Scripted statuses by run; records start/stop/abort calls in ctx.world.",
    params=(ParamSpec("statuses", ParamType.STATUS_LIST, "statuses in turn"),),
)
class Probe(Leaf):
    STATE = (StateField("count", np.int64, 0),)

    def setup(self) -> None:
        self.script = [int(Status.parse(s)) for s in self.params["statuses"]]

    def on_start(self, ctx, agents):  # type: ignore[no-untyped-def]
        ctx.world.extend(("start", self.node.id, int(a)) for a in agents)

    def update(self, ctx, agents):  # type: ignore[no-untyped-def]
        count = self.memory(ctx)["count"]
        i = np.minimum(count[agents], len(self.script) - 1)
        count[agents] += 1
        return np.asarray(self.script, dtype=np.int8)[i]

    def on_stop(self, ctx, agents):  # type: ignore[no-untyped-def]
        ctx.world.extend(("stop", self.node.id, int(a)) for a in agents)

    def on_abort(self, ctx, agents):  # type: ignore[no-untyped-def]
        ctx.world.extend(("abort", self.node.id, int(a)) for a in agents)


def probe_registry() -> Registry:
    registry = make_registry()
    register_leaf(registry, Probe)
    return registry


def P(node_id: str, *statuses: str) -> NodeData:
    return NodeData(node_id, "Probe", params={"statuses": list(statuses)})
