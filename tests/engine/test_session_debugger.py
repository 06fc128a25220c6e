"""Session step-debugging: Breakpoint nodes pause the step before their child (for the
fish the condition picks), stepping by event / tick, and an attached debugger that never
pauses (or is resumed) gives exactly the run without one."""

from __future__ import annotations

import numpy as np
import pytest
from scenarios import TREE, build_session

from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.engine.session import Session
from btstudio.engine.session_debugger import SessionDebugger

POP = [("neon_tetra", 5)]


def _tree_with_breakpoint(**params: object) -> TreeData:
    """The community tree with its Flee branch wrapped in a Breakpoint ``bp``."""
    tree = TREE.clone()
    flee = tree.root.children[0]
    assert flee.id == "flee"
    tree.root.children[0] = NodeData("bp", "Breakpoint", params=dict(params), children=[flee])
    return tree


def _session(tree: TreeData | None = None) -> Session:
    tree = tree or TREE
    return build_session(POP, seed=4, trees={tree.name: tree})


def _state(s: Session) -> tuple[np.ndarray, ...]:
    f = s.world.fish
    return (
        f.position.copy(),
        f.velocity.copy(),
        s.fish_world.needs.hunger.copy(),
        np.array([s.tick, s.world.rng.integers(1 << 30)]),
    )


def _same(a: tuple[np.ndarray, ...], b: tuple[np.ndarray, ...]) -> None:
    for x, y in zip(a, b, strict=True):
        np.testing.assert_array_equal(x, y)


def test_a_conditional_breakpoint_pauses_before_its_child_for_that_fish_only() -> None:
    s = _session(_tree_with_breakpoint(condition="agent == 2"))
    dbg = SessionDebugger.attach(s)
    before = s.world.fish.position.copy()
    s.step()
    assert dbg.paused and dbg.in_step
    loc = dbg.location
    assert loc is not None
    assert (loc.tree, loc.node_id, loc.kind, loc.fish, loc.tick) == (
        "community_fish",
        "bp",
        "breakpoint",
        (2,),
        0,
    )
    assert loc.describe() == "community_fish › bp (breakpoint) · fish 2"
    # paused before the child: the root and bp are entered, flee is not yet
    assert dbg.statuses(2) == {}  # nothing has returned yet
    np.testing.assert_array_equal(s.world.fish.position, before)  # no physics yet
    with pytest.raises(RuntimeError, match="paused"):
        s.step()


def test_step_node_advances_one_event() -> None:
    s = _session(_tree_with_breakpoint(condition="agent == 2"))
    dbg = SessionDebugger.attach(s)
    s.step()
    dbg.step_node()
    loc = dbg.location
    assert loc is not None and (loc.node_id, loc.kind) == ("flee", "entered")
    assert 2 in loc.fish
    dbg.step_node()
    loc = dbg.location
    assert loc is not None and (loc.node_id, loc.kind) == ("panic_check", "entered")
    dbg.step_node()
    loc = dbg.location
    assert loc is not None and (loc.node_id, loc.kind) == ("panic_check", "returned")
    statuses = dbg.statuses(2)
    assert statuses == {"panic_check": 2}  # FAILED: nothing frightens it at tick 1


def test_resume_completes_the_step_and_the_run_equals_one_without_a_debugger() -> None:
    plain = _session(_tree_with_breakpoint(condition="agent == 2"))
    debugged = _session(_tree_with_breakpoint(condition="agent == 2"))
    dbg = SessionDebugger.attach(debugged)
    pauses = 0
    for _ in range(30):
        plain.step()
        debugged.step()
        while dbg.paused:
            pauses += 1
            if pauses % 3 == 0:
                dbg.step_node()
                dbg.resume()
            else:
                dbg.resume()
        assert debugged.tick == plain.tick
    assert pauses >= 30  # fish 2 reaches the breakpoint every tick
    assert debugged.actions() == plain.actions()
    _same(_state(debugged), _state(plain))


def test_an_attached_debugger_that_never_pauses_gives_the_identical_run() -> None:
    plain = _session()
    debugged = _session()
    dbg = SessionDebugger.attach(debugged)
    dbg.break_before("community_fish", "flee_threat", fish=[0])  # fish 0 never panics
    for _ in range(40):
        plain.step()
        debugged.step()
        assert not dbg.paused
    _same(_state(debugged), _state(plain))


def test_disabled_breakpoints_and_the_toggle_never_pause() -> None:
    s = _session(_tree_with_breakpoint(enabled=False))
    dbg = SessionDebugger.attach(s)
    for _ in range(10):
        s.step()
        assert not dbg.paused
    t = _session(_tree_with_breakpoint())
    dbg = SessionDebugger.attach(t)
    dbg.set_break_on_breakpoints(False)
    for _ in range(10):
        t.step()
        assert not dbg.paused
    assert t.tick == 10


def test_step_tick_finishes_and_holds_at_the_end_of_the_next_step() -> None:
    s = _session(_tree_with_breakpoint(condition="agent == 2"))
    dbg = SessionDebugger.attach(s)
    s.step()
    dbg.set_break_on_breakpoints(False)
    dbg.step_tick()
    assert s.tick == 2 and dbg.held and not dbg.in_step
    loc = dbg.location
    assert loc is not None and loc.node_id is None and loc.describe() == "held after tick 2"
    dbg.resume()
    assert not dbg.paused
    s.step()
    assert s.tick == 3


def test_stop_points_for_one_fish_pause_before_and_after_a_node() -> None:
    s = _session()
    dbg = SessionDebugger.attach(s)
    dbg.break_after("community_fish", "panic_check", fish=[3])
    s.step()
    loc = dbg.location
    assert loc is not None and (loc.node_id, loc.kind) == ("panic_check", "returned")
    assert 3 in loc.fish
    assert dbg.statuses(3)["panic_check"] == 2
    dbg.clear()
    dbg.resume()
    assert not dbg.paused and s.tick == 1
    with pytest.raises(KeyError):
        dbg.break_before("community_fish", "panic_check", fish=[99])


def test_the_timeline_records_each_tick_of_the_selected_fish() -> None:
    s = _session()
    dbg = SessionDebugger.attach(s, timeline_ticks=8)
    for _ in range(12):
        s.step()
    timeline, agent = dbg.timeline(1)
    assert len(timeline) == 8
    assert timeline.ticks.tolist() == list(range(5, 13))
    status, _aborted = timeline.agent(agent)
    assert status.shape == (8, len(s.trees["community_fish"].tree.nodes))
    assert (status[:, 0] != 0).all()  # the root is visited every tick


def test_hot_reload_while_paused_waits_for_the_end_of_the_step() -> None:
    s = _session(_tree_with_breakpoint(condition="agent == 2"))
    dbg = SessionDebugger.attach(s)
    dbg.break_before("community_fish", "panic_check")
    s.step()
    assert dbg.in_step
    before = dbg.location
    assert s.reload_tree(TREE) == []  # the breakpoint goes, but not in this paused tick
    assert dbg.location == before and "bp" in s.trees["community_fish"].tree.by_id
    dbg.resume()  # -> the stop point before panic_check, same tick
    loc = dbg.location
    assert loc is not None and loc.node_id == "panic_check" and s.tick == 0
    dbg.resume()
    assert s.tick == 1 and not dbg.paused
    assert "bp" not in s.trees["community_fish"].tree.by_id  # swapped at the step's end
    s.step()  # the kept stop point fires on the new runner
    loc = dbg.location
    assert loc is not None and loc.node_id == "panic_check"
    dbg.resume()
    s.detach_debugger()
    s.step()
    assert s.tick == 3 and s.debugger is None


def test_the_timeline_keeps_its_history_across_a_reload_with_the_same_nodes() -> None:
    s = _session()
    dbg = SessionDebugger.attach(s)
    for _ in range(5):
        s.step()
    edited = TREE.clone()
    panic = edited.find("panic_check")
    assert panic is not None
    panic.name = "Scared?"
    s.reload_tree(edited)
    s.step()
    timeline, _agent = dbg.timeline(0)
    assert timeline.ticks.tolist() == [1, 2, 3, 4, 5, 6]
    s.reload_tree(_tree_with_breakpoint(enabled=False))  # other nodes: the rest keep theirs
    s.step()
    timeline, _agent = dbg.timeline(0)
    assert timeline.ticks.tolist() == [1, 2, 3, 4, 5, 6, 7]
