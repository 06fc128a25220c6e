"""Step-debugging a whole session: pause the aquarium inside a tree's tick.

A :class:`SessionDebugger` (``SessionDebugger.attach(session)``) keeps one bt
:class:`~btstudio.bt.debugger.Debugger` and one :class:`~btstudio.bt.timeline.Timeline`
per tree slot. ``session.step()`` then ticks the trees through the debuggers; when one
stops (a Breakpoint node reached by some fish, honouring its ``enabled`` and
``condition``; or a stop point before/after a node) the step returns *paused* in the
middle of that tree's tick. The debugger drives the session's step phases
(:mod:`btstudio.engine.session_step`) like the plain step does, only pulling each tree's
events one at a time. The rest of the step — the other nodes of that tick, the other
trees, then steering, physics, needs and animation — is done by :meth:`resume` (to the
next pause or the end of the step), :meth:`step_node` (one event) or :meth:`step_tick`
(finish this step, run the next one, hold at its end). A hot reload while paused
inside a step waits for the end of that step. Because the trees only write
intents and physics runs once every tree has ticked, the world is consistent while paused.

A debugger that never pauses pulls the same events in the same order as a plain tick, so
the run is identical to one without a debugger (same seed, same world). A tree whose tick
has nothing to stop at - no stop points, no observers, and "break on Breakpoint nodes"
off or no Breakpoint node in the tree (:meth:`~btstudio.bt.debugger.Debugger.quiet`) -
ticks as it does without a debugger, the runner's quiet tick (no events; the timeline
is fed from its summary all the same), so a studio that only watches pays the plain
step's cost. That choice is made as each tree's tick starts: a stop point set from the
GUI (on the simulation thread, between steps) takes effect from the next step, and one
set while paused inside a step from the next tree tick that starts (the paused tick runs
the event path and sees it at once). Step node always runs the event path.

Between steps the debugger may also *hold* (:meth:`pause`, or the end of a
:meth:`step_tick`): then ``paused`` is true with no event; ``step()`` refuses to run
until :meth:`resume` (or :meth:`step_node` / :meth:`step_tick`) releases it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from btstudio.bt.debugger import Debugger, StopPoint
from btstudio.bt.events import Event
from btstudio.bt.runner import TickSummary
from btstudio.bt.timeline import Timeline
from btstudio.engine.session import Session
from btstudio.engine.session_step import SessionStep
from btstudio.engine.tree_slot import TreeSlot
from btstudio.steering.debug import StepDebug

# how one tree's tick is pulled: (the event it stopped at, or None with the tick's summary)
Pull = Callable[[Debugger, float], tuple[Event | None, TickSummary | None]]


def _to_stop(dbg: Debugger, dt: float) -> tuple[Event | None, TickSummary | None]:
    """Run the tree's tick to its next stop (or its end): a tick with nothing to stop at
    as the runner's quiet tick."""
    if dbg.quiet():
        return None, dbg.tick_quiet(dt)
    event = dbg.resume(dt)
    return event, dbg.last_summary


def _one_event(dbg: Debugger, dt: float) -> tuple[Event | None, TickSummary | None]:
    """Advance the tree's tick by one event."""
    event = dbg.step(dt)
    return event, dbg.last_summary


def _to_end(dbg: Debugger, dt: float) -> tuple[Event | None, TickSummary | None]:
    """Finish the tree's tick ignoring stops (a new tick nobody observes: quietly)."""
    if dbg.in_tick:
        return None, dbg.finish_tick()
    return None, dbg.runner.tick(dt) if dbg.runner.observers else dbg.tick_quiet(dt)


@dataclass(frozen=True)
class PauseLocation:
    """Where a paused step stands: tree, node, event kind and the fish concerned."""

    tree: str
    node_id: str | None  # None: held between two steps
    kind: str  # "breakpoint" | "entered" | "returned" | "aborted" | "step end"
    fish: tuple[int, ...]  # world indices of the fish of the event
    tick: int  # the session tick being stepped (steps done before it)

    def describe(self) -> str:
        """One line for a status bar: ``tree › node (kind) · fish 2, 5``."""
        if self.node_id is None:
            return f"held after tick {self.tick}"
        fish = ", ".join(str(f) for f in self.fish[:8]) + (" …" if len(self.fish) > 8 else "")
        return f"{self.tree} › {self.node_id} ({self.kind}) · fish {fish}"


class SessionDebugger:
    """Pausable stepping of a :class:`~btstudio.engine.session.Session`."""

    @classmethod
    def attach(cls, session: Session, timeline_ticks: int = 600) -> SessionDebugger:
        """The session's debugger, attached now when it has none (idempotent): from now
        on ``session.step()`` runs through it."""
        if isinstance(session.debugger, SessionDebugger):
            return session.debugger
        if session.debugger is not None:
            raise RuntimeError("another step driver is attached to this session")
        debugger = cls(session, timeline_ticks)
        session.debugger = debugger
        return debugger

    def __init__(self, session: Session, timeline_ticks: int = 600) -> None:
        self.session = session
        self.timeline_ticks = timeline_ticks
        self.break_on_breakpoints = True
        self.debuggers: dict[str, Debugger] = {}
        self.timelines: dict[str, Timeline] = {}
        for slot in session.trees.values():
            self._attach(slot, [])
        self.held = False
        self._step: SessionStep | None = None  # the suspended step; None: between steps
        self._steering_debug = False
        self._event: Event | None = None
        self._event_slot: str | None = None
        self._after_step: list[Callable[[], object]] = []

    def _attach(self, slot: TreeSlot, points: list[StopPoint]) -> None:
        dbg = Debugger(slot.runner)
        dbg.break_on_breakpoint_nodes = self.break_on_breakpoints
        for point in points:
            if point.node_id in slot.tree.by_id:
                dbg.stop_points.append(point)
        self.debuggers[slot.name] = dbg
        self.timelines[slot.name] = Timeline(slot.runner, self.timeline_ticks)

    def close(self) -> None:
        """Finish a paused step and release every runner."""
        if self.in_step:
            self._run(_to_end)
        self.held = False
        for name, dbg in self.debuggers.items():
            dbg.detach()
            self.timelines[name].detach()

    # -- state --------------------------------------------------------------------------
    @property
    def in_step(self) -> bool:
        """Whether a step is suspended inside a tree's tick."""
        return self._step is not None

    @property
    def paused(self) -> bool:
        """Suspended inside a step, or held between two steps."""
        return self.in_step or self.held

    @property
    def location(self) -> PauseLocation | None:
        """Where the run is paused (``None`` when it is not)."""
        tick = self.session.tick
        if self._event is not None and self._event_slot is not None:
            slot = self.session.trees[self._event_slot]
            fish = tuple(int(f) for f in slot.fish[np.asarray(self._event.agents, np.intp)])
            return PauseLocation(
                self._event_slot, self._event.node.id, self._event.kind.name.lower(), fish, tick
            )
        if self.held:
            return PauseLocation("", None, "step end", (), tick)
        return None

    def statuses(self, fish: int) -> dict[str, int]:
        """``{node_id: status}`` of the fish's tree this tick (so far, when paused inside
        its tick; else its last tick). Unvisited nodes are left out."""
        slot, agent = self.session.slot_of_fish(fish)
        runner = slot.runner
        if self.debuggers[slot.name].in_tick:
            column = runner.ctx.node_status[:, agent]
        elif runner.last_summary is not None:
            column = runner.last_summary.node_status[:, agent]
        else:
            return {}
        return {n.id: int(column[n.index]) for n in slot.tree.nodes if column[n.index]}

    def timeline(self, fish: int) -> tuple[Timeline, int]:
        """The timeline of the fish's tree and its agent index there."""
        slot, agent = self.session.slot_of_fish(fish)
        return self.timelines[slot.name], agent

    # -- stop points --------------------------------------------------------------------
    def set_break_on_breakpoints(self, on: bool) -> None:
        """Whether Breakpoint nodes pause (stop points always do)."""
        self.break_on_breakpoints = bool(on)
        for dbg in self.debuggers.values():
            dbg.break_on_breakpoint_nodes = self.break_on_breakpoints

    def break_before(self, tree: str, node_id: str, fish: list[int] | None = None) -> StopPoint:
        """Pause before ``node_id`` of ``tree`` runs (for the given world fish, or any)."""
        return self.debuggers[tree].break_before(node_id, self._agents(tree, fish))

    def break_after(self, tree: str, node_id: str, fish: list[int] | None = None) -> StopPoint:
        """Pause after ``node_id`` of ``tree`` returned (for the given world fish, or any)."""
        return self.debuggers[tree].break_after(node_id, self._agents(tree, fish))

    def clear(self, tree: str | None = None) -> None:
        """Remove the stop points of one tree, or of all."""
        for name, dbg in self.debuggers.items():
            if tree is None or name == tree:
                dbg.clear()

    def _agents(self, tree: str, fish: list[int] | None) -> list[int] | None:
        if fish is None:
            return None
        slot_fish = self.session.trees[tree].fish
        agents = [int(a) for f in fish for a in np.flatnonzero(slot_fish == f)]
        if len(agents) != len(fish):
            raise KeyError(f"not every fish of {fish} runs tree '{tree}'")
        return agents

    # -- stepping ------------------------------------------------------------------------
    def step(self, debug: bool = False) -> StepDebug | None:
        """``session.step``: a new step, run to its end or to the first pause."""
        if self.paused:
            raise RuntimeError("the session is paused: resume, step_node or step_tick")
        self._start(debug)
        return self._run(_to_stop)

    def pause(self) -> None:
        """Hold the run at the next step boundary (now, when between steps)."""
        if not self.in_step:
            self.held = True

    def resume(self) -> StepDebug | None:
        """Run to the next pause or the end of the step (releasing a hold)."""
        if self.held and not self.in_step:
            self.held = False
            return None
        return self._run(_to_stop)

    def step_node(self) -> StepDebug | None:
        """Advance by one event of a tree's tick (starting a step when held)."""
        if not self.in_step:
            self.held = False
            self._start(self._steering_debug)
        result = self._run(_one_event)
        if not self.in_step:
            self.held = True  # the step ended on this event: stay paused at its end
        return result

    def step_tick(self) -> StepDebug | None:
        """Finish this step (ignoring stops), then run the next one and hold at its end
        (a stop inside it still pauses there)."""
        if self.in_step:
            self._run(_to_end)
        self.held = False
        self._start(self._steering_debug)
        result = self._run(_to_stop)
        if not self.in_step:
            self.held = True
        return result

    def _start(self, debug: bool) -> None:
        self._steering_debug = debug
        self._step = self.session.start_step(debug)

    def _run(self, pull: Pull) -> StepDebug | None:
        """Pull the trees' events with ``pull`` until one stops (the step stays
        suspended) or every tree ticked; then end the step (steering, physics,
        animation) and run the calls waiting for its end."""
        step = self._step
        assert step is not None
        dt = self.session.world.dt
        self._event = self._event_slot = None
        while (slot := step.next_tree) is not None:
            event, summary = pull(self.debuggers[slot.name], dt)
            if event is not None:
                self._event, self._event_slot = event, slot.name
                return None
            assert summary is not None
            step.tree_ticked(summary)
        self._step = None
        record = step.finish()
        calls, self._after_step = self._after_step, []
        for call in calls:
            call()
        return record

    # -- hot reload ------------------------------------------------------------------------
    def after_step(self, call: Callable[[], object]) -> None:
        """Run ``call`` once the suspended step has ended (e.g. a hot reload)."""
        self._after_step.append(call)

    def slot_added(self, slot: TreeSlot) -> None:
        """Debug a slot that joined the session (no stop points yet)."""
        self._attach(slot, [])

    def slot_removed(self, name: str) -> None:
        """Release the debugger and timeline of a slot that left the session."""
        if name in self.debuggers:
            self.debuggers.pop(name).detach()
            self.timelines.pop(name).detach()

    def after_reload(self, slot: TreeSlot) -> None:
        """Re-attach to the slot's new runner, keeping stop points whose nodes remain;
        the timeline keeps its history (of the nodes that remain, when nodes changed)."""
        old = self.debuggers.pop(slot.name)
        timeline = self.timelines.pop(slot.name)
        timeline.detach()
        same_nodes = [n.id for n in timeline.runner.tree.nodes] == [n.id for n in slot.tree.nodes]
        self._attach(slot, list(old.stop_points))
        if same_nodes:
            self.timelines[slot.name].detach()
            timeline.runner = slot.runner
            slot.runner.tick_listeners.append(timeline.record)
            self.timelines[slot.name] = timeline
        else:  # structure changed: the nodes that remain keep their history
            kept = {
                n.index: slot.tree.by_id[n.id].index
                for n in timeline.runner.tree.nodes
                if n.id in slot.tree.by_id
            }
            self.timelines[slot.name].carry_over(timeline, kept)


__all__ = ["PauseLocation", "SessionDebugger"]
