"""RandomSelector (seeded, weighted, per-agent streams) and Concurrent."""

from __future__ import annotations

import numpy as np
from bt_support import M, N, build, trace

from btstudio.bt import Status, TreeRunner


def _picks(seed: int, agents: int, ticks: int, weights: list[float] | None = None) -> np.ndarray:
    params = {} if weights is None else {"weights": weights}
    root = N(
        "r", "RandomSelector", M("a", "SUCCESS"), M("b", "SUCCESS"), M("c", "SUCCESS"), **params
    )
    runner = TreeRunner(build(root), agents, seed=seed)
    out = []
    for _ in range(ticks):
        summary = runner.tick()
        visited = summary.node_status[1:, :] != 0  # rows a, b, c
        assert (visited.sum(axis=0) == 1).all()  # exactly one child per agent
        out.append(visited.argmax(axis=0))
    return np.array(out)


def test_same_seed_same_picks_other_seed_other_picks() -> None:
    first = _picks(7, 50, 10)
    assert (first == _picks(7, 50, 10)).all()
    assert (first != _picks(8, 50, 10)).any()
    assert len(np.unique(first)) == 3


def test_weights_set_the_odds_and_zero_weight_is_never_picked() -> None:
    picks = _picks(0, 4000, 5, weights=[1.0, 3.0, 0.0])
    share_b = (picks == 1).mean()
    assert 0.72 < share_b < 0.78
    assert not (picks == 2).any()


def test_a_running_pick_is_ticked_again_without_a_new_pick() -> None:
    root = N(
        "r",
        "RandomSelector",
        M("a", "RUNNING", "RUNNING", "SUCCESS"),
        M("b", "RUNNING", "RUNNING", "SUCCESS"),
    )
    for seed in range(5):
        runner = TreeRunner(build(root), 1, seed=seed)
        ticks = trace(root, 4, runner=runner)
        child = ticks[0][1][1][0]
        assert [t[1] for t in ticks[:3]] == [
            [("r", "RUNNING"), (child, "RUNNING")],
            [("r", "RUNNING"), (child, "RUNNING")],
            [("r", "SUCCESS"), (child, "SUCCESS")],
        ]
        assert [t[0] for t in ticks[:3]] == ["RUNNING", "RUNNING", "SUCCESS"]


def test_agent_draws_do_not_depend_on_the_population() -> None:
    together = _picks(3, 20, 6)
    alone = []
    for agent in range(20):
        root = N("r", "RandomSelector", M("a", "SUCCESS"), M("b", "SUCCESS"), M("c", "SUCCESS"))
        runner = TreeRunner(build(root), 1, seed=3, uids=[agent])
        column = []
        for _ in range(6):
            column.append(int((runner.tick().node_status[1:, 0] != 0).argmax()))
        alone.append(column)
    assert (together == np.array(alone).T).all()


def test_concurrent_ticks_every_child_and_runs_while_any_runs() -> None:
    root = N(
        "c",
        "Concurrent",
        M("a", "SUCCESS"),
        M("b", "RUNNING", "SUCCESS"),
        M("d", "RUNNING", "RUNNING", "SUCCESS"),
    )
    assert trace(root, 3) == [
        ("RUNNING", [("c", "RUNNING"), ("a", "SUCCESS"), ("b", "RUNNING"), ("d", "RUNNING")], []),
        ("RUNNING", [("c", "RUNNING"), ("a", "SUCCESS"), ("b", "SUCCESS"), ("d", "RUNNING")], []),
        # b finished last tick and starts again; d finishes
        ("RUNNING", [("c", "RUNNING"), ("a", "SUCCESS"), ("b", "RUNNING"), ("d", "SUCCESS")], []),
    ]
    done = N("c", "Concurrent", M("a", "SUCCESS"), M("b", "SUCCESS"))
    assert trace(done, 1)[0][0] == "SUCCESS"


def test_concurrent_fails_at_threshold_and_aborts_running_children() -> None:
    root = N(
        "c",
        "Concurrent",
        M("a", "RUNNING"),
        M("b", "RUNNING", "FAILED"),
        M("d", "FAILED"),
        M("e", "RUNNING"),
        failure_threshold=2,
    )
    assert trace(root, 2) == [
        (
            "RUNNING",
            [
                ("c", "RUNNING"),
                ("a", "RUNNING"),
                ("b", "RUNNING"),
                ("d", "FAILED"),
                ("e", "RUNNING"),
            ],
            [],
        ),
        # second failure at d: e is not ticked; a and e (still RUNNING) are aborted
        (
            "FAILED",
            [("c", "FAILED"), ("a", "RUNNING"), ("b", "FAILED"), ("d", "FAILED")],
            ["a", "e"],
        ),
    ]


def test_concurrent_default_threshold_is_one() -> None:
    root = N("c", "Concurrent", M("a", "FAILED"), M("b", "RUNNING"))
    assert trace(root, 1) == [("FAILED", [("c", "FAILED"), ("a", "FAILED")], [])]


def test_concurrent_error_returns_error_at_once_and_aborts_the_others() -> None:
    root = N("c", "Concurrent", M("a", "RUNNING"), M("b", "RUNNING", "ERROR"), M("d", "RUNNING"))
    assert trace(root, 2) == [
        ("RUNNING", [("c", "RUNNING"), ("a", "RUNNING"), ("b", "RUNNING"), ("d", "RUNNING")], []),
        ("ERROR", [("c", "ERROR"), ("a", "RUNNING"), ("b", "ERROR")], ["a", "d"]),
    ]
    assert Status.ERROR.name == "ERROR"
