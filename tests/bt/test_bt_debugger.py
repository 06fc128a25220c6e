"""Event stream, Debugger stop points and stepping, Breakpoint nodes."""

from __future__ import annotations

from bt_support import M, N, build, trace

from btstudio.bt import Debugger, EventKind, Status, TreeRunner

TREE = N(
    "root",
    "Sequence",
    M("a", "SUCCESS"),
    N("bp", "Breakpoint", M("b", "RUNNING", "SUCCESS")),
    M("c", "SUCCESS"),
)


def _kinds(events):  # type: ignore[no-untyped-def]
    return [(e.kind.value, e.node.id, e.agents.tolist()) for e in events]


def test_observers_see_entered_returned_and_aborted_with_agent_indices() -> None:
    root = N("p", "PrioritySelector", M("g", "FAILED", "SUCCESS", by="tick"), M("x", "RUNNING"))
    runner = TreeRunner(build(root), 2)
    seen: list = []
    runner.observers.append(seen.append)
    runner.tick()
    runner.tick()
    assert _kinds(seen) == [
        ("entered", "p", [0, 1]),
        ("entered", "g", [0, 1]),
        ("returned", "g", [0, 1]),
        ("entered", "x", [0, 1]),
        ("returned", "x", [0, 1]),
        ("returned", "p", [0, 1]),
        ("entered", "p", [0, 1]),
        ("entered", "g", [0, 1]),
        ("returned", "g", [0, 1]),
        ("aborted", "x", [0, 1]),
        ("returned", "p", [0, 1]),
    ]
    assert seen[4].statuses.tolist() == [Status.RUNNING] * 2


def test_breakpoint_node_is_transparent_without_a_debugger() -> None:
    assert trace(TREE, 2) == [
        (
            "RUNNING",
            [("root", "RUNNING"), ("a", "SUCCESS"), ("bp", "RUNNING"), ("b", "RUNNING")],
            [],
        ),
        (
            "SUCCESS",
            [("root", "SUCCESS"), ("bp", "SUCCESS"), ("b", "SUCCESS"), ("c", "SUCCESS")],
            [],
        ),
    ]


def test_debugger_pauses_at_breakpoint_node_before_the_child() -> None:
    runner = TreeRunner(build(TREE), 1)
    debugger = Debugger(runner)
    event = debugger.resume()
    assert event is not None and event.kind is EventKind.BREAKPOINT and event.node.id == "bp"
    # paused: the child has not been ticked yet
    assert runner.ctx.node_status[runner.tree.node("b").index, 0] == 0
    assert debugger.in_tick
    assert debugger.resume() is None  # to the end of the tick
    assert debugger.last_summary is not None
    assert debugger.last_summary.visited(0) == [
        ("root", "RUNNING"),
        ("a", "SUCCESS"),
        ("bp", "RUNNING"),
        ("b", "RUNNING"),
    ]


def test_disabled_breakpoint_and_condition_select_agents() -> None:
    root = N("bp", "Breakpoint", M("b", "SUCCESS"), condition="agent == 2 or tick >= 2")
    runner = TreeRunner(build(root), 4)
    debugger = Debugger(runner)
    hit = debugger.resume()
    assert hit is not None and hit.agents.tolist() == [2]
    assert debugger.resume() is None
    hit = debugger.resume()
    assert hit is not None and hit.agents.tolist() == [0, 1, 2, 3]
    debugger.finish_tick()
    off = TreeRunner(build(N("bp", "Breakpoint", M("b", "SUCCESS"), enabled=False)), 1)
    assert Debugger(off).resume() is None


def test_condition_on_the_childs_previous_status() -> None:
    root = N(
        "bp", "Breakpoint", M("b", "RUNNING", "RUNNING", "SUCCESS"), condition="status == RUNNING"
    )
    debugger = Debugger(TreeRunner(build(root), 1))
    stops = []
    for _ in range(4):
        event = debugger.resume()
        stops.append(event is not None)
        debugger.finish_tick()
    # tick 1: no previous status; ticks 2 and 3: the child was RUNNING; tick 4: SUCCESS
    assert stops == [False, True, True, False]


def test_stop_points_before_and_after_a_node_for_one_agent() -> None:
    root = N("s", "Sequence", M("a", "SUCCESS"), M("b", "SUCCESS"))
    runner = TreeRunner(build(root), 3)
    debugger = Debugger(runner)
    debugger.break_before("b", agents=[1])
    debugger.break_after("a")
    first = debugger.resume()
    assert first is not None and (first.kind, first.node.id) == (EventKind.RETURNED, "a")
    second = debugger.resume()
    assert second is not None and (second.kind, second.node.id) == (EventKind.ENTERED, "b")
    assert debugger.resume() is None
    debugger.clear()
    assert debugger.resume() is None


def test_step_advances_one_event_and_the_trace_is_the_same_as_undebugged() -> None:
    runner = TreeRunner(build(TREE), 1)
    debugger = Debugger(runner)
    events = []
    while (event := debugger.step()) is not None:
        events.append(event)
    assert [(e.kind.value, e.node.id) for e in events] == [
        ("entered", "root"),
        ("entered", "a"),
        ("returned", "a"),
        ("entered", "bp"),
        ("breakpoint", "bp"),
        ("entered", "b"),
        ("returned", "b"),
        ("returned", "bp"),
        ("returned", "root"),
    ]
    debugger.detach()
    plain = TreeRunner(build(TREE), 1)
    plain.tick()
    summary = runner.tick()
    assert summary.visited(0) == plain.tick().visited(0)


def test_no_other_tick_while_paused() -> None:
    runner = TreeRunner(build(TREE), 1)
    debugger = Debugger(runner)
    debugger.step()
    try:
        runner.tick()
    except RuntimeError as exc:
        assert "tick is in progress" in str(exc)
    else:  # pragma: no cover
        raise AssertionError("expected RuntimeError")
    debugger.finish_tick()
    assert runner.tick_count == 1


def test_unobserved_ticks_materialise_no_events(monkeypatch) -> None:  # type: ignore[no-untyped-def]
    import btstudio.bt.node as node_module  # the one place events are made (Node.tick)

    made: list[object] = []

    class Counting(node_module.Event):  # type: ignore[name-defined,misc]
        def __init__(self, *args, **kwargs):  # type: ignore[no-untyped-def]
            made.append(args)
            super().__init__(*args, **kwargs)

    monkeypatch.setattr(node_module, "Event", Counting)
    runner = TreeRunner(build(TREE), 3)
    runner.tick()
    assert made == []
    runner.observers.append(lambda event: None)
    runner.tick()
    assert len(made) == 8  # entered + returned for root, a, bp, b
