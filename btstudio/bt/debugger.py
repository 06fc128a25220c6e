"""Step-debugging a population tick by consuming its event stream.

The :class:`Debugger` drives :meth:`TreeRunner.tick_events` and simply stops pulling
when it wants to pause: before a node (its ENTERED event), after it (RETURNED), at a
Breakpoint node (BREAKPOINT) — each optionally for chosen agents only — or after one
event (:meth:`step`). While paused the tick is suspended inside the generator; the world
is untouched by the rest of the tick until the debugger pulls on. Runner observers still
receive every event the debugger pulls.
"""

from __future__ import annotations

from collections.abc import Generator, Sequence
from dataclasses import dataclass

import numpy as np

from btstudio.bt.events import Event, EventKind
from btstudio.bt.runner import TickSummary, TreeRunner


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

    def finish_tick(self) -> TickSummary | None:
        """Run the current tick to its end, ignoring stop points."""
        while self._gen is not None:
            self._pull(0.1, None)
        return self.last_summary

    def _stops(self, event: Event) -> bool:
        if event.kind is EventKind.BREAKPOINT:
            return self.break_on_breakpoint_nodes
        return any(point.matches(event) for point in self.stop_points)


def _agents(agents: Sequence[int] | None) -> frozenset[int] | None:
    return None if agents is None else frozenset(int(a) for a in agents)
