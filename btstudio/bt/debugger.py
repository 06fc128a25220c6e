"""Step-debugging a population tick by consuming its event stream.

The :class:`Debugger` drives :meth:`TreeRunner.tick_events` and simply stops pulling
when it wants to pause: before a node (its ENTERED event), after it (RETURNED), at a
Breakpoint node (BREAKPOINT) — each optionally for chosen agents only — or after one
event (:meth:`step`). While paused the tick is suspended inside the generator; the world
is untouched by the rest of the tick until the debugger pulls on. Runner observers still
receive every event the debugger pulls.

A tick with nothing to stop at (:meth:`Debugger.quiet`: no stop point, no observer, and
no Breakpoint node that would pause) can run as :meth:`Debugger.tick_quiet`: the runner's
quiet tick, no events at all, the same statuses, rows and summary (its tick listeners,
e.g. a timeline, still get it). The choice is made when a tick starts, so a stop point
added during a tick takes effect from the next one.
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from dataclasses import dataclass

import numpy as np

from btstudio.bt.decorators import Breakpoint
from btstudio.bt.events import Event, EventKind
from btstudio.bt.node import Node
from btstudio.bt.runner import TickSummary, TreeRunner
from btstudio.bt.tree import Tree


@dataclass(frozen=True)
class StopPoint:
    """Pause ``before`` or ``after`` node ``node_id``, for ``agents`` (None: any)."""

    node_id: str
    when: str = "before"  # "before" | "after"
    agents: frozenset[int] | None = None

    def matches(self, event: Event) -> bool:
        kind = EventKind.ENTERED if self.when == "before" else EventKind.RETURNED
        if event.kind is not kind or event.node.id != self.node_id:
            return False
        if self.agents is None:
            return True
        return bool(np.isin(event.agents, list(self.agents)).any())


class Debugger:
    """Attach to a runner; tick with :meth:`step` / :meth:`resume` instead of ``tick``."""

    def __init__(self, runner: TreeRunner) -> None:
        self.runner = runner
        self.stop_points: list[StopPoint] = []
        self.break_on_breakpoint_nodes = True
        self.paused_at: Event | None = None
        self.last_summary: TickSummary | None = None
        self._gen: Generator[Event, None, TickSummary] | None = None
        self._may_break: tuple[Tree, bool] | None = None  # (tree, may_break(tree)) kept
        runner.debugging = True

    def detach(self) -> None:
        """Finish a tick in progress and let the runner tick normally again."""
        if self._gen is not None:
            self.finish_tick()
        self.runner.debugging = False

    def break_before(self, node_id: str, agents: Sequence[int] | None = None) -> StopPoint:
        return self._add(StopPoint(node_id, "before", _agents(agents)))

    def break_after(self, node_id: str, agents: Sequence[int] | None = None) -> StopPoint:
        return self._add(StopPoint(node_id, "after", _agents(agents)))

    def _add(self, point: StopPoint) -> StopPoint:
        self.runner.tree.node(point.node_id)  # KeyError for an unknown id
        self.stop_points.append(point)
        return point

    def clear(self, point: StopPoint | None = None) -> None:
        """Remove one stop point, or all of them."""
        if point is None:
            self.stop_points.clear()
        else:
            self.stop_points.remove(point)

    @property
    def in_tick(self) -> bool:
        return self._gen is not None

    def _pull(self, dt: float, agents: Sequence[int] | None) -> Event | None:
        if self._gen is None:
            self._gen = self.runner.tick_events(dt, agents)
        try:
            event = next(self._gen)
        except StopIteration as stop:
            self._gen = None
            self.paused_at = None
            self.last_summary = stop.value
            return None
        for observer in self.runner.observers:
            observer(event)
        return event

    def step(self, dt: float = 0.1, agents: Sequence[int] | None = None) -> Event | None:
        """Advance by one event (starting a tick if none is in progress).

        Returns the event now paused at, or ``None`` when the tick just finished
        (see :attr:`last_summary`). ``dt``/``agents`` apply when a tick starts.
        """
        self.paused_at = self._pull(dt, agents)
        return self.paused_at

    def resume(self, dt: float = 0.1, agents: Sequence[int] | None = None) -> Event | None:
        """Run until a stop point or Breakpoint node fires (returns that event) or the
        tick ends (returns ``None``)."""
        while True:
            event = self._pull(dt, agents)
            if event is None:
                return None
            if self._stops(event):
                self.paused_at = event
                return event

    def quiet(self) -> bool:
        """Whether a tick starting now has nothing to stop at or report: no tick in
        progress, no stop point, no observer, and no Breakpoint node that would pause."""
        runner = self.runner
        if self._gen is not None or self.stop_points or runner.observers:
            return False
        if not self.break_on_breakpoint_nodes:
            return True
        kept = self._may_break
        if kept is None or kept[0] is not runner.tree:
            kept = self._may_break = (runner.tree, may_break(runner.tree))
        return not kept[1]

    def tick_quiet(self, dt: float = 0.1, agents: Sequence[int] | None = None) -> TickSummary:
        """One whole tick as the runner ticks without a debugger (its quiet tick): for a
        tick :meth:`quiet` found nothing to stop at. Returns its summary."""
        if self._gen is not None:
            raise RuntimeError("a tick is in progress: finish it first")
        runner = self.runner
        runner.debugging = False
        try:
            summary = runner.tick(dt, agents)
        finally:
            runner.debugging = True
        self.paused_at = None
        self.last_summary = summary
        return summary

    def finish_tick(self) -> TickSummary | None:
        """Run the current tick to its end, ignoring stop points."""
        while self._gen is not None:
            self._pull(0.1, None)
        return self.last_summary

    def _stops(self, event: Event) -> bool:
        if event.kind is EventKind.BREAKPOINT:
            return self.break_on_breakpoint_nodes
        return any(point.matches(event) for point in self.stop_points)


def may_break(tree: Tree) -> bool:
    """Whether ticking ``tree`` under a debugger may report a BREAKPOINT: it has a
    Breakpoint node (enabled or not: that is a parameter a reload may change), or a node
    type from outside btstudio's bt package, whose generator tick may report its own."""
    return any(_may_break(node) for node in tree.nodes)


def _may_break(node: Node) -> bool:
    return isinstance(node, Breakpoint) or not type(node).__module__.startswith("btstudio.bt.")


def _agents(agents: Sequence[int] | None) -> frozenset[int] | None:
    return None if agents is None else frozenset(int(a) for a in agents)
