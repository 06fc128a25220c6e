"""Per-fish radar radii: each fish's scan is the full-radius scan cut at its own radius."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.sim.radar import Radar, kdtree_neighbours


def _cut(
    full_index: np.ndarray, full_dist: np.ndarray, radii: np.ndarray, n: int
) -> tuple[np.ndarray, np.ndarray]:
    inside = full_dist < radii[:, None]
    return np.where(inside, full_index, n), np.where(inside, full_dist, np.inf)


@pytest.mark.parametrize("method", ["kdtree", "grid"])
@pytest.mark.parametrize("n", [3, 60, 700])
def test_per_fish_radius_is_the_full_scan_cut_at_each_radius(method: str, n: int) -> None:
    rng = np.random.default_rng(n)
    pos = rng.random((n, 3)) * [1.2, 0.5, 0.45]
    radii = rng.choice([0.0, 0.03, 0.12, 0.25], size=n)
    radar = Radar(max_neighbours=6, method=method)
    full = radar.neighbours(pos, 0.25)
    scan = radar.neighbours(pos, radii)
    index, dist = _cut(full.index, full.distance, radii, n)
    assert np.array_equal(scan.index, index)
    assert np.array_equal(scan.distance, dist)
    assert (scan.index[radii == 0] == n).all()
    assert scan.radius == radii.max()


def test_uniform_radius_array_matches_the_scalar_query() -> None:
    pos = np.random.default_rng(4).random((120, 3)) * 0.5
    a = kdtree_neighbours(pos, 0.1, 5)
    b = kdtree_neighbours(pos, np.full(120, 0.1), 5)
    assert np.array_equal(a.index, b.index) and np.array_equal(a.distance, b.distance)
