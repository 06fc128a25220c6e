"""The radar: one spatial-index pass per step for neighbours, obstacles and food.

Each step :meth:`Radar.scan` finds, for every fish, its ``max_neighbours`` nearest other
fish within ``radius`` (the largest radius any flocking behaviour in use needs). Steering
behaviours then filter these per behaviour by their own radius and field of view, so one
index pass serves separation, cohesion, alignment and swarming alike. Capping the
neighbour count keeps the cost per fish bounded in dense schools (real schooling fish
attend to a handful of nearest neighbours too).

Two interchangeable index methods give the same neighbour sets: ``"kdtree"`` (scipy's
``cKDTree``) and ``"grid"`` (a uniform grid with cells of the radius, all numpy). The
benchmark ``sim.radar`` measures both; ``kdtree`` is the default because it was faster
at every size measured. The radar runs every step - there is no refresh interval - so
panic-relevant perception is never delayed.

Results use a sentinel for "no neighbour": index ``n`` (the fish count) and distance
``inf``; arrays indexed with it should have one padding row appended
(:func:`padded`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from btstudio.sim.decoration import Obstacles
from btstudio.sim.food import FoodPellets
from btstudio.sim.radar_kernels import compact_neighbours, nearest_lists, nearest_spheres
from btstudio.sim.vecmath import FloatArray, IntArray, einsum

if TYPE_CHECKING:
    from scipy.spatial import cKDTree

METHODS = ("kdtree", "grid")


@dataclass
class NeighbourScan:
    """``index[i, j]``: j-th nearest neighbour of fish i (sentinel ``n``), ``distance``."""

    index: IntArray
    distance: FloatArray
    radius: float

    @property
    def valid(self) -> np.ndarray:
        return np.isfinite(self.distance)


def neighbour_csr(scan: NeighbourScan) -> tuple[IntArray, IntArray, FloatArray]:
    """``(start, neighbour, distance)``: the scan's real neighbours in CSR form, nearest
    first per fish (``start[i] .. start[i + 1]``; see :mod:`radar_kernels`)."""
    index = np.ascontiguousarray(scan.index, dtype=np.int64)
    distance = np.ascontiguousarray(scan.distance, dtype=np.float64)
    return compact_neighbours(index, distance)


def padded(values: FloatArray, fill: float = 0.0) -> FloatArray:
    """``values`` with one extra row of ``fill`` so sentinel indices can be gathered."""
    pad = np.full((1, *values.shape[1:]), fill, dtype=values.dtype)
    return np.concatenate([values, pad], axis=0)


def kd_tree(points: FloatArray, **options: bool) -> cKDTree:
    """scipy's ``cKDTree`` of ``points``; scipy.spatial is imported on first use, so
    commands that never query neighbours (``btstudio validate``) start without it."""
    from scipy.spatial import cKDTree

    return cKDTree(points, **options)


def query_own_points(tree: cKDTree, k: int, **kwargs: object) -> tuple[FloatArray, IntArray]:
    """``tree.query(tree's own points, k)``, row i answering point i, shapes ``(n, k)``.

    The points are queried in the tree's leaf order (neighbouring queries walk the same
    nodes, so the caches stay warm: ~20% faster at 5,000 fish) and the rows put back in
    point order; the answers are exactly those of querying in point order.
    """
    order = tree.indices
    n = len(order)
    dist, idx = tree.query(tree.data[order], k=k, **kwargs)
    dist = np.asarray(dist, dtype=float).reshape(n, k)
    idx = np.asarray(idx, dtype=np.int64).reshape(n, k)
    out_d = np.empty_like(dist)
    out_i = np.empty_like(idx)
    out_d[order] = dist
    out_i[order] = idx
    return out_d, out_i


def _empty_scan(n: int, k: int, radius: float) -> NeighbourScan:
    return NeighbourScan(np.full((n, k), n, dtype=np.int64), np.full((n, k), np.inf), radius)


def kdtree_neighbours(positions: FloatArray, radius: float | FloatArray, k: int) -> NeighbourScan:
    """The ``k`` nearest other fish within ``radius`` using ``cKDTree``.

    ``radius`` may be one value per fish (see :meth:`Radar.neighbours`): the fish of each
    distinct radius are queried with their own bound, fish of radius 0 get no neighbours.
    """
    n = len(positions)
    radii = np.asarray(radius, dtype=float)
    r_max = float(radii.max()) if radii.size else 0.0
    if n < 2 or r_max <= 0 or k <= 0:
        return _empty_scan(n, max(k, 0), r_max)
    kk = min(k + 1, n)
    # an unbalanced, non-compacted tree builds ~2x faster and queries as fast here
    tree = kd_tree(positions, balanced_tree=False, compact_nodes=False)
    if radii.ndim == 0:
        dist, idx = query_own_points(tree, kk, distance_upper_bound=r_max)
    else:
        dist = np.full((n, kk), np.inf)
        idx = np.full((n, kk), n, dtype=np.int64)
        order = tree.indices  # each group is queried in leaf order (warm caches)
        in_order = radii[order]
        for r in np.unique(radii[radii > 0]).tolist():
            sel = order[in_order == r]
            d, i = tree.query(positions[sel], k=kk, distance_upper_bound=r)
            dist[sel] = np.asarray(d, dtype=float).reshape(len(sel), kk)
            idx[sel] = np.asarray(i, dtype=np.int64).reshape(len(sel), kk)
    # cKDTree returns each row sorted by distance, normally with the fish itself first;
    # drop that column. Rows where the fish is not first (coincident fish) or absent
    # (more than k coincident fish) are repaired so the kept k columns exclude it.
    me = np.arange(n)
    self_hit = idx == me[:, None]
    odd = np.flatnonzero(~self_hit[:, 0])
    if odd.size:
        hit = self_hit[odd]
        col = np.where(hit.any(axis=1), hit.argmax(axis=1), kk - 1)
        idx[odd, col] = idx[odd, 0]
        dist[odd, col] = dist[odd, 0]
    idx = idx[:, 1:]
    dist = dist[:, 1:]
    if dist.shape[1] < k:
        extra = k - dist.shape[1]
        dist = np.pad(dist, ((0, 0), (0, extra)), constant_values=np.inf)
        idx = np.pad(idx, ((0, 0), (0, extra)), constant_values=n)
    return NeighbourScan(idx, dist, r_max)


def grid_neighbours(positions: FloatArray, radius: float, k: int) -> NeighbourScan:
    """The ``k`` nearest other fish within ``radius`` using a uniform grid (numpy only)."""
    n = len(positions)
    if n < 2 or radius <= 0 or k <= 0:
        return _empty_scan(n, max(k, 0), radius)
    lo = positions.min(axis=0)
    cell = np.floor((positions - lo) / radius).astype(np.int64)
    dims = cell.max(axis=0) + 3
    cell += 1  # one empty layer around, so neighbour cells never wrap
    key = (cell[:, 0] * dims[1] + cell[:, 1]) * dims[2] + cell[:, 2]
    order = np.argsort(key, kind="stable")
    sorted_keys = key[order]
    offs = np.array([(a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)])
    off_key = (offs[:, 0] * dims[1] + offs[:, 1]) * dims[2] + offs[:, 2]
    probe = key[:, None] + off_key[None, :]
    start = np.searchsorted(sorted_keys, probe, side="left")
    stop = np.searchsorted(sorted_keys, probe, side="right")
    counts = (stop - start).ravel()
    total = int(counts.sum())
    fish = np.repeat(np.arange(n), 27)
    who = np.repeat(fish, counts)
    run_start = np.repeat(start.ravel(), counts)
    first = np.repeat(np.cumsum(counts) - counts, counts)
    cand = order[run_start + (np.arange(total) - first)]
    diff = positions[cand] - positions[who]
    d = np.sqrt(einsum("ij,ij->i", diff, diff))
    keep = (d < radius) & (cand != who)
    who, cand, d = who[keep], cand[keep], d[keep]
    srt = np.lexsort((cand, d, who))
    who, cand, d = who[srt], cand[srt], d[srt]
    begin = np.searchsorted(who, np.arange(n), side="left")
    rank = np.arange(len(who)) - begin[who]
    sel = rank < k
    scan = _empty_scan(n, k, radius)
    scan.index[who[sel], rank[sel]] = cand[sel]
    scan.distance[who[sel], rank[sel]] = d[sel]
    return scan


class Radar:
    """The per-step perception pass (see the module docstring)."""

    def __init__(
        self, max_neighbours: int = 12, method: str = "kdtree", max_obstacles: int = 8
    ) -> None:
        if method not in METHODS:
            raise ValueError(f"radar method must be one of {', '.join(METHODS)}")
        self.max_neighbours = max_neighbours
        self.method = method
        self.max_obstacles = max_obstacles
        self._obstacle_tree: cKDTree | None = None
        self._obstacle_key: int | None = None

    def neighbours(self, positions: FloatArray, radius: float | FloatArray) -> NeighbourScan:
        """Nearest neighbours of every fish within ``radius`` (one index pass).

        ``radius`` may be one value per fish - the largest radius its steering profile
        needs; each fish then gets the ``k`` nearest within its own radius (0: none).
        That is exactly the full-radius scan cut at each fish's radius, so behaviours
        that look no further than their profile's radius see the same neighbours, but
        fish that need few or no neighbours cost little.
        """
        if self.method == "grid":
            radii = np.asarray(radius, dtype=float)
            if radii.ndim == 0:
                return grid_neighbours(positions, float(radii), self.max_neighbours)
            scan = grid_neighbours(positions, float(radii.max(initial=0.0)), self.max_neighbours)
            beyond = ~(scan.distance < radii[:, None])
            scan.distance[beyond] = np.inf
            scan.index[beyond] = len(positions)
            return scan
        return kdtree_neighbours(positions, radius, self.max_neighbours)

    def neighbour_lists(
        self, positions: FloatArray, radius: float | FloatArray
    ) -> tuple[IntArray, IntArray, FloatArray]:
        """:meth:`neighbours` as CSR lists ``(start, neighbour, distance)`` (nearest first).

        With the ``kdtree`` method the compiled grid search
        (:func:`~btstudio.sim.radar_kernels.nearest_lists`) answers, whose lists equal
        the kd-tree query's (same neighbours, same distances; exactly equal distances may
        come in another order) at a fraction of its cost; ``grid`` flattens its scan.
        """
        n = len(positions)
        if self.method == "grid":
            return neighbour_csr(self.neighbours(positions, radius))
        if isinstance(radius, np.ndarray):
            radii = np.ascontiguousarray(radius, dtype=np.float64)
        else:
            radii = np.full(n, float(radius))
        pos = np.ascontiguousarray(positions, dtype=np.float64).reshape(n, 3)
        return nearest_lists(pos, radii, self.max_neighbours)

    def obstacles_near(
        self, positions: FloatArray, obstacles: Obstacles, reach: float
    ) -> tuple[IntArray, FloatArray]:
        """Candidate obstacle spheres whose centre is within ``reach + max sphere radius``.

        Returns ``(index, centre_distance)`` of shape ``(n, k)`` with sentinel
        ``len(obstacles)`` / ``inf``; the nearest ``max_obstacles`` centres are kept.
        The obstacle index is built once per obstacle set (decoration is static).
        """
        n, m = len(positions), len(obstacles)
        k = min(self.max_obstacles, m)
        if m == 0 or n == 0:
            return np.full((n, 0), m, dtype=np.int64), np.full((n, 0), np.inf)
        if self._obstacle_key != id(obstacles) or self._obstacle_tree is None:
            self._obstacle_tree = kd_tree(obstacles.centres)
            self._obstacle_key = id(obstacles)
        dist, idx = self._obstacle_tree.query(
            positions, k=k, distance_upper_bound=reach + obstacles.max_radius
        )
        return (
            np.asarray(idx, dtype=np.int64).reshape(n, k),
            np.asarray(dist, dtype=float).reshape(n, k),
        )

    def spheres_near(self, positions: FloatArray, obstacles: Obstacles, reach: float) -> IntArray:
        """:meth:`obstacles_near`'s candidate indices from the compiled grid search
        (:func:`~btstudio.sim.radar_kernels.nearest_spheres`: the same spheres in the same
        order as the kd-tree's, at a fraction of its per-query cost)."""
        n, m = len(positions), len(obstacles)
        k = min(self.max_obstacles, m)
        if m == 0 or n == 0:
            return np.full((n, 0), m, dtype=np.int64)
        pos = np.ascontiguousarray(positions, dtype=np.float64).reshape(n, 3)
        centres = np.ascontiguousarray(obstacles.centres, dtype=np.float64).reshape(m, 3)
        index, _ = nearest_spheres(pos, centres, float(reach + obstacles.max_radius), k)
        return index

    @staticmethod
    def nearest_food(
        positions: FloatArray, food: FoodPellets, radius: float | FloatArray
    ) -> tuple[IntArray, FloatArray]:
        """Nearest living pellet of each fish within ``radius`` (scalar or per fish).

        Returns ``(pellet_index, distance)``; ``-1`` / ``inf`` where none is in range.
        """
        n = len(positions)
        alive = food.alive_indices()
        if n == 0 or alive.size == 0:
            return np.full(n, -1, dtype=np.int64), np.full(n, np.inf)
        r = np.broadcast_to(np.asarray(radius, dtype=float), (n,))
        tree = kd_tree(food.position[alive])
        dist, idx = tree.query(positions, k=1, distance_upper_bound=float(r.max()))
        dist = np.asarray(dist, dtype=float).reshape(n)
        idx = np.asarray(idx, dtype=np.int64).reshape(n)
        hit = np.isfinite(dist) & (dist <= r)
        out = np.full(n, -1, dtype=np.int64)
        out[hit] = alive[idx[hit]]
        return out, np.where(hit, dist, np.inf)
