"""The studio side of time travel: one :class:`TimeMachine` on the aquarium's session.

:class:`TimeTravel` creates the machine (it records the live session from then on) and
runs every command - seek, step back one tick or one node event, replay from here,
switch or discard a branch, pack a recording - on the simulation's thread between two
steps (``run_on_source``), like the debugger dock does. A poll timer takes a
:class:`TravelState` there (range, tick, branches, the selected fish's facts and history
series) and the panels draw the newest one; seeks requested while one is pending are
coalesced to the latest (dragging the scrubber never queues a backlog).
"""

from __future__ import annotations

import threading
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, QTimer, Signal

from btstudio.engine.fish_facts import FishFacts, fish_facts
from btstudio.engine.recording import Recording
from btstudio.engine.session_log import LogEntry
from btstudio.engine.tick_history import SERIES
from btstudio.engine.time_machine import TimeMachine

POLL_MS = 150


@dataclass
class TravelState:
    """What the time-travel panels show, taken on the simulation thread."""

    first: int
    head: int
    tick: int
    dt: float
    paused: bool
    branches: list[tuple[str, int, int]]  # (label, start, head)
    current: int
    event_ticks: list[int]
    reload_ticks: list[int]
    nbytes: int
    fish: int | None = None
    facts: FishFacts | None = None
    series: dict[str, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    log: list[LogEntry] | None = None  # None: unchanged since the last state
    log_dropped: int = 0
    population: Any = None  # population.Population of the front tree (population view on)


def take_state(
    machine: TimeMachine, fish: int | None, series_key: Any, log_total: int = -1
) -> TravelState:
    s, b = machine.session, machine.branch
    debugger = s.debugger
    state = TravelState(
        first=b.first,
        head=b.head,
        tick=s.tick,
        dt=s.world.dt,
        paused=bool(debugger is not None and debugger.paused),
        branches=[(x.label, x.start, x.head) for x in machine.branches],
        current=machine.branches.index(b),
        event_ticks=[e.tick for e in b.events],
        reload_ticks=[t for t, _d in b.reloads],
        nbytes=machine.nbytes,
        fish=fish,
        log=list(machine.log.entries) if machine.log.total != log_total else None,
        log_dropped=machine.log.dropped,
    )
    if fish is not None and 0 <= fish < s.world.fish.n:
        state.facts = fish_facts(s, fish)
        if series_key is not None:
            names = [*SERIES, *b.history.behaviours()]
            state.series = {name: b.history.series(name, fish) for name in names}
    return state


class TimeTravel(QObject):
    """Owns the studio's :class:`TimeMachine` (see the module docstring)."""

    changed = Signal(object)  # TravelState

    def __init__(
        self,
        window: Any,
        source: Any,
        run_on_source: Callable[[Callable[[], object]], None] | None = None,
        play: Callable[[], None] | None = None,
        sources: Any = None,
    ) -> None:
        super().__init__(window)
        self.window = window
        self.source = source
        self._run = run_on_source or (lambda call: call())
        self._play = play
        self.machine: TimeMachine | None = None
        self.state: TravelState | None = None
        self._incoming: TravelState | None = None
        self._seek_target: int | None = None
        self._series_key: tuple[Any, ...] | None = None
        self._log_total = -1
        self.population_tree: str | None = None  # the population view's tree, when on
        self._run(lambda: self._create(sources))
        self.timer = QTimer(self)
        self.timer.setInterval(POLL_MS)
        self.timer.timeout.connect(self.refresh)
        self.timer.start()

    def _create(self, sources: Any) -> None:
        self.machine = TimeMachine(self.source.session, sources=sources)

    # -- polling --------------------------------------------------------------------
    def refresh(self) -> None:
        fish = getattr(self.window, "selected_fish", None)
        fish = fish if isinstance(fish, int) else None

        def take() -> None:
            machine = self.machine
            if machine is None:
                return
            b = machine.branch
            key = (fish, id(b), b.head // 15, b.first)
            series_key = key if key != self._series_key else None
            state = take_state(machine, fish, series_key, self._log_total)
            if self.population_tree is not None:
                from btstudio.ui.timetravel.population import population_of

                state.population = population_of(machine, self.population_tree)
            self._incoming = state
            self._log_total = machine.log.total
            if series_key is not None:
                self._series_key = key

        self._run(take)
        state, self._incoming = self._incoming, None
        if state is not None:
            if not state.series and self.state is not None and self.state.fish == state.fish:
                state.series = self.state.series  # unchanged: keep the last computed
            self.state = state
            self.changed.emit(state)

    def _do(self, call: Callable[[TimeMachine], object]) -> None:
        def run() -> None:
            if self.machine is not None:
                call(self.machine)

        self._run(run)
        self._series_key = None
        self.refresh()

    # -- commands -------------------------------------------------------------------
    def seek(self, tick: int) -> None:
        """Show ``tick`` (the latest request wins while one is pending)."""
        pending = self._seek_target is not None
        self._seek_target = int(tick)
        if pending:
            return

        def run() -> None:
            target, self._seek_target = self._seek_target, None
            if self.machine is not None and target is not None:
                self.machine.seek(target)

        self._run(run)
        self.refresh()

    def step_back(self) -> None:
        """Shift+F10: one tick back."""
        self._do(lambda m: m.step_back())

    def step_back_event(self) -> None:
        """Shift+F11: one node event back."""
        self._do(lambda m: m.step_back_event())

    def live(self) -> None:
        """Jump to the head of the branch (held there)."""
        self._do(lambda m: m.seek(m.branch.head))

    def replay_from_here(self) -> None:
        """Continue: the branch replays from the shown tick (then runs live)."""

        def go(m: TimeMachine) -> None:
            debugger = m.session.debugger
            if debugger is not None:
                debugger.resume()

        self._do(go)
        if self._play is not None:
            self._play()

    def switch(self, index: int) -> None:
        self._do(lambda m: m.switch(m.branches[index]) if 0 <= index < len(m.branches) else None)

    def discard(self, index: int) -> None:
        def run(m: TimeMachine) -> None:
            if 0 <= index < len(m.branches) and m.branches[index] is not m.branch:
                m.discard(m.branches[index])

        self._do(run)

    def run_now(self, call: Callable[[], object], timeout: float = 30.0) -> None:
        """Run ``call`` on the simulation thread and wait for it (saving, opening)."""
        done = threading.Event()

        def run() -> None:
            try:
                call()
            finally:
                done.set()

        self._run(run)
        done.wait(timeout)
        self._series_key = None
        self._log_total = -1

    def recording(self, timeout: float = 30.0) -> Recording | None:
        """The current branch as a recording, packed on the simulation thread (waits)."""
        out: list[Recording] = []
        self.run_now(lambda: out.append(self.machine.recording()) if self.machine else None)
        return out[0] if out else None
