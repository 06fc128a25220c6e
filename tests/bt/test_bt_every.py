"""PrioritySelector ``every``: interval re-planning (FORMATS.md §2, thesis §6.5).

Full per-tick traces (root status, visited nodes with their statuses, aborted ids) at
dt 0.1, so tick k runs at time k/10.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from bt_support import M, N, build, make_registry, trace

from btstudio.bt import BuildError, TreeRunner
from btstudio.doc.tree_file import load_tree
from btstudio.yamlio import LoadError

R, S, F = "RUNNING", "SUCCESS", "FAILED"


def test_resumes_the_running_child_until_t0_plus_every_then_evaluates_fully() -> None:
    root = N(
        "p",
        "PrioritySelector",
        M("a", F, S, S, S, S, F, by="tick"),
        M("b", R),
        every=0.3,
    )
    assert trace(root, 7) == [
        # t=0.1: full evaluation (t0 = 0.1), b left RUNNING
        (R, [("p", R), ("a", F), ("b", R)], []),
        # t=0.2, 0.3 < t0 + every: resume at b; a (now SUCCESS) is not looked at
        (R, [("p", R), ("b", R)], []),
        (R, [("p", R), ("b", R)], []),
        # t=0.4 >= t0 + every: full evaluation, a wins and b is aborted
        (S, [("p", S), ("a", S)], ["b"]),
        # no RUNNING child: every tick is a full evaluation
        (S, [("p", S), ("a", S)], []),
        # t=0.6: full evaluation, b starts again (t0 = 0.6)
        (R, [("p", R), ("a", F), ("b", R)], []),
        (R, [("p", R), ("b", R)], []),
    ]


def test_a_resumed_child_that_fails_goes_on_with_the_children_after_it() -> None:
    root = N(
        "p",
        "PrioritySelector",
        M("a", F, S, by="tick"),
        M("b", R, F),
        M("c", S),
        every=1.0,
    )
    assert trace(root, 3) == [
        (R, [("p", R), ("a", F), ("b", R)], []),
        # resumed at b, which fails: c (after it) is ticked, a (before it) is not
        (S, [("p", S), ("b", F), ("c", S)], []),
        # nothing RUNNING: full evaluation although t0 + every is far away
        (S, [("p", S), ("a", S)], []),
    ]


def test_a_resumed_tick_that_moves_to_a_later_child_keeps_t0() -> None:
    root = N(
        "p",
        "PrioritySelector",
        M("a", F, S, by="tick"),
        M("b", R, F),
        M("c", R),
        every=0.3,
    )
    assert trace(root, 5) == [
        (R, [("p", R), ("a", F), ("b", R)], []),  # t0 = 0.1
        (R, [("p", R), ("b", F), ("c", R)], []),  # resumed; c runs now
        (R, [("p", R), ("c", R)], []),  # t=0.3: resume at c
        (S, [("p", S), ("a", S)], ["c"]),  # t=0.4 = t0 + every: full evaluation
        (S, [("p", S), ("a", S)], []),
    ]


def test_the_interval_boundary_has_a_tolerance_of_1e_9() -> None:
    def ticks(every: float) -> list[list[str]]:
        root = N("p", "PrioritySelector", M("a", F, S, by="tick"), M("b", R), every=every)
        return [[node for node, _ in visited] for _, visited, _ in trace(root, 4)]

    full, resumed = ["p", "a"], ["p", "b"]
    # t0 = 0.1; the tick at t = 0.4 is full when 0.4 >= 0.1 + every - 1e-9
    assert ticks(0.3)[1:] == [resumed, resumed, full]
    assert ticks(0.3 + 5e-10)[1:] == [resumed, resumed, full]
    assert ticks(0.3 + 2e-9)[1:] == [resumed, resumed, resumed]
    assert ticks(0.2)[1:] == [resumed, full, full]


def test_a_node_that_starts_evaluates_fully() -> None:
    # the guard g interrupts p at t=0.3 (p is aborted); when p starts again at t=0.4 it
    # evaluates fully although its last full evaluation (t=0.1) is less than 10 s ago
    root = N(
        "root",
        "PrioritySelector",
        M("g", F, F, S, F, F, by="tick"),
        N("p", "PrioritySelector", M("a", F, F, F, S, S, by="tick"), M("b", R), every=10.0),
    )
    assert trace(root, 5) == [
        (R, [("root", R), ("g", F), ("p", R), ("a", F), ("b", R)], []),
        (R, [("root", R), ("g", F), ("p", R), ("b", R)], []),
        (S, [("root", S), ("g", S)], ["b", "p"]),
        (S, [("root", S), ("g", F), ("p", S), ("a", S)], []),
        (S, [("root", S), ("g", F), ("p", S), ("a", S)], []),
    ]


def test_every_zero_is_plain_reevaluate() -> None:
    kids = (M("a", F, S, F, F, S, F, by="tick"), M("b", R, R, F), M("c", R, S))
    plain = trace(N("p", "PrioritySelector", *kids), 12)
    assert trace(N("p", "PrioritySelector", *kids, every=0.0), 12) == plain
    assert trace(N("p", "PrioritySelector", *kids, mode="reevaluate", every=0), 12) == plain
    assert trace(N("p", "PrioritySelector", *kids, every=0.1), 12) == plain  # = dt


def test_agents_replan_on_their_own_schedules() -> None:
    root = N("p", "PrioritySelector", M("a", F, S, by="tick"), M("b", R), every=0.25)
    runner = TreeRunner(build(root), 2)
    runner.tick(0.1, agents=[0])  # agent 0: full evaluation at 0.1, b RUNNING
    runner.tick(0.1, agents=[1])  # agent 1: full evaluation at 0.2, b RUNNING
    summary = runner.tick(0.1)  # t = 0.3: both resume
    assert summary.visited(0) == summary.visited(1) == [("p", R), ("b", R)]
    summary = runner.tick(0.1)  # t = 0.4: agent 0 is due (0.1 + 0.25), agent 1 is not
    assert summary.visited(0) == [("p", S), ("a", S)]
    assert summary.aborted_ids(0) == ["b"]
    assert summary.visited(1) == [("p", R), ("b", R)]
    summary = runner.tick(0.1)  # t = 0.5: agent 1 is due (0.2 + 0.25)
    assert summary.visited(1) == [("p", S), ("a", S)]
    assert summary.aborted_ids(1) == ["b"]


def test_every_defaults_to_zero_and_needs_reevaluate() -> None:
    assert build(N("p", "PrioritySelector", M("a", S))).root.params["every"] == 0.0
    with pytest.raises(BuildError) as err:
        build(N("p", "PrioritySelector", M("a", S), mode="resume", every=0.5))
    assert str(err.value) == (
        "node 'p': 'every' (0.5) needs mode: reevaluate; a resume selector always resumes "
        "its running child"
    )
    build(N("p", "PrioritySelector", M("a", S), mode="resume", every=0))  # 0 is fine
    with pytest.raises(BuildError) as err:
        build(N("p", "PrioritySelector", M("a", S), every=-1))
    assert str(err.value) == "node 'p': 'every' must be >= 0, got -1"


def test_every_with_resume_is_a_located_error_at_the_parameter(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(
        "btstudio: tree/1\n"
        "name: t\n"
        "root:\n"
        "  id: p\n"
        "  type: PrioritySelector\n"
        "  params: {mode: resume, every: 0.5}\n"
        "  children:\n"
        "    - {id: a, type: Mock, params: {statuses: [RUNNING]}}\n"
    )
    with pytest.raises(LoadError) as err:
        load_tree(path, make_registry())
    assert err.value.lines() == [
        f"{path}:6:33: [node 'p'] 'every' (0.5) needs mode: reevaluate; a resume selector "
        "always resumes its running child"
    ]
