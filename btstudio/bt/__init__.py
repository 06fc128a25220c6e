"""Behaviour-tree runtime: statuses, node types, the shared tree and per-agent state.

Knows nothing about fish. Second generation and population-evaluated: one immutable
:class:`Tree` is shared by every agent; per-agent state lives in arrays
(:class:`AgentState`); one :meth:`TreeRunner.tick` evaluates the tree for all agents.
A tick is an event stream (:meth:`TreeRunner.tick_events`) that observers and the
:class:`Debugger` consume. See ``btstudio/bt/README.md``.
"""

from __future__ import annotations

import dataclasses

from btstudio.bt import composites, decorators, leaves
from btstudio.bt.agent_state import AgentState, StateField
from btstudio.bt.builtin_specs import BUILTIN_SPECS
from btstudio.bt.context import LeafError, TickContext
from btstudio.bt.debugger import Debugger, StopPoint
from btstudio.bt.events import Event, EventKind
from btstudio.bt.expression import check_expression, compile_expression
from btstudio.bt.leaves import AgentLeaf, Leaf, condition, leaf_spec, register_leaf
from btstudio.bt.node import Node
from btstudio.bt.run_log import LogRecord, RunLog
from btstudio.bt.runner import TickSummary, TreeRunner
from btstudio.bt.snapshot import RunnerSnapshot
from btstudio.bt.status import NOT_VISITED, Status, status_name
from btstudio.bt.subtree_node import SUBTREE_SPEC, SubTree
from btstudio.bt.timeline import Timeline
from btstudio.bt.tree import BuildError, BuildProblem, NodeLike, Tree
from btstudio.registry import Registry

FACTORIES: dict[str, type] = {
    "PrioritySelector": composites.PrioritySelector,
    "Sequence": composites.Sequence,
    "Loop": composites.Loop,
    "RandomSelector": composites.RandomSelector,
    "Concurrent": composites.Concurrent,
    "ForceStatus": decorators.ForceStatus,
    "FailAsRunning": decorators.FailAsRunning,
    "Retry": decorators.Retry,
    "Cooldown": decorators.Cooldown,
    "Limit": decorators.Limit,
    "Breakpoint": decorators.Breakpoint,
    "Log": decorators.Log,
    "Inverter": decorators.Inverter,
    "Mock": leaves.Mock,
}


def register_builtins(registry: Registry) -> None:
    """Register every built-in node type of FORMATS.md §2, with its runtime factory.

    All built-ins act without a world (``extra["world_free"]``), so ``trace`` runs them.
    """
    for spec in BUILTIN_SPECS:
        extra = {**spec.extra, "world_free": True}
        registry.register(dataclasses.replace(spec, factory=FACTORIES[spec.type_name], extra=extra))
    registry.register(dataclasses.replace(SUBTREE_SPEC, factory=SubTree))


__all__ = [
    "NOT_VISITED",
    "AgentLeaf",
    "AgentState",
    "BuildError",
    "BuildProblem",
    "Debugger",
    "Event",
    "EventKind",
    "Leaf",
    "LeafError",
    "LogRecord",
    "Node",
    "NodeLike",
    "RunLog",
    "RunnerSnapshot",
    "StateField",
    "Status",
    "StopPoint",
    "TickContext",
    "TickSummary",
    "Timeline",
    "Tree",
    "TreeRunner",
    "check_expression",
    "compile_expression",
    "condition",
    "leaf_spec",
    "register_builtins",
    "register_leaf",
    "status_name",
]
