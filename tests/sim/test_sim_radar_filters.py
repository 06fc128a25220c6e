"""The radar's per-behaviour lists: filters (radius, field of view, species) before the cap.

Both radar methods (the compiled grid search and the numpy grid) must give the same
lists bit for bit, and both must equal a brute-force all-pairs answer.
"""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_array_equal

from btstudio.sim.radar import NeighbourFilters, Radar


def _filters(rng: np.random.Generator, n: int, width: int) -> NeighbourFilters:
    fov = rng.choice([360.0, 300.0, 180.0, 90.0], size=(n, width))
    return NeighbourFilters(
        rng.choice([0.0, 0.04, 0.12, 0.25], size=(n, width)),
        np.where(fov < 360.0, np.cos(np.radians(fov) / 2.0), -2.0),
        rng.integers(0, 2, size=(n, width)),
        rng.choice([0, 1, 3, 12], size=(n, width)),
    )


def _brute(
    pos: np.ndarray, fwd: np.ndarray, species: np.ndarray, f: NeighbourFilters
) -> list[list[tuple[float, int]]]:
    """Per list ``i * B + b``: every other fish passing the filter, nearest first, capped."""
    n, width = len(pos), f.width
    out = []
    for i in range(n):
        reach = max((f.radius[i, b] for b in range(width) if f.cap[i, b] > 0), default=0.0)
        for b in range(width):
            seen = []
            for j in range(n):
                o = pos[j] - pos[i]
                dd = (o[0] * o[0] + o[1] * o[1]) + o[2] * o[2]
                rb = f.radius[i, b]
                if j == i or not dd < reach * reach or not dd < rb * rb:
                    continue
                if f.kin[i, b] and species[j] != species[i]:
                    continue
                d = float(np.sqrt(dd))
                ahead = (o[0] * fwd[i, 0] + o[1] * fwd[i, 1]) + o[2] * fwd[i, 2]
                ch = f.cos_half[i, b]
                if ch >= -1.5 and d > 1e-12 and not ahead >= ch * d:
                    continue
                seen.append((dd, j))
            out.append([(float(np.sqrt(dd)), j) for dd, j in sorted(seen)[: f.cap[i, b]]])
    return out


@pytest.mark.parametrize(("n", "width"), [(1, 1), (2, 2), (80, 3), (400, 4)])
def test_both_methods_equal_the_brute_force_filter_then_cap(n: int, width: int) -> None:
    rng = np.random.default_rng(n)
    pos = rng.random((n, 3)) * [0.8, 0.4, 0.4]
    if n > 10:
        pos[5] = pos[6] = pos[7]  # coincident fish count whatever the field of view
    fwd = rng.normal(size=(n, 3))
    fwd /= np.linalg.norm(fwd, axis=1, keepdims=True)
    species = rng.integers(0, 3, n)
    filters = _filters(rng, n, width)
    kd = Radar(method="kdtree").flock_lists(pos, fwd, species, filters)
    grid = Radar(method="grid").flock_lists(pos, fwd, species, filters)
    for a, b in zip(kd, grid, strict=True):
        assert_array_equal(a, b)
    start, nb, dist = kd
    expect = _brute(pos, fwd, species, filters)
    assert len(start) == n * width + 1
    for s, want in enumerate(expect):
        part = slice(start[s], start[s + 1])
        got = list(zip(dist[part].tolist(), nb[part].tolist(), strict=True))
        assert got == want


def test_other_species_close_by_do_not_take_the_place_of_school_mates() -> None:
    """12 fish of another species 3 cm away, 5 mates 10-15 cm away (issue 16): a
    same-species filter with a cap of 12 keeps all 5 mates."""
    rng = np.random.default_rng(1)
    me = np.array([[0.5, 0.2, 0.2]])
    strangers = me + 0.03 * _unit(rng, 12)
    mates = me + rng.uniform(0.10, 0.15, (5, 1)) * _unit(rng, 5)
    pos = np.concatenate([me, strangers, mates])
    species = np.array([0] + [1] * 12 + [0] * 5)
    fwd = np.tile([1.0, 0.0, 0.0], (18, 1))
    filters = NeighbourFilters(
        np.full((18, 1), 0.2), np.full((18, 1), -2.0), np.ones((18, 1), dtype=np.int64),
        np.full((18, 1), 12, dtype=np.int64),
    )  # fmt: skip
    for method in ("kdtree", "grid"):
        start, nb, _ = Radar(method=method).flock_lists(pos, fwd, species, filters)
        assert sorted(nb[start[0] : start[1]].tolist()) == [13, 14, 15, 16, 17]


def _unit(rng: np.random.Generator, m: int) -> np.ndarray:
    v = rng.normal(size=(m, 3))
    return v / np.linalg.norm(v, axis=1, keepdims=True)


@pytest.mark.parametrize("reach", [0.03, 0.25])
def test_equal_distances_rank_by_index_whether_sorted_or_popped_from_the_heap(
    reach: float,
) -> None:
    # a shuffled lattice: many exactly equal distances. Reach 0.03 leaves each fish at most
    # 18 candidates (sorted whole), 0.25 all 215 others (more than SMALL: the heap)
    from btstudio.sim.radar_kernels import SMALL

    rng = np.random.default_rng(3)
    grid = np.stack(np.meshgrid(*[np.arange(6) * 0.02] * 3, indexing="ij"), -1).reshape(-1, 3)
    pos = grid[rng.permutation(len(grid))]
    n = len(pos)
    assert 18 <= SMALL < n - 1
    fwd = np.tile([1.0, 0.0, 0.0], (n, 1))
    species = rng.integers(0, 2, n)
    filters = NeighbourFilters(
        np.tile([reach, reach * 0.5, 0.0], (n, 1)),
        np.tile([-2.0, np.cos(np.radians(150.0)), -2.0], (n, 1)),
        np.tile([0, 1, 0], (n, 1)),
        np.tile([12, 5, 3], (n, 1)),
    )
    kd = Radar(method="kdtree").flock_lists(pos, fwd, species, filters)
    for a, b in zip(kd, Radar(method="grid").flock_lists(pos, fwd, species, filters), strict=True):
        assert_array_equal(a, b)
    start, nb, dist = kd
    assert np.diff(start).reshape(n, 3)[:, 0].max() == 12 and not np.diff(start)[2::3].any()
    for s, want in enumerate(_brute(pos, fwd, species, filters)):
        part = slice(start[s], start[s + 1])
        assert list(zip(dist[part].tolist(), nb[part].tolist(), strict=True)) == want
