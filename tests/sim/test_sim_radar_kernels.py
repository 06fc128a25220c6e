"""The radar's CSR flattening keeps exactly the scan's real neighbours, nearest first."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_array_equal

from btstudio.sim.radar import Radar, neighbour_csr


def test_csr_holds_each_fish_real_neighbours_in_scan_order() -> None:
    rng = np.random.default_rng(4)
    pos = rng.random((400, 3)) * [1.2, 0.5, 0.45]
    pos[10] = pos[11] = pos[12]  # coincident fish
    radii = np.where(np.arange(400) % 3 == 0, 0.0, 0.12)  # some fish look nowhere
    for radius in (0.1, radii):
        scan = Radar(max_neighbours=6).neighbours(pos, radius)
        start, nb, dist = neighbour_csr(scan)
        assert start[0] == 0 and start[-1] == len(nb) == len(dist)
        for i in range(400):
            keep = np.isfinite(scan.distance[i])
            assert_array_equal(nb[start[i] : start[i + 1]], scan.index[i][keep])
            assert_array_equal(dist[start[i] : start[i + 1]], scan.distance[i][keep])
            assert i not in nb[start[i] : start[i + 1]]


def test_csr_of_one_fish_and_of_nobody() -> None:
    for pos in (np.zeros((0, 3)), np.array([[0.2, 0.2, 0.2]])):
        start, nb, dist = neighbour_csr(Radar().neighbours(pos, 0.2))
        assert_array_equal(start, np.zeros(len(pos) + 1, dtype=np.int64))
        assert len(nb) == len(dist) == 0


def test_compiled_sphere_candidates_equal_the_kdtree_query() -> None:
    from btstudio.sim import Decoration, Sphere
    from btstudio.sim.decoration import Obstacles

    rng = np.random.default_rng(2)
    centres = rng.random((300, 3)) * [3.0, 1.0, 1.0]
    decos = [
        Decoration(f"r{i}", "rock", (Sphere(tuple(c), float(r)),))
        for i, (c, r) in enumerate(zip(centres.tolist(), rng.uniform(0.01, 0.08, 300), strict=True))
    ]
    obstacles = Obstacles.from_decorations(decos)
    pos = rng.random((2000, 3)) * [3.4, 1.2, 1.2] - 0.2  # some fish outside the rocks' box
    for reach, k in ((0.05, 8), (0.3, 8), (0.2, 3), (5.0, 8)):
        radar = Radar(max_obstacles=k)
        expect, _ = radar.obstacles_near(pos, obstacles, reach)
        assert_array_equal(radar.spheres_near(pos, obstacles, reach), expect)
