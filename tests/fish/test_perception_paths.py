"""Perception answers the same whichever path computes them (all pairs / kd-tree)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial import cKDTree

import btstudio.fish.perception as perception
from btstudio.fish.perception import Perception
from btstudio.sim.radar import kdtree_neighbours, query_own_points


def _mates(species: np.ndarray, pos: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    p = Perception(species)
    p.invalidate(pos)
    return p.nearest_mates_all(k)


@pytest.mark.parametrize("seed", range(6))
def test_all_pairs_and_tree_give_identical_mates(
    seed: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(2, 60))
    species = rng.integers(0, 3, n)
    pos = rng.random((n, 3)) * rng.uniform(0.05, 2.0)
    k = int(rng.integers(1, 8))
    monkeypatch.setattr(perception, "BRUTE_FORCE_MAX", 10_000)
    brute = _mates(species, pos, k)
    monkeypatch.setattr(perception, "BRUTE_FORCE_MAX", 0)
    tree = _mates(species, pos, k)
    assert np.array_equal(brute[0], tree[0])  # bit-identical distances
    assert np.array_equal(brute[1], tree[1])
    others = brute[1] >= 0
    assert (
        species[brute[1][others]] == np.broadcast_to(species[:, None], others.shape)[others]
    ).all()
    assert not (brute[1] == np.arange(n)[:, None]).any()


def test_own_points_in_leaf_order_match_a_plain_query() -> None:
    pos = np.random.default_rng(1).random((300, 3))
    tree = cKDTree(pos)
    d, i = query_own_points(tree, 5, distance_upper_bound=0.1)
    d0, i0 = tree.query(pos, k=5, distance_upper_bound=0.1)
    assert np.array_equal(d, d0) and np.array_equal(i, i0)
    scan = kdtree_neighbours(pos, 0.1, 4)
    assert np.array_equal(scan.index, np.where(np.isfinite(d0[:, 1:]), i0[:, 1:], 300))


@pytest.mark.parametrize("seed", range(4))
def test_a_few_fish_asking_get_the_answers_of_the_whole_step(seed: int) -> None:
    """With a species too large for all pairs, a few fish asking are answered through its
    kd-tree alone (the step's full table unbuilt): the same bits as the full table."""
    rng = np.random.default_rng(seed)
    species = np.concatenate([np.zeros(120, dtype=np.int64), rng.integers(1, 3, 30)])
    pos = rng.random((species.size, 3)) * 0.5
    pos[5] = pos[6]  # two coincident fish of the large species
    social = np.array([True, True, False])
    asked = np.sort(rng.choice(species.size, 12, replace=False))
    asked[0] = 5
    k = int(rng.integers(1, 5))
    few = Perception(species, social)
    few.invalidate(pos)
    got = few.nearest_mates(asked, k)
    assert few._all is None  # answered without the full table
    whole = Perception(species, social)
    whole.invalidate(pos)
    d, j = whole.nearest_mates_all(k)
    assert got[0].tobytes() == d[asked].tobytes()
    assert np.array_equal(got[1], j[asked])
