"""Time travel in a running session: always recording, rewind to any tick, forks.

A :class:`TimeMachine` listens to a :class:`~btstudio.engine.session.Session`'s steps
(``session.step_listeners``). It keeps, per :class:`Branch`, a snapshot every ``every``
ticks (arrays shared with the previous snapshot when unchanged), the branch's inputs
(every user event and hot reload with its tick; never dropped) and a
:class:`~btstudio.engine.tick_history.TickHistory` record per tick. Memory is bounded:
past ``budget_bytes`` the oldest snapshots go (the seekable range then starts later).

:meth:`TimeMachine.seek` restores the nearest snapshot at or before a tick and
re-simulates forward (the recorded events pending again, the recorded reloads applied
before their ticks, any debugger bypassed - a never-pausing debugger changes nothing),
so the world, the trees' per-agent state and the statuses are those of that tick, bit
for bit. Stepping on from a rewound tick replays the branch; a user event or tree edit
made while rewound *forks*: a new branch starts at that tick and the old one is kept in
:attr:`TimeMachine.branches` until discarded.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from btstudio.doc.tree_data import TreeData
from btstudio.engine.recording import Recording, Reload, SourceFile
from btstudio.engine.session import Session
from btstudio.engine.session_log import LogRing
from btstudio.engine.snapshot import Snapshot, capture, restore
from btstudio.engine.tick_history import TickHistory, take_record
from btstudio.engine.user_events import UserEvent

DEFAULT_EVERY = 30  # ticks between snapshots: a seek re-simulates at most 29 steps
DEFAULT_BUDGET = 192 * 1024 * 1024


def _same_tree(a: TreeData, b: TreeData) -> bool:
    return a is b or a == b


@dataclass
class Branch:
    """One timeline: its snapshots, inputs and history from ``start`` to ``head``."""

    start: int
    head: int
    snapshots: dict[int, Snapshot] = field(default_factory=dict)
    events: list[UserEvent] = field(default_factory=list)
    reloads: list[tuple[int, TreeData]] = field(default_factory=list)
    history: TickHistory = field(default_factory=TickHistory)
    label: str = "main"
    files: dict[int, bytes] = field(default_factory=dict)  # snapshots of an opened recording
    # what snapshot_bytes has counted: snapshots by id, arrays by id -> [array, holders]
    _counted: dict[int, Snapshot] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    _arrays: dict[int, list[Any]] = field(
        default_factory=dict, init=False, repr=False, compare=False
    )
    _bytes: int = field(default=0, init=False, repr=False, compare=False)

    @property
    def first(self) -> int:
        """The earliest tick that can be shown (its oldest snapshot)."""
        return min(self.snapshots) if self.snapshots else self.head

    @property
    def snapshot_bytes(self) -> int:  # in memory (file snapshots are compressed bytes)
        """Bytes of the distinct arrays the snapshots hold (shared ones once). Counted
        as snapshots come and go, not summed again: the recorder asks after every
        snapshot, and a long session holds hundreds of them."""
        live = {id(snap): snap for snap in self.snapshots.values()}
        counted = self._counted
        for key in [key for key in counted if key not in live]:
            self._count(counted.pop(key), -1)
        for key, snap in live.items():
            if key not in counted:
                counted[key] = snap
                self._count(snap, 1)
        return self._bytes

    def _count(self, snap: Snapshot, sign: int) -> None:
        arrays = self._arrays
        for array in snap.arrays:
            held = arrays.get(id(array))
            if held is None:
                held = arrays[id(array)] = [array, 0]
                self._bytes += array.nbytes
            held[1] += sign
            if held[1] == 0:
                del arrays[id(array)]
                self._bytes -= array.nbytes


class TimeMachine:
    """Always-on recording and rewind for one session (see the module docstring)."""

    def __init__(
        self,
        session: Session,
        every: int = DEFAULT_EVERY,
        budget_bytes: int = DEFAULT_BUDGET,
        history_ticks: int = 18_000,
        sources: tuple[SourceFile, list[SourceFile], list[SourceFile], str | None] | None = None,
    ) -> None:
        self.session = session
        self.every = max(1, int(every))
        self.budget_bytes = budget_bytes
        self.sources = sources
        self.branch = Branch(session.tick, session.tick, history=TickHistory(history_ticks))
        self.branch.events = [*session.events, *session.pending]
        self.branch.reloads = list(session.reloads)
        self.branches: list[Branch] = [self.branch]
        self.forked: list[Callable[[Branch, Branch], None]] = []  # (old, new) listeners
        self.replayer: object = None  # the Replayer of an opened recording
        self.log = LogRing()  # the trees' Log records by tick, for the Log panel
        session_log = getattr(session, "log", None)
        if session_log is not None and hasattr(session_log, "sinks"):
            session_log.sinks.append(self.log.add)
        self._seeking = False
        self._last: Snapshot | None = None
        self._snapshot_now()
        self.branch.history.add(take_record(session))
        session.step_listeners.append(self.after_step)

    def close(self) -> None:
        """Stop recording (the branches stay)."""
        if self.after_step in self.session.step_listeners:
            self.session.step_listeners.remove(self.after_step)
        sinks = getattr(getattr(self.session, "log", None), "sinks", [])
        if self.log.add in sinks:
            sinks.remove(self.log.add)

    # -- recording -----------------------------------------------------------------------

    @property
    def tick(self) -> int:
        return self.session.tick

    @property
    def rewound(self) -> bool:
        """Whether the session stands before its branch's head (a replay of it)."""
        return self.session.tick < self.branch.head

    def after_step(self) -> None:
        """Called by the session at the end of every step."""
        s = self.session
        if not self._seeking:
            self._sync(s.tick - 1)
        b, tick = self.branch, s.tick
        b.history.add(take_record(s))
        self.log.commit(s)
        if tick > b.head:
            b.head = tick
            b.events = [*s.events, *s.pending]
            b.reloads = list(s.reloads)
        if tick % self.every == 0 and tick not in b.snapshots:
            self._snapshot_now()
        if not self._seeking:
            self.apply_due_reloads()

    def sync(self) -> None:
        """Take in user events and tree edits made between steps (the studio calls this
        right after one): at the head they extend the branch, while rewound they fork."""
        self._sync(self.session.tick)

    def _sync(self, tick: int) -> None:
        s, b = self.session, self.branch
        if tick >= b.head:
            b.events = [*s.events, *s.pending]
            b.reloads = list(s.reloads)
            return
        start = self._divergence()
        if start is not None:
            self.fork_now(start)

    def _snapshot_now(self) -> None:
        self._last = capture(self.session, previous=self._last)
        self.branch.snapshots[self.session.tick] = self._last
        self._trim()

    def _trim(self) -> None:
        b = self.branch
        while len(b.snapshots) > 2 and b.snapshot_bytes > self.budget_bytes:
            oldest = min(b.snapshots)
            del b.snapshots[oldest]
            b.history.drop_before(min(b.snapshots))

    def apply_due_reloads(self) -> None:
        """While replaying a branch: its recorded tree edits due before the next step."""
        s, b = self.session, self.branch
        done = len(s.reloads)
        while done < len(b.reloads) and b.reloads[done][0] <= s.tick:
            s.reload_tree(b.reloads[done][1])
            if len(s.reloads) == done:
                break
            done = len(s.reloads)

    def _divergence(self) -> int | None:
        """The tick of the first user event or tree edit the branch does not have."""
        s, b = self.session, self.branch
        ticks: list[int] = []
        for i, event in enumerate(s.events):
            if i >= len(b.events) or b.events[i] != event:
                ticks.append(event.tick)
                break
        for j, (t, data) in enumerate(s.reloads):
            if j >= len(b.reloads) or b.reloads[j][0] != t or not _same_tree(b.reloads[j][1], data):
                ticks.append(t)
                break
        return min(ticks) if ticks else None

    def fork_now(self, start: int | None = None) -> Branch:
        """Start a new branch at ``start`` (default: now) holding what the session did
        since; the current branch is kept as it was."""
        s, old = self.session, self.branch
        start = s.tick if start is None else min(start, s.tick)
        s.pending = []  # the old branch's future inputs are not this one's
        new = Branch(
            start=start,
            head=s.tick,
            snapshots={t: snap for t, snap in old.snapshots.items() if t <= start},
            events=list(s.events),
            reloads=list(s.reloads),
            history=old.history.copy_until(start),
            label=f"fork at tick {start}",
            files={t: p for t, p in old.files.items() if t <= start},
        )
        self.branch = new
        self.branches.append(new)
        self.log.drop_after(start)
        for listener in self.forked:
            listener(old, new)
        return new

    # -- seeking -------------------------------------------------------------------------

    def seek(self, tick: int) -> int:
        """Show ``tick`` (clamped to the branch's range); returns steps re-simulated."""
        b, s = self.branch, self.session
        tick = max(b.first, min(int(tick), b.head))
        debugger = s.debugger
        while debugger is not None and debugger.in_step:  # finish a paused step first
            debugger.resume()
        base = max(t for t in [*b.snapshots, *b.files] if t <= tick)
        runners = {name: slot.runner for name, slot in s.trees.items()}
        if not (s.tick <= tick and s.tick >= base and self._on_branch()):
            self._restore(base)
        steps = self._forward(tick)
        if debugger is not None:
            for name, slot in s.trees.items():
                if slot.runner is not runners.get(name):  # the tree of another time
                    debugger.after_reload(slot)
            debugger.pause()  # hold here: Continue replays the branch from this tick
        return steps

    def _on_branch(self) -> bool:
        s, b = self.session, self.branch
        return s.events == b.events[: len(s.events)] and len(s.reloads) <= len(b.reloads)

    def _restore(self, tick: int) -> None:
        s, b = self.session, self.branch
        if tick not in b.snapshots:  # a snapshot of the opened recording's file
            self._restore_file(tick)
            return
        restore(b.snapshots[tick])
        s.pending = [e for e in b.events if e.tick >= tick]
        s.events = [e for e in b.events if e.tick < tick]
        self._last = b.snapshots[tick]

    def _restore_file(self, tick: int) -> None:
        from btstudio.engine.replay import Replayer

        replayer = self.replayer
        if not isinstance(replayer, Replayer):
            raise ValueError("file snapshots need the recording's replayer")
        replayer.restore_payload(self.branch.files[tick])
        self.session.pending = [e for e in self.branch.events if e.tick >= tick]
        self._last = None

    def _forward(self, tick: int) -> int:
        s = self.session
        steps = 0
        debugger, s.debugger = s.debugger, None
        # timelines and other tick listeners saw these ticks already: mute them
        runners = {name: slot.runner for name, slot in s.trees.items()}
        listeners = {name: list(slot.runner.tick_listeners) for name, slot in s.trees.items()}
        for slot in s.trees.values():
            slot.runner.tick_listeners.clear()
        self._seeking = True
        try:
            self.apply_due_reloads()
            while s.tick < tick:
                s.step()
                self.apply_due_reloads()
                steps += 1
        finally:
            self._seeking = False
            s.debugger = debugger
            for name, slot in s.trees.items():
                if slot.runner is runners[name]:
                    slot.runner.tick_listeners[:] = listeners[name]
                else:
                    runners[name].tick_listeners[:] = listeners[name]
        return steps

    def step_back(self) -> int:
        """One tick back (Shift+F10)."""
        return self.seek(self.session.tick - 1)

    def step_back_event(self) -> int:
        """One node event back (Shift+F11) with the debugger attached: re-run the step
        up to the event before the one the session is paused at (at a step boundary: the
        last event of the previous step). Returns the events stepped through."""
        s = self.session
        debugger = s.debugger
        if debugger is None:
            self.step_back()
            return 0
        if debugger.in_step:
            tick, here = s.tick, debugger.location
        else:
            tick, here = s.tick - 1, None
        tick = max(tick, self.branch.first)
        self.seek(tick)
        count = 0
        while True:  # count the events of that step up to ``here`` (or its end)
            debugger.step_node()
            count += 1
            if not debugger.in_step or debugger.location == here:
                break
        self.seek(tick)
        for _ in range(count - 1):
            debugger.step_node()
        return count - 1

    def switch(self, branch: Branch) -> None:
        """Make ``branch`` current and show its head."""
        self.branch = branch
        self.seek(branch.head)

    def discard(self, branch: Branch) -> None:
        """Forget a branch that is not the current one."""
        if branch is self.branch:
            raise ValueError("the current branch cannot be discarded")
        self.branches.remove(branch)

    # -- saving --------------------------------------------------------------------------

    def recording(self) -> Recording:
        """The current branch from tick 0 to its head as a :class:`Recording` (needs the
        session's input texts, ``sources``); the session is left at its head."""
        from btstudio.doc.tree_save import dump_tree
        from btstudio.engine.snapshot_file import to_payload
        from btstudio.engine.state_hash import state_hash

        if self.sources is None:
            raise ValueError("this session's input files are not known")
        b, s = self.branch, self.session
        if s.tick != b.head:
            self.seek(b.head)
        aquarium, species, trees, tree = self.sources
        natural = sum(p.count for p in s.aquarium.population)
        return Recording(
            seed=s.seed,
            dt=s.world.dt,
            aquarium=aquarium,
            species=list(species),
            trees=list(trees),
            fish=None if s.world.fish.n == natural else s.world.fish.n,
            radar=s.steering.radar.method,
            animate=s.animate,
            tree=tree,
            ticks=b.head,
            state_hash=state_hash(s),
            events=list(b.events),
            reloads=[Reload(t, d.name, dump_tree(d)) for t, d in b.reloads],
            snapshots={t: to_payload(snap) for t, snap in b.snapshots.items() if t > 0},
        )

    @classmethod
    def of_recording(
        cls, rec: Recording, name: str = "<recording>", **kwargs: object
    ) -> TimeMachine:
        """A machine over a fresh session of ``rec`` (at tick 0) whose branch is the
        recorded run: its events and reloads, head at its last tick, the file's snapshots
        to seek from. The recording itself never changes: edits and events fork."""
        from btstudio.engine.replay import Replayer, session_from_recording

        session = session_from_recording(rec, name)
        replayer = Replayer(session, rec, name)
        sources = (rec.aquarium, list(rec.species), list(rec.trees), rec.tree)
        machine = cls(session, sources=sources, **kwargs)  # type: ignore[arg-type]
        b = machine.branch
        b.events, b.reloads, b.head = list(rec.events), list(replayer.reloads), rec.ticks
        b.files, b.label = dict(rec.snapshots), f"recording {name}"
        machine.replayer = replayer
        return machine

    @property
    def nbytes(self) -> int:
        """Memory held by the current branch: snapshots plus history."""
        return self.branch.snapshot_bytes + self.branch.history.nbytes
