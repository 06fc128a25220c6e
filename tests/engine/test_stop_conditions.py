"""Studio breakpoints as debugger stop points: per fish, conditional, never in the tree."""

from __future__ import annotations

import numpy as np
from scenarios import build_session

from btstudio.bt import Leaf, leaf_spec, register_leaf
from btstudio.bt.status import FAILED, SUCCESS
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.engine.node_types import make_registry
from btstudio.engine.session_debugger import SessionDebugger
from btstudio.engine.stop_conditions import StudioBreakpoint, sync_stops
from btstudio.registry import NodeKind


@leaf_spec("IsEvenFish", NodeKind.CONDITION, "Test", "succeeds for even fish")
class IsEvenFish(Leaf):
    def update(self, ctx, agents):  # type: ignore[no-untyped-def]
        fish = ctx.world.fish[agents]
        return np.where(fish % 2 == 0, SUCCESS, FAILED)


def _session():  # type: ignore[no-untyped-def]
    registry = make_registry()
    register_leaf(registry, IsEvenFish)
    even = NodeData(
        "even_seq",
        "Sequence",
        children=[
            NodeData("even", "IsEvenFish"),
            NodeData("w_even", "Wander", params={"profile": "roam"}),
        ],
    )
    odd = NodeData("w_odd", "Wander", params={"profile": "roam"})
    tree = TreeData("split", NodeData("root", "PrioritySelector", children=[even, odd]))
    s = build_session(
        [("neon_tetra", 6)],
        trees={"split": tree},
        registry=registry,
        tree_for={"neon_tetra": "split"},
    )
    assert s.tree_of_species == ["split"]
    return s


def _pauses(s, steps: int = 6) -> list[tuple[int, ...]]:  # type: ignore[no-untyped-def]
    seen = []
    for _ in range(steps):
        s.step()
        while s.debugger.in_step:
            seen.append(s.debugger.location.fish)
            s.debugger.resume()
    return seen


def test_a_breakpoint_with_a_fish_filter_fires_only_for_that_fish() -> None:
    s = _session()
    SessionDebugger.attach(s)
    assert sync_stops(s, "split", [StudioBreakpoint("w_odd", fish=2)]) == []
    assert _pauses(s) == []  # fish 2 is even: it never reaches w_odd
    assert sync_stops(s, "split", [StudioBreakpoint("w_odd", fish=3)]) == []
    seen = _pauses(s, 3)
    assert len(seen) == 3 and all(3 in fish for fish in seen)
    assert all(f % 2 == 1 for fish in seen for f in fish)  # only odd fish get there


def test_a_condition_in_the_breakpoint_language() -> None:
    s = _session()
    SessionDebugger.attach(s)
    sync_stops(s, "split", [StudioBreakpoint("w_even", condition="tick >= 4")])
    s.step()
    ticks = []
    for _ in range(6):
        while s.debugger.in_step:
            ticks.append(s.tick)
            s.debugger.resume()
        s.step()
    assert ticks and min(ticks) >= 3  # the session's tick counts steps done before it


def test_sync_replaces_only_its_own_stop_points_and_reports_what_it_cannot_set() -> None:
    s = _session()
    debugger = SessionDebugger.attach(s)
    own = debugger.break_before("split", "root")
    problems = sync_stops(
        s,
        "split",
        [
            StudioBreakpoint("nowhere"),
            StudioBreakpoint("w_odd", fish=99),
            StudioBreakpoint("w_odd", condition="open('x')"),
            StudioBreakpoint("w_even", enabled=False),
        ],
    )
    assert len(problems) == 3
    assert problems[0] == "breakpoint on 'nowhere': no such node runs in 'split'"
    assert "fish #99 does not run 'split'" in problems[1]
    assert debugger.debuggers["split"].stop_points == [own]
    sync_stops(s, "split", [StudioBreakpoint("w_odd")])
    sync_stops(s, "split", [StudioBreakpoint("w_even")])
    points = debugger.debuggers["split"].stop_points
    assert points[0] is own and [p.node_id for p in points[1:]] == ["w_even"]
