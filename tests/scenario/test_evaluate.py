"""Reading metrics over windows, against hand-built sampled series and a real run."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.scenario.evaluate import evaluate, value_in, windows
from btstudio.scenario.probe import ProbeSeries
from btstudio.scenario.scenario_file import Expectation, Window

DT = 0.5


def _series() -> ProbeSeries:
    """Two species + all, ticks 0..8 (time 0..4 s)."""
    eaten = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [3, 1], [3, 1], [4, 1], [4, 1], [6, 1]])
    eaten = np.column_stack([eaten, eaten.sum(axis=1)]).astype(float)
    flee = np.array([[0, 0], [0, 0], [0, 0], [2, 0], [4, 1], [6, 2], [6, 3], [6, 3], [6, 3]])
    total = np.array([[0, 0], [2, 1], [4, 2], [6, 3], [8, 4], [10, 5], [12, 6], [14, 7], [16, 8]])
    to_all = lambda a: np.column_stack([a, a.sum(axis=1)]).astype(float)  # noqa: E731
    streak = to_all(
        np.array([[0, 0], [1, 0], [2, 0], [3, 0], [0, 0], [1, 0], [2, 0], [3, 1], [4, 2]])
    )
    streak[:, 2] = streak[:, :2].max(axis=1)
    pol_n = to_all(np.arange(9)[:, None] * np.ones((1, 2)))
    pol_sum = to_all(np.cumsum(np.array([[0, 0]] + [[0.5, 1.0]] * 4 + [[1.0, 1.0]] * 4), axis=0))
    zeros = np.zeros((9, 3))
    return ProbeSeries(
        dt=DT,
        species=["a", "b"],
        counts=np.array([2.0, 1.0, 3.0]),
        series={
            "food_eaten": eaten,
            "corner_streak": streak,
            "polarization.sum": pol_sum,
            "polarization.n": pol_n,
            "outside_tank": zeros,
        },
        branches={"flee": to_all(flee)},
        branch_total=to_all(total),
        event_ticks={"tap": [2, 6]},
    )


def _exp(
    metric: str, species: str | None = "a", window: Window | None = None, **kw: object
) -> Expectation:
    return Expectation(metric, species, "at_least", 0.0, window or Window(), **kw)  # type: ignore[arg-type]


def test_a_count_is_the_increase_inside_the_window() -> None:
    probe = _series()
    assert evaluate(_exp("food_eaten"), probe) == 6
    assert evaluate(_exp("food_eaten", window=Window(0.0, 1.5)), probe) == 1  # rows 0..3
    assert evaluate(_exp("food_eaten", window=Window(1.5, 3.0)), probe) == 3  # rows 3..6
    assert evaluate(_exp("food_eaten", None, Window(1.0)), probe) == 6  # all fish from 1 s
    assert evaluate(_exp("food_eaten", "b", Window(3.0, 4.0)), probe) == 0


def test_branch_share_and_fish_seconds() -> None:
    probe = _series()
    share = _exp("share_in_branch", branch="flee", window=Window(1.0, 3.0))  # rows 2..6
    assert evaluate(share, probe) == pytest.approx(6 / 8)
    seconds = _exp("seconds_in_branch", "b", branch="flee")
    assert evaluate(seconds, probe) == pytest.approx(3 * DT)
    missing = _exp("share_in_branch", branch="rest")
    assert evaluate(missing, probe) == 0.0


def test_after_each_event_the_worst_window_counts() -> None:
    probe = _series()
    exp = _exp("food_eaten", window=Window(after_event="tap", within=1.0))
    assert windows(exp, probe) == [(2, 4), (6, 8)]
    assert value_in(exp, probe, 2, 4) == 2 and value_in(exp, probe, 6, 8) == 2
    at_most = Expectation("food_eaten", "a", "at_most", 0.0, Window(after_event="tap", within=0.5))
    assert [value_in(at_most, probe, a, b) for a, b in windows(at_most, probe)] == [0, 0]
    late = _exp("food_eaten", window=Window(after_event="drop_food", within=1.0))
    assert evaluate(late, probe) is None  # no such event: no data, which never holds
    assert not late.holds(None)


def test_means_and_the_longest_corner_stay_inside_the_window() -> None:
    probe = _series()
    assert evaluate(_exp("polarization"), probe) == pytest.approx((0.5 * 4 + 4) / 8)
    assert evaluate(_exp("polarization", window=Window(2.0)), probe) == pytest.approx(1.0)
    assert evaluate(_exp("max_corner_stuck_s"), probe) == pytest.approx(4 * DT)
    # from 3.5 s (row 7) the streak inside the window is one tick, although it is 4 long
    assert evaluate(_exp("max_corner_stuck_s", window=Window(3.5)), probe) == pytest.approx(DT)
    assert evaluate(_exp("count", None), probe) == 3


def test_worst_and_holds_follow_the_comparator() -> None:
    least = Expectation("count", None, "at_least", 5.0)
    most = Expectation("count", None, "at_most", 5.0)
    equal = Expectation("count", None, "equals", 5.0)
    assert least.worse(3.0, 7.0) == 3.0 and most.worse(3.0, 7.0) == 7.0
    assert equal.worse(4.0, 7.0) == 7.0
    assert least.holds(5.0) and not least.holds(4.99)
    assert most.holds(5.0) and not most.holds(5.01)
    assert equal.holds(5.0) and not equal.holds(5.1)
