"""The radar: kd-tree and grid agree, neighbours exclude self, radius and cap hold."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.sim import BUILTIN_SPECIES, Decoration, Sphere, World
from btstudio.sim.radar import Radar, grid_neighbours, kdtree_neighbours


@pytest.mark.parametrize("n", [2, 30, 400])
def test_kdtree_and_grid_give_the_same_nearest_neighbours(n: int) -> None:
    rng = np.random.default_rng(n)
    pos = rng.random((n, 3)) * [1.2, 0.5, 0.45]
    a = kdtree_neighbours(pos, 0.15, 8)
    b = grid_neighbours(pos, 0.15, 8)
    assert np.array_equal(a.index, b.index)
    assert np.allclose(a.distance, b.distance)


def test_neighbours_are_the_k_nearest_within_radius_without_self() -> None:
    rng = np.random.default_rng(0)
    pos = rng.random((200, 3)) * 0.3
    scan = kdtree_neighbours(pos, 0.1, 5)
    full = np.linalg.norm(pos[:, None] - pos[None], axis=2)
    np.fill_diagonal(full, np.inf)
    for i in range(200):
        expect = [j for j in np.argsort(full[i])[:5] if full[i, j] < 0.1]
        got = [j for j in scan.index[i] if j < 200]
        assert got == expect
    assert (scan.index != np.arange(200)[:, None]).all()


def test_coincident_fish_still_exclude_themselves() -> None:
    pos = np.array([[0.5, 0.2, 0.2]] * 4 + [[0.52, 0.2, 0.2]])
    scan = kdtree_neighbours(pos, 0.1, 3)
    for i in range(5):
        assert i not in scan.index[i].tolist()
    assert (scan.distance[:4, :3] == 0.0).all()


def test_obstacles_and_food_in_range() -> None:
    rocks = [
        Decoration("a", "rock", (Sphere((0.2, 0.1, 0.2), 0.05),)),
        Decoration("b", "plant", (Sphere((0.8, 0.1, 0.2), 0.03), Sphere((0.8, 0.15, 0.2), 0.03))),
    ]
    w = World.from_arrays(
        [[0.3, 0.1, 0.2], [0.8, 0.2, 0.2]], None, BUILTIN_SPECIES["neon_tetra"], decorations=rocks
    )
    radar = Radar(max_obstacles=2)
    idx, dist = radar.obstacles_near(w.fish.position, w.obstacles, reach=0.1)
    assert sorted(i for i in idx[0] if i < 3) == [0]
    assert sorted(i for i in idx[1] if i < 3) == [1, 2]  # nearest two centres
    w.drop_food([0.32, 0.1, 0.2], 1)
    w.drop_food([0.9, 0.3, 0.2], 1)
    w.food.eat(0)
    pellet, d = Radar.nearest_food(w.fish.position, w.food, radius=0.3)
    assert pellet.tolist() == [-1, 1]  # fish 0's pellet is eaten; fish 1 sees pellet 1
    assert np.isinf(d[0]) and 0.0 < d[1] < 0.3
