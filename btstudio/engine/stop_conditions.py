"""The studio's breakpoints as debugger stop points (never as nodes in the tree).

A studio breakpoint is a node id of a running tree, optionally limited to one fish and
optionally conditional, in the same condition language as the ``Breakpoint`` node
(:mod:`btstudio.bt.expression`: ``agent``, ``time``, ``tick``, ``dt``, ``status`` — the
node's status at the previous tick for that agent). It becomes a :class:`ConditionalStop`
of the bt :class:`~btstudio.bt.debugger.Debugger` of that tree: the run pauses before
the node runs, only when one of the fish reaching it is the chosen one and the condition
holds for it.

:func:`sync_stops` makes a tree's studio stop points equal to a wanted list (cheap to
call after every change: reloads, Run-on assignments and edits of the breakpoints).
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.debugger import StopPoint
from btstudio.bt.events import Event
from btstudio.bt.expression import compile_expression, evaluate_for_agents
from btstudio.engine.session_debugger import SessionDebugger

if TYPE_CHECKING:
    from btstudio.engine.session import Session


@dataclass(frozen=True)
class StudioBreakpoint:
    """What the designer set: node, optional fish (world index), optional condition."""

    node_id: str
    fish: int | None = None
    condition: str = ""
    enabled: bool = True


@dataclass(frozen=True)
class ConditionalStop(StopPoint):
    """A stop point that also needs ``condition`` to hold for one of the event's agents.

    ``context`` returns the tree's current tick context (looked up at match time, so a
    hot reload that replaces the runner keeps the stop point valid)."""

    condition: str = ""
    context: Callable[[], Any] | None = field(default=None, compare=False, repr=False)
    _compiled: Any = field(default=None, compare=False, repr=False)

    def __post_init__(self) -> None:
        if self.condition:
            object.__setattr__(self, "_compiled", compile_expression(self.condition))

    def matches(self, event: Event) -> bool:
        if not super().matches(event):
            return False
        if self._compiled is None or self.context is None:
            return True
        agents = np.asarray(event.agents, dtype=np.intp)
        if self.agents is not None:
            agents = agents[np.isin(agents, list(self.agents))]
        ctx = self.context()
        previous = ctx.previous_status
        row = event.node.index
        status = (
            previous[row, agents]
            if previous is not None and previous.shape[1] == ctx.state.count
            else np.zeros(len(agents), dtype=np.intp)
        )
        env = {"agent": agents, "time": ctx.time, "tick": ctx.tick, "dt": ctx.dt, "status": status}
        return bool(evaluate_for_agents(self._compiled, env, len(agents)).any())


def sync_stops(session: Session, tree: str, wanted: Iterable[StudioBreakpoint]) -> list[str]:
    """Make ``tree``'s studio stop points exactly ``wanted`` (enabled ones whose node
    runs and whose fish runs this tree). Returns why any could not be set, one line each.
    Stop points set by other means (``break_before`` …) are left alone."""
    debugger = session.debugger
    slot = session.trees.get(tree)
    if not isinstance(debugger, SessionDebugger) or slot is None:
        return []
    if tree not in debugger.debuggers:
        return []
    dbg = debugger.debuggers[tree]
    dbg.stop_points[:] = [p for p in dbg.stop_points if not isinstance(p, ConditionalStop)]
    problems: list[str] = []

    def context() -> Any:
        return session.trees[tree].runner.ctx

    for bp in wanted:
        if not bp.enabled:
            continue
        if bp.node_id not in slot.tree.by_id:
            problems.append(f"breakpoint on '{bp.node_id}': no such node runs in '{tree}'")
            continue
        agents: frozenset[int] | None = None
        if bp.fish is not None:
            hit = np.flatnonzero(slot.fish == bp.fish)
            if not hit.size:
                problems.append(
                    f"breakpoint on '{bp.node_id}': fish #{bp.fish} does not run '{tree}'"
                )
                continue
            agents = frozenset({int(hit[0])})
        try:
            point = ConditionalStop(bp.node_id, "before", agents, bp.condition, context)
        except ValueError as exc:
            problems.append(f"breakpoint on '{bp.node_id}': {exc}")
            continue
        dbg.stop_points.append(point)
    return problems
