"""The fish layer's compiled kernels equal their numpy formulations exactly."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.fish.kernels import flow_waypoints, nearest_others
from btstudio.fish.navigation import NavGrid


def _nearest_others_numpy(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """The all-pairs numpy formulation the kernel replaced (the oracle)."""
    m = points.shape[0]
    diff = points[None, :, :] - points[:, None, :]
    d = np.sqrt(
        diff[..., 0] * diff[..., 0] + diff[..., 1] * diff[..., 1] + diff[..., 2] * diff[..., 2]
    )
    d[np.arange(m), np.arange(m)] = np.inf
    order = np.argsort(d, axis=1, kind="stable")[:, : min(k, m - 1)]
    return np.take_along_axis(d, order, axis=1), order


@pytest.mark.parametrize("m", [2, 3, 7, 48])
@pytest.mark.parametrize("k", [1, 2, 4, 60])
def test_nearest_others_equals_stable_argsort(m: int, k: int) -> None:
    rng = np.random.default_rng(m * 100 + k)
    for _ in range(20):
        points = rng.uniform(0.0, 1.0, (m, 3))
        points[rng.integers(0, m, m // 2)] = points[0]  # coincident fish: ties at 0
        if m > 3:
            points[1] = points[2] + [0.1, 0.0, 0.0]  # equal distances
            points[3] = points[2] - [0.1, 0.0, 0.0]
        got_d, got_j = nearest_others(points, k)
        want_d, want_j = _nearest_others_numpy(points, k)
        assert np.array_equal(got_j, want_j)
        assert np.array_equal(got_d, want_d)


def test_nearest_others_nan_sorts_last() -> None:
    points = np.array([[0.0, 0, 0], [np.nan, 0, 0], [0.2, 0, 0], [0.1, 0, 0]])
    got_d, got_j = nearest_others(points, 3)
    want_d, want_j = _nearest_others_numpy(points, 3)
    assert np.array_equal(got_j, want_j)
    assert np.array_equal(got_d, want_d, equal_nan=True)


def test_flow_waypoints_equal_the_gather_loop() -> None:
    grid = NavGrid.build(
        np.array([0.6, 0.4, 0.3]), np.array([[0.3, 0.1, 0.15]]), np.array([0.08]), 0.015, 0.025
    )
    field = grid.flow_field(np.array([0.55, 0.05, 0.05]))
    rng = np.random.default_rng(3)
    pos = rng.uniform(-0.05, 0.7, (200, 3))  # some outside the grid: clamped
    for steps in (0, 1, 2, 5):
        ijk = grid.cell_of(pos)
        for _ in range(max(1, steps)):
            ijk = field.next_cell[ijk[:, 0], ijk[:, 1], ijk[:, 2]]
        want = grid.centre_of(ijk)
        got = flow_waypoints(pos, grid.cell_size, field.next_cell, steps)
        assert np.array_equal(got, want)
        assert np.array_equal(field.waypoint(pos, steps), want)
    assert flow_waypoints(np.zeros((0, 3)), grid.cell_size, field.next_cell, 2).shape == (0, 3)
