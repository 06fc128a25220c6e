"""One session step as explicit phases, and what may drive a session's steps.

A step of :class:`~btstudio.engine.session.Session` has three phases (ARCHITECTURE.md
"Intents, then physics"):

1. ``session.start_step(debug)`` applies the due user events and refreshes perception,
   and returns a :class:`SessionStep`;
2. every tree ticks once, in order: ``step.next_tree`` is the slot to tick next and
   ``step.tree_ticked(summary)`` books its tick (leaf errors, branch statistics);
3. ``step.finish()`` runs steering, physics, needs and animation once every tree ticked.

The plain ``session.step()`` runs the three phases straight through; a step debugger
runs phase 2 event by event and may stop between two events (the world is consistent
then, since trees only write intents). A :class:`StepDriver` attached as
``session.debugger`` takes over ``session.step()``. This module knows neither the
session nor the debugger, so neither imports the other's module to talk through it.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Protocol

from btstudio.bt.runner import TickSummary
from btstudio.engine.tree_slot import TreeSlot
from btstudio.steering.debug import StepDebug


class SessionStep:
    """A step between its first and last phase (see the module docstring)."""

    def __init__(
        self,
        slots: list[TreeSlot],
        booked: Callable[[TreeSlot, TickSummary], None],
        finish: Callable[[bool], StepDebug | None],
        debug: bool,
    ) -> None:
        self._remaining = list(slots)
        self._booked = booked
        self._finish = finish
        self.debug = debug
        self.finished = False

    @property
    def next_tree(self) -> TreeSlot | None:
        """The tree slot to tick next (``None`` once every tree ticked)."""
        return self._remaining[0] if self._remaining else None

    def tree_ticked(self, summary: TickSummary) -> None:
        """Book the tick of :attr:`next_tree` (its leaf errors and statistics)."""
        if not self._remaining:
            raise RuntimeError("every tree of this step has ticked already")
        self._booked(self._remaining.pop(0), summary)

    def finish(self) -> StepDebug | None:
        """The last phase: steering, physics, needs, animation (every tree ticked)."""
        if self._remaining:
            raise RuntimeError(f"tree '{self._remaining[0].name}' has not ticked in this step")
        if self.finished:
            raise RuntimeError("this step has finished already")
        self.finished = True
        return self._finish(self.debug)


class StepDriver(Protocol):
    """What ``session.debugger`` is: it runs ``session.step()`` and may suspend it."""

    @property
    def in_step(self) -> bool:
        """Suspended inside a step (between two phases or two tree events)."""
        ...

    @property
    def paused(self) -> bool:
        """Suspended inside a step, or held between two steps."""
        ...

    def step(self, debug: bool = False) -> StepDebug | None:
        """Run ``session.step()`` (to its end or the first pause)."""
        ...

    def after_step(self, call: Callable[[], object]) -> None:
        """Run ``call`` once the suspended step ended."""
        ...

    def after_reload(self, slot: TreeSlot) -> None:
        """The slot's tree was swapped (hot reload): follow its new runner."""
        ...

    def slot_added(self, slot: TreeSlot) -> None:
        """A tree slot joined the session (a tree assigned to some fish)."""
        ...

    def slot_removed(self, name: str) -> None:
        """The tree slot ``name`` left the session."""
        ...

    def resume(self) -> StepDebug | None:
        """Run on to the next pause or the end of the step (releasing a hold)."""
        ...

    def pause(self) -> None:
        """Hold the run at the next step boundary."""
        ...

    def step_node(self) -> StepDebug | None:
        """Advance by one event of a tree's tick (starting a step when held)."""
        ...

    @property
    def location(self) -> object:
        """Where the run is paused (``None`` when it is not); compared by equality."""
        ...

    def close(self) -> None:
        """Finish a suspended step and let the session step on its own again."""
        ...


__all__ = ["SessionStep", "StepDriver"]
