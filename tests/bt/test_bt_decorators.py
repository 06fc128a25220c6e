"""ForceStatus, FailAsRunning, Retry, Cooldown and Limit (FORMATS.md §2)."""

from __future__ import annotations

from bt_support import M, N, P, build, probe_registry, trace

from btstudio.bt import Status, TreeRunner


def test_force_status_replaces_finished_statuses_only() -> None:
    root = N(
        "f", "ForceStatus", M("a", "RUNNING", "FAILED", "SUCCESS", by="tick"), status="SUCCESS"
    )
    assert trace(root, 3) == [
        ("RUNNING", [("f", "RUNNING"), ("a", "RUNNING")], []),
        ("SUCCESS", [("f", "SUCCESS"), ("a", "FAILED")], []),
        ("SUCCESS", [("f", "SUCCESS"), ("a", "SUCCESS")], []),
    ]
    root = N("f", "ForceStatus", M("a", "SUCCESS", "ERROR", by="tick"), status="FAILED")
    assert [t[0] for t in trace(root, 2)] == ["FAILED", "ERROR"]


def test_fail_as_running_reports_running_and_the_child_starts_again() -> None:
    registry = probe_registry()
    root = N("f", "FailAsRunning", P("a", "FAILED", "SUCCESS"))
    log: list[tuple[str, str, int]] = []
    runner = TreeRunner(build(root, registry), 1, world=log)
    assert trace(root, 2, runner=runner) == [
        ("RUNNING", [("f", "RUNNING"), ("a", "FAILED")], []),
        ("RUNNING", [("f", "RUNNING"), ("a", "FAILED")], []),  # restarted: script from 0
    ]
    assert log == [("start", "a", 0), ("stop", "a", 0)] * 2


def test_retry_restarts_until_attempts_failures_then_fails() -> None:
    root = N("r", "Retry", M("a", "FAILED"), attempts=3)
    assert trace(root, 4) == [
        ("RUNNING", [("r", "RUNNING"), ("a", "FAILED")], []),
        ("RUNNING", [("r", "RUNNING"), ("a", "FAILED")], []),
        ("FAILED", [("r", "FAILED"), ("a", "FAILED")], []),
        ("RUNNING", [("r", "RUNNING"), ("a", "FAILED")], []),  # a fresh start
    ]


def test_retry_passes_success_and_error_through() -> None:
    root = N("r", "Retry", M("a", "FAILED", "SUCCESS", "ERROR", by="tick"), attempts=5)
    assert [t[0] for t in trace(root, 3)] == ["RUNNING", "SUCCESS", "ERROR"]


def test_cooldown_blocks_for_period_of_simulation_time() -> None:
    root = N("c", "Cooldown", M("a", "SUCCESS"), period=0.25)
    ticks = trace(root, 6, dt=0.1)
    # finishes at t=0.1: blocked while t < 0.35, i.e. at 0.2 and 0.3; again at 0.4
    assert ticks == [
        ("SUCCESS", [("c", "SUCCESS"), ("a", "SUCCESS")], []),
        ("FAILED", [("c", "FAILED")], []),
        ("FAILED", [("c", "FAILED")], []),
        ("SUCCESS", [("c", "SUCCESS"), ("a", "SUCCESS")], []),
        ("FAILED", [("c", "FAILED")], []),
        ("FAILED", [("c", "FAILED")], []),
    ]


def test_cooldown_period_boundary_is_exact_despite_float_sums() -> None:
    # 0.1 + 0.2 is 0.30000000000000004 in floats: the child must be ready at t=0.3
    root = N("c", "Cooldown", M("a", "SUCCESS"), period=0.2)
    assert [t[0] for t in trace(root, 4, dt=0.1)] == ["SUCCESS", "FAILED", "SUCCESS", "FAILED"]


def test_cooldown_depends_on_dt_and_starts_after_the_child_finishes() -> None:
    root = N("c", "Cooldown", M("a", "RUNNING", "SUCCESS"), period=1.0)
    # t=0.5 runs, t=1.0 done -> blocked until t=2.0
    assert [t[0] for t in trace(root, 5, dt=0.5)] == [
        "RUNNING",
        "SUCCESS",
        "FAILED",
        "RUNNING",
        "SUCCESS",
    ]
    # the same period with dt=0.25: done at 0.5 -> blocked at 0.75, 1.0, 1.25
    assert [t[0] for t in trace(root, 6, dt=0.25)] == [
        "RUNNING",
        "SUCCESS",
        "FAILED",
        "FAILED",
        "FAILED",
        "RUNNING",
    ]


def test_cooldown_failure_also_starts_the_period() -> None:
    root = N("c", "Cooldown", M("a", "FAILED"), period=0.15)
    assert [t[0] for t in trace(root, 4, dt=0.1)] == ["FAILED"] * 4
    assert [len(t[1]) for t in trace(root, 4, dt=0.1)] == [2, 1, 2, 1]


def test_limit_caps_running_agents_across_the_population() -> None:
    root = N("l", "Limit", M("a", "RUNNING", "RUNNING", "SUCCESS"), max_running=2)
    runner = TreeRunner(build(root), 4)
    first = runner.tick()
    assert list(first.statuses) == [Status.RUNNING, Status.RUNNING, Status.FAILED, Status.FAILED]
    assert list(first.node_status[1]) == [Status.RUNNING, Status.RUNNING, 0, 0]  # a not ticked
    second = runner.tick()
    assert list(second.statuses) == [Status.RUNNING, Status.RUNNING, Status.FAILED, Status.FAILED]
    third = runner.tick()  # 0 and 1 finish now; their slots free up from the next tick
    assert list(third.statuses) == [Status.SUCCESS, Status.SUCCESS, Status.FAILED, Status.FAILED]
    fourth = runner.tick()
    # agents 0 and 1 restart first (index order), 2 and 3 still wait
    assert list(fourth.statuses) == [Status.RUNNING, Status.RUNNING, Status.FAILED, Status.FAILED]


def test_limit_slots_are_held_by_agents_not_ticked_now() -> None:
    root = N("l", "Limit", M("a", "RUNNING"), max_running=1)
    runner = TreeRunner(build(root), 3)
    runner.tick(agents=[1])
    assert int(runner.tick(agents=[0, 2]).statuses.max()) == Status.FAILED
    assert runner.tick(agents=[1]).statuses.tolist() == [Status.RUNNING]


def test_inverter_swaps_success_and_failed_and_passes_running_and_error() -> None:
    root = N("i", "Inverter", M("a", "SUCCESS", "FAILED", "RUNNING", "ERROR", by="tick"))
    assert trace(root, 4) == [
        ("FAILED", [("i", "FAILED"), ("a", "SUCCESS")], []),
        ("SUCCESS", [("i", "SUCCESS"), ("a", "FAILED")], []),
        ("RUNNING", [("i", "RUNNING"), ("a", "RUNNING")], []),
        ("ERROR", [("i", "ERROR"), ("a", "ERROR")], []),
    ]


def test_inverter_inside_a_sequence_guards_on_a_negated_condition() -> None:
    # "not hungry -> wander": the sequence goes on while the condition fails
    root = N(
        "s",
        "Sequence",
        N("not_hungry", "Inverter", M("hungry", "FAILED", "SUCCESS", by="tick")),
        M("wander", "RUNNING"),
    )
    registry = probe_registry()
    assert trace(root, 2, registry=registry) == [
        (
            "RUNNING",
            [("s", "RUNNING"), ("not_hungry", "SUCCESS"), ("hungry", "FAILED")]
            + [("wander", "RUNNING")],
            [],
        ),
        # the sequence resumes at wander (it was RUNNING): the inverter is not ticked
        ("RUNNING", [("s", "RUNNING"), ("wander", "RUNNING")], []),
    ]
    assert build(N("i", "Inverter", M("a", "SUCCESS"))).root.type_name == "Inverter"
