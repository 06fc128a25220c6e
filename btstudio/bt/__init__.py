"""Behaviour-tree runtime: statuses, node types, the shared tree and per-agent state.

Knows nothing about fish. Second generation and population-evaluated: one immutable
:class:`Tree` is shared by every agent; per-agent state lives in arrays
(:class:`AgentState`); one :meth:`TreeRunner.tick` evaluates the tree for all agents.
A tick is an event stream (:meth:`TreeRunner.tick_events`) that observers and the
:class:`Debugger` consume. See ``btstudio/bt/README.md``.
"""

from __future__ import annotations

from btstudio.bt.agent_state import AgentState, StateField
from btstudio.bt.builtin import builtin, builtin_specs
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
from btstudio.bt.timeline import Timeline
from btstudio.bt.tree import BuildError, BuildProblem, NodeLike, Tree
from btstudio.registry import Registry


def register_builtins(registry: Registry) -> None:
    """Register every built-in node type of FORMATS.md §2 (each class's ``SPEC``, declared
    with ``@builtin`` above it). All built-ins act without a world, so ``trace`` runs them.
    """
    for spec in builtin_specs():
        registry.register(spec)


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
    "builtin",
    "check_expression",
    "compile_expression",
    "condition",
    "leaf_spec",
    "register_builtins",
    "register_leaf",
    "status_name",
]
