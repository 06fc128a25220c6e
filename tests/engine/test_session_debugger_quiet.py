"""A session debugger with nothing to stop at ticks its trees quietly (the runner's
quiet tick, no events): the run and the timelines equal the event path's bit for bit,
and anything to stop at - a stop point, a Breakpoint node with "break on Breakpoint
nodes" on, an observer, Step node - brings the event path back, from the next tree tick
that starts."""

from __future__ import annotations

from collections.abc import Generator
from typing import Any

import numpy as np
import pytest
from scenarios import TREE, build_session

from btstudio.bt.debugger import Debugger
from btstudio.bt.events import Event
from btstudio.bt.runner import TickSummary, TreeRunner
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.engine.session import Session
from btstudio.engine.session_debugger import SessionDebugger

POP = [("neon_tetra", 9), ("dwarf_gourami", 4)]


def _session() -> Session:
    s = build_session(POP, seed=7)
    probe = TreeData(
        "probe",
        NodeData(
            "probe_root",
            "Sequence",
            children=[NodeData("probe_wander", "Wander", params={"profile": "roam"})],
        ),
    )
    s.assign_tree(probe, fish=[3, 10])  # two trees: the community tree and this one
    return s


def _count_event_ticks(monkeypatch: pytest.MonkeyPatch) -> dict[str, int]:
    """Count every runner's generator (event) ticks by tree (its root's id)."""
    counts: dict[str, int] = {}
    original = TreeRunner.tick_events

    def counting(
        self: TreeRunner, dt: float = 0.1, agents: Any = None
    ) -> Generator[Event, None, TickSummary]:
        counts[self.tree.root.id] = counts.get(self.tree.root.id, 0) + 1
        return original(self, dt, agents)

    monkeypatch.setattr(TreeRunner, "tick_events", counting)
    return counts


def _world(s: Session) -> list[np.ndarray]:
    f = s.world.fish
    return [f.position, f.velocity, s.fish_world.needs.hunger, s.fish_world.needs.stress]


def test_quiet_ticks_give_the_event_paths_run_and_timelines_bit_for_bit(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    counts = _count_event_ticks(monkeypatch)
    quiet, loud = _session(), _session()
    dq = SessionDebugger.attach(quiet, 300)
    dl = SessionDebugger.attach(loud, 300)
    for dbg in dl.debuggers.values():  # the event path, as before quiet ticks existed
        monkeypatch.setattr(dbg, "quiet", lambda: False)
    for _ in range(240):
        quiet.step()
    assert counts == {}  # not one event tick
    for _ in range(240):
        loud.step()
    assert counts == {"root": 240, "probe_root": 240}
    assert quiet.actions() == loud.actions()
    for a, b in zip(_world(quiet), _world(loud), strict=True):
        np.testing.assert_array_equal(a, b)
    assert set(dq.timelines) == set(dl.timelines) == {"community_fish", "probe"}
    aborts = 0
    for name, tq in dq.timelines.items():
        tl = dl.timelines[name]
        assert len(tq) == len(tl) == 240 and tq._count == tl._count == 240
        for mine, theirs in [(tq._status, tl._status), (tq._aborted, tl._aborted)]:
            assert mine is not None and theirs is not None
            assert mine.dtype == theirs.dtype and mine.tobytes() == theirs.tobytes()
        assert tq._tick.tobytes() == tl._tick.tobytes()
        assert tq._time.tobytes() == tl._time.tobytes()
        assert tq._aborted is not None
        aborts += int(tq._aborted.sum())
        summary_q = quiet.trees[name].runner.last_summary
        summary_l = loud.trees[name].runner.last_summary
        assert summary_q is not None and summary_l is not None
        assert summary_q.node_status.tobytes() == summary_l.node_status.tobytes()
    assert aborts > 0  # the comparison covers aborted rows too
    assert (
        dq.debuggers["community_fish"].last_summary
        is quiet.trees["community_fish"].runner.last_summary
    )


def test_a_stop_point_set_between_steps_pauses_the_next_step(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    counts = _count_event_ticks(monkeypatch)
    s = _session()
    dbg = SessionDebugger.attach(s)
    for _ in range(3):
        s.step()
    assert counts == {} and not dbg.paused
    dbg.break_before("probe", "probe_wander", fish=[10])  # as the GUI does, between steps
    s.step()
    loc = dbg.location
    assert loc is not None and (loc.tree, loc.node_id) == ("probe", "probe_wander")
    assert 10 in loc.fish
    assert counts == {"probe_root": 1}  # only the tree with a stop point runs events
    dbg.clear()
    dbg.resume()
    assert not dbg.paused and s.tick == 4
    s.step()
    assert counts == {"probe_root": 1}  # quiet again once the stop point is gone


def test_a_stop_point_set_inside_a_step_counts_from_the_next_tree_tick(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    counts = _count_event_ticks(monkeypatch)
    s = _session()
    dbg = SessionDebugger.attach(s)
    order = list(s.trees)
    assert order == ["community_fish", "probe"]
    first, second = (s.trees[n].runner for n in order)
    set_now: list[str] = []

    def set_stops(_summary: TickSummary) -> None:  # runs inside the step, after the tick
        if not set_now and s.tick == 2:
            set_now.append("done")
            dbg.break_before("community_fish", "flee")  # this tree ticked: next step
            dbg.break_before("probe", "probe_root")  # still to tick in this step: now

    first.tick_listeners.append(set_stops)
    s.step()
    s.step()
    s.step()  # tick 2: the listener sets both stop points while the step runs
    loc = dbg.location
    assert loc is not None and (loc.tree, loc.node_id, loc.tick) == ("probe", "probe_root", 2)
    dbg.resume()
    assert not dbg.paused and s.tick == 3
    s.step()  # tick 3: the community tree's stop point pauses its tick now
    loc = dbg.location
    assert loc is not None and (loc.tree, loc.node_id, loc.tick) == ("community_fish", "flee", 3)
    assert counts == {"probe_root": 1, "root": 1}  # probe ticks after it
    assert second.tick_count == 3


def _with_breakpoint() -> Session:
    tree = TREE.clone()
    flee = tree.root.children[0]
    tree.root.children[0] = NodeData("bp", "Breakpoint", params={"enabled": False}, children=[flee])
    return build_session([("neon_tetra", 5)], seed=4, trees={tree.name: tree})


def test_a_breakpoint_node_keeps_the_event_path_while_it_may_pause(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    counts = _count_event_ticks(monkeypatch)
    s = _with_breakpoint()
    dbg = SessionDebugger.attach(s)
    s.step()
    assert counts == {"root": 1}  # break on Breakpoint nodes: events
    dbg.set_break_on_breakpoints(False)
    s.step()
    s.step()
    assert counts == {"root": 1}  # nothing to stop at: quiet
    observed: list[Event] = []
    s.trees["community_fish"].runner.observers.append(observed.append)
    s.step()
    assert counts == {"root": 2} and observed  # an observer hears every event
    s.trees["community_fish"].runner.observers.clear()
    dbg.step_node()  # Step node: always one event at a time
    assert dbg.in_step and counts == {"root": 3}
    dbg.resume()
    assert s.tick == 5


def test_quiet_asks_for_every_reason_to_stop() -> None:
    s = _with_breakpoint()
    runner = s.trees["community_fish"].runner
    dbg = Debugger(runner)
    assert not dbg.quiet()  # a Breakpoint node (even a disabled one: a reload may enable it)
    dbg.break_on_breakpoint_nodes = False
    assert dbg.quiet()
    point = dbg.break_before("flee")
    assert not dbg.quiet()
    dbg.clear(point)
    runner.observers.append(lambda _e: None)
    assert not dbg.quiet()
    runner.observers.clear()
    assert dbg.step(0.05) is not None and dbg.in_tick
    assert not dbg.quiet()
    with pytest.raises(RuntimeError, match="in progress"):
        dbg.tick_quiet(0.05)
    dbg.finish_tick()
    assert dbg.quiet()
    summary = dbg.tick_quiet(0.05)
    assert runner.debugging and summary is runner.last_summary is dbg.last_summary
