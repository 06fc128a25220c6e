"""The radar: one spatial-index pass per step for neighbours, obstacles and food.

Each step :meth:`Radar.flock_lists` answers, for every fish and every flocking behaviour
of its profile (a :class:`NeighbourFilters` row: radius, field of view, same species,
``max_neighbours``), the ``max_neighbours`` nearest other fish that pass the behaviour's
radius, field-of-view and species tests - the filters first, then the cap, so twelve
fish of another species close by do not hide the school mates cohesion looks for. One
grid pass per step serves separation, cohesion, alignment and swarming alike. The cap
keeps the cost per fish bounded in dense schools (real schooling fish attend to a
handful of nearest neighbours too).

Two index methods answer with the same lists, bit for bit (so the same run and the same
report): ``"kdtree"``, the default, a compiled uniform-grid search
(:func:`~btstudio.sim.radar_kernels.filtered_lists`), and ``"grid"``, the same search
written with numpy arrays (:func:`grid_filtered_lists`). Both sum squared distances as
``(dx^2 + dy^2) + dz^2``, test the radius on squares and the field of view as
``offset . forward >= cos_half * distance`` and rank by squared distance, exactly equal
ones by index. The dense
``(n, k)`` scans of :meth:`Radar.neighbours` (scipy's ``cKDTree``, or the numpy grid
with the same distances) feed the numpy steering path, the compiled kernels' oracle. The
radar runs every step - there is no refresh interval - so panic-relevant perception is
never delayed.

Dense scans use a sentinel for "no neighbour": index ``n`` (the fish count) and
distance ``inf``; arrays indexed with it should have one padding row appended
(:func:`padded`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from btstudio.sim.decoration import Obstacles
from btstudio.sim.food import FoodPellets
from btstudio.sim.radar_kernels import compact_neighbours, filtered_lists, nearest_spheres
from btstudio.sim.vecmath import FloatArray, IntArray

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


@dataclass
class NeighbourFilters:
    """Per fish ``i`` and flocking behaviour ``b`` of its profile, shapes ``(n, B)``:
    ``radius`` (m), ``cos_half`` (cosine of half the field of view, below -1.5 for all
    around), ``kin`` (1: only the own species counts) and ``cap`` (``max_neighbours``;
    0: the slot is unused). :meth:`Radar.flock_lists` answers list ``i * B + b``."""

    radius: FloatArray
    cos_half: FloatArray
    kin: IntArray
    cap: IntArray

    @property
    def width(self) -> int:
        return int(self.radius.shape[1])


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


def _grid_pairs(
    positions: FloatArray, reach: FloatArray
) -> tuple[IntArray, IntArray, FloatArray, FloatArray]:
    """Every ordered pair ``(who, cand)`` of distinct fish with ``|p_cand - p_who|^2 <
    reach[who]^2`` from a uniform grid of cells of the largest reach: ``who, cand``, the
    offsets ``p_cand - p_who`` and the squared distances ``(dx^2 + dy^2) + dz^2``."""
    n = len(positions)
    r_max = float(reach.max(initial=0.0))
    lo = positions.min(axis=0)
    cell = np.floor((positions - lo) / r_max).astype(np.int64)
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
    off = positions[cand] - positions[who]
    dd = (off[:, 0] * off[:, 0] + off[:, 1] * off[:, 1]) + off[:, 2] * off[:, 2]
    r = reach[who]
    keep = (dd < r * r) & (cand != who)
    return who[keep], cand[keep], off[keep], dd[keep]


def grid_neighbours(positions: FloatArray, radius: float, k: int) -> NeighbourScan:
    """The ``k`` nearest other fish within ``radius`` using a uniform grid (numpy only);
    the distances are the kd-tree query's (see the module docstring)."""
    n = len(positions)
    if n < 2 or radius <= 0 or k <= 0:
        return _empty_scan(n, max(k, 0), radius)
    who, cand, _, dd = _grid_pairs(positions, np.full(n, float(radius)))
    d = np.sqrt(dd)
    srt = np.lexsort((cand, d, who))
    who, cand, d = who[srt], cand[srt], d[srt]
    begin = np.searchsorted(who, np.arange(n), side="left")
    rank = np.arange(len(who)) - begin[who]
    sel = rank < k
    scan = _empty_scan(n, k, radius)
    scan.index[who[sel], rank[sel]] = cand[sel]
    scan.distance[who[sel], rank[sel]] = d[sel]
    return scan


def grid_filtered_lists(
    positions: FloatArray, forward: FloatArray, species: IntArray, filters: NeighbourFilters
) -> tuple[IntArray, IntArray, FloatArray]:
    """:func:`~btstudio.sim.radar_kernels.filtered_lists` with numpy arrays: the same
    lists, bit for bit (same distance sums, the same tests in the same order)."""
    n, width = len(positions), filters.width
    empty = (np.zeros(n * width + 1, dtype=np.int64), np.zeros(0, dtype=np.int64), np.zeros(0))
    used = filters.cap > 0
    reach = np.where(used, filters.radius, 0.0).max(axis=1, initial=0.0)
    if n < 2 or not reach.max(initial=0.0) > 0.0:
        return empty
    who, cand, off, dd = _grid_pairs(positions, reach)
    d = np.sqrt(dd)
    f = forward[who]
    ahead = (off[:, 0] * f[:, 0] + off[:, 1] * f[:, 1]) + off[:, 2] * f[:, 2]
    same = species[cand] == species[who]
    keys, picked, squares = [], [], []
    for b in range(width):
        ch = filters.cos_half[who, b]
        r = filters.radius[who, b]
        ok = used[who, b] & (dd < r * r) & (same | (filters.kin[who, b] == 0))
        ok &= (ch < -1.5) | (d <= 1e-12) | (ahead >= ch * d)
        keys.append(who[ok] * width + b)
        picked.append(cand[ok])
        squares.append(dd[ok])
    key, cand, dd = np.concatenate(keys), np.concatenate(picked), np.concatenate(squares)
    srt = np.lexsort((cand, dd, key))
    key, cand, dd = key[srt], cand[srt], dd[srt]
    begin = np.searchsorted(key, np.arange(n * width), side="left")
    rank = np.arange(len(key)) - begin[key]
    keep = rank < filters.cap.reshape(-1)[key]
    key, cand, dd = key[keep], cand[keep], dd[keep]
    start = np.zeros(n * width + 1, dtype=np.int64)
    start[1:] = np.cumsum(np.bincount(key, minlength=n * width))
    return start, cand.astype(np.int64), np.sqrt(dd)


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

    def neighbours(
        self, positions: FloatArray, radius: float | FloatArray, k: int | None = None
    ) -> NeighbourScan:
        """The ``k`` (default ``max_neighbours``) nearest neighbours of every fish within
        ``radius``, unfiltered (one index pass).

        ``radius`` may be one value per fish - the largest radius its steering profile
        needs; each fish then gets the ``k`` nearest within its own radius (0: none).
        That is exactly the full-radius scan cut at each fish's radius, so behaviours
        that look no further than their profile's radius see the same neighbours, but
        fish that need few or no neighbours cost little.
        """
        k = self.max_neighbours if k is None else k
        if self.method == "grid":
            radii = np.asarray(radius, dtype=float)
            if radii.ndim == 0:
                return grid_neighbours(positions, float(radii), k)
            scan = grid_neighbours(positions, float(radii.max(initial=0.0)), k)
            beyond = ~(scan.distance < radii[:, None])
            scan.distance[beyond] = np.inf
            scan.index[beyond] = len(positions)
            return scan
        return kdtree_neighbours(positions, radius, k)

    def flock_lists(
        self,
        positions: FloatArray,
        forward: FloatArray,
        species: IntArray,
        filters: NeighbourFilters,
    ) -> tuple[IntArray, IntArray, FloatArray]:
        """Each fish's neighbours per flocking behaviour, filtered then capped: CSR lists
        ``(start, neighbour, distance)`` over ``i * filters.width + b``, nearest first
        (see the module docstring; both methods give the same lists)."""
        n = len(positions)
        if self.method == "grid":
            return grid_filtered_lists(positions, forward, species, filters)
        return filtered_lists(
            np.ascontiguousarray(positions, dtype=np.float64).reshape(n, 3),
            np.ascontiguousarray(forward, dtype=np.float64).reshape(n, 3),
            np.ascontiguousarray(species, dtype=np.int64),
            np.ascontiguousarray(filters.radius, dtype=np.float64),
            np.ascontiguousarray(filters.cos_half, dtype=np.float64),
            np.ascontiguousarray(filters.kin, dtype=np.int64),
            np.ascontiguousarray(filters.cap, dtype=np.int64),
        )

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
