"""PrioritySelector in both modes, aborts with stop hooks, ERROR (FORMATS.md §2)."""

from __future__ import annotations

from bt_support import M, N, P, build, probe_registry, trace

from btstudio.bt import TreeRunner


def test_first_success_or_running_wins_and_all_failed_fails() -> None:
    root = N("p", "PrioritySelector", M("a", "FAILED"), M("b", "SUCCESS"), M("c", "SUCCESS"))
    assert trace(root, 1) == [
        ("SUCCESS", [("p", "SUCCESS"), ("a", "FAILED"), ("b", "SUCCESS")], [])
    ]
    root = N("p", "PrioritySelector", M("a", "FAILED"), M("b", "FAILED"))
    assert trace(root, 1) == [("FAILED", [("p", "FAILED"), ("a", "FAILED"), ("b", "FAILED")], [])]


def test_default_mode_is_reevaluate() -> None:
    tree = build(N("p", "PrioritySelector", M("a", "FAILED")))
    assert tree.root.params["mode"] == "reevaluate"


def test_reevaluate_starts_at_first_child_and_aborts_the_previous_runner() -> None:
    # a fails twice, then succeeds: b was RUNNING and is aborted at tick 3
    root = N(
        "p",
        "PrioritySelector",
        M("a", "FAILED", "FAILED", "SUCCESS", by="tick"),
        M("b", "RUNNING"),
        mode="reevaluate",
    )
    assert trace(root, 4) == [
        ("RUNNING", [("p", "RUNNING"), ("a", "FAILED"), ("b", "RUNNING")], []),
        ("RUNNING", [("p", "RUNNING"), ("a", "FAILED"), ("b", "RUNNING")], []),
        ("SUCCESS", [("p", "SUCCESS"), ("a", "SUCCESS")], ["b"]),
        ("SUCCESS", [("p", "SUCCESS"), ("a", "SUCCESS")], []),
    ]


def test_reevaluate_aborts_when_a_higher_child_starts_running() -> None:
    root = N(
        "p",
        "PrioritySelector",
        M("a", "FAILED", "RUNNING", by="tick"),
        M("b", "RUNNING"),
    )
    assert trace(root, 3) == [
        ("RUNNING", [("p", "RUNNING"), ("a", "FAILED"), ("b", "RUNNING")], []),
        ("RUNNING", [("p", "RUNNING"), ("a", "RUNNING")], ["b"]),
        ("RUNNING", [("p", "RUNNING"), ("a", "RUNNING")], []),
    ]


def test_resume_goes_straight_back_to_the_running_child() -> None:
    root = N(
        "p",
        "PrioritySelector",
        M("a", "FAILED", "SUCCESS", by="tick"),
        M("b", "RUNNING", "RUNNING", "FAILED"),
        M("c", "SUCCESS"),
        mode="resume",
    )
    assert trace(root, 4) == [
        ("RUNNING", [("p", "RUNNING"), ("a", "FAILED"), ("b", "RUNNING")], []),
        # a would succeed now, but resume does not look at it
        ("RUNNING", [("p", "RUNNING"), ("b", "RUNNING")], []),
        # b fails: go on with the children after it
        ("SUCCESS", [("p", "SUCCESS"), ("b", "FAILED"), ("c", "SUCCESS")], []),
        ("SUCCESS", [("p", "SUCCESS"), ("a", "SUCCESS")], []),
    ]


def test_error_returns_error_at_once_and_aborts_the_running_child() -> None:
    root = N(
        "p",
        "PrioritySelector",
        M("a", "FAILED", "ERROR", by="tick"),
        M("b", "RUNNING"),
        M("c", "SUCCESS"),
    )
    assert trace(root, 2) == [
        ("RUNNING", [("p", "RUNNING"), ("a", "FAILED"), ("b", "RUNNING")], []),
        ("ERROR", [("p", "ERROR"), ("a", "ERROR")], ["b"]),
    ]


def test_nested_abort_reaches_running_descendants_and_calls_their_stop_hooks() -> None:
    registry = probe_registry()
    root = N(
        "p",
        "PrioritySelector",
        M("guard", "FAILED", "SUCCESS", by="tick"),
        N(
            "seq",
            "Sequence",
            P("x", "SUCCESS"),
            N("inner", "Concurrent", P("y", "RUNNING"), P("z", "RUNNING")),
        ),
    )
    log: list[tuple[str, str, int]] = []
    runner = TreeRunner(build(root, registry), 1, world=log)
    ticks = trace(root, 2, runner=runner)
    assert ticks[0] == (
        "RUNNING",
        [
            ("p", "RUNNING"),
            ("guard", "FAILED"),
            ("seq", "RUNNING"),
            ("x", "SUCCESS"),
            ("inner", "RUNNING"),
            ("y", "RUNNING"),
            ("z", "RUNNING"),
        ],
        [],
    )
    assert ticks[1] == (
        "SUCCESS",
        [("p", "SUCCESS"), ("guard", "SUCCESS")],
        ["inner", "seq", "y", "z"],
    )
    assert log == [
        ("start", "x", 0),
        ("stop", "x", 0),
        ("start", "y", 0),
        ("start", "z", 0),
        ("abort", "y", 0),
        ("abort", "z", 0),  # descendants first, in child order
    ]
    # nothing is left RUNNING for the agent
    assert not runner.state.running[:, 0].any()


def test_abort_events_come_deepest_first() -> None:
    from btstudio.bt import EventKind

    root = N(
        "p",
        "PrioritySelector",
        M("guard", "FAILED", "SUCCESS", by="tick"),
        N("seq", "Sequence", N("r", "Retry", M("x", "RUNNING"), attempts=2)),
    )
    runner = TreeRunner(build(root), 1)
    runner.tick()
    events = list(_drain(runner.tick_events()))
    aborted = [e.node.id for e in events if e.kind is EventKind.ABORTED]
    assert aborted == ["x", "r", "seq"]


def _drain(gen):  # type: ignore[no-untyped-def]
    while True:
        try:
            yield next(gen)
        except StopIteration:
            return
