"""Compiled radar filters: the spatial query's answer as CSR arrays, per-behaviour views.

The kd-tree query (:mod:`btstudio.sim.radar`) answers ``(n, k)`` arrays with a sentinel
for "no neighbour"; :func:`compact_neighbours` flattens them into CSR form
(``start[i] .. start[i + 1]`` are fish i's neighbours, nearest first) so the steering
kernels walk only real neighbours. :func:`in_view` is the filter every flocking
behaviour applies to those candidates: within its radius and inside its field of view
(``cos_half`` = cosine of half the angle, below -1.5 for all around; coincident fish
always count); the flocking kernel adds the same-species test.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from btstudio.sim.vecmath import FloatArray, IntArray


@njit(cache=True, nogil=True)
def compact_neighbours(
    index: IntArray, distance: FloatArray
) -> tuple[IntArray, IntArray, FloatArray]:
    """``(start, neighbour, distance)`` of the finite entries of a padded scan, row order."""
    n, k = index.shape
    start = np.empty(n + 1, dtype=np.int64)
    total = 0
    for i in range(n):
        start[i] = total
        for j in range(k):
            if distance[i, j] < np.inf:
                total += 1
    start[n] = total
    nb = np.empty(total, dtype=np.int64)
    dist = np.empty(total, dtype=np.float64)
    at = 0
    for i in range(n):
        for j in range(k):
            d = distance[i, j]
            if d < np.inf:
                nb[at] = index[i, j]
                dist[at] = d
                at += 1
    return start, nb, dist


@njit(cache=True, nogil=True)
def in_view(
    d: float,
    o0: float,
    o1: float,
    o2: float,
    f0: float,
    f1: float,
    f2: float,
    radius: float,
    cos_half: float,
) -> bool:
    """Whether a neighbour at offset ``o`` (distance ``d``) is inside the radius and the
    field of view around heading ``f`` (see the module docstring). Scalars only: array
    arguments cost reference counting on every call in this innermost loop."""
    if not d < radius:
        return False
    if cos_half >= -1.5 and not d <= 1e-12:
        return ((o0 * f0 + o1 * f1) + o2 * f2) / max(d, 1e-12) >= cos_half
    return True


SUB = 2  # cells per largest radius: a point scans (2 SUB + 1)^2 runs of 2 SUB + 1 cells


@njit(cache=True, nogil=True)
def _cell(x: float, lo: float, cell: float, dims: int) -> int:
    """Grid cell of coordinate ``x`` (may lie outside ``0 .. dims - 1`` by one or more)."""
    c = math.floor((x - lo) / cell)
    return int(min(max(c, -2.0), dims + 1.0))


@njit(cache=True, nogil=True)
def _knn(
    query: FloatArray, data: FloatArray, radius: FloatArray, k: int, own: bool
) -> tuple[FloatArray, IntArray, IntArray]:
    """Per query point the ``k`` nearest data points within its radius (``own``: the
    query points are the data points and a point is not its own neighbour).

    Returns squared distances and indices ``(nq, k)``, nearest first, and the counts.
    A uniform grid over the data (cells of at least ``1 / SUB`` of the largest radius, so
    the ``(2 SUB + 1)^3`` cells around a point hold every candidate; the cells along z of
    one column are one contiguous run of the cell-sorted coordinates) replaces a kd-tree
    query with the same answer: squared distances summed as ``cKDTree`` sums them,
    ``(dx^2 + dy^2) + dz^2``, the bound tested on squares (``d^2 < r^2``), candidates
    ranked by distance, exactly equal distances by index.
    """
    nq, n = query.shape[0], data.shape[0]
    best_d = np.empty((nq, max(k, 1)), dtype=np.float64)
    best_j = np.empty((nq, max(k, 1)), dtype=np.int64)
    found = np.zeros(nq, dtype=np.int64)
    r_max = 0.0
    for q in range(nq):
        r_max = max(r_max, radius[q])
    if n == 0 or k <= 0 or not r_max > 0.0:
        return best_d, best_j, found
    lo0, lo1, lo2 = data[0, 0], data[0, 1], data[0, 2]
    hi0, hi1, hi2 = lo0, lo1, lo2
    for i in range(n):
        lo0, hi0 = min(lo0, data[i, 0]), max(hi0, data[i, 0])
        lo1, hi1 = min(lo1, data[i, 1]), max(hi1, data[i, 1])
        lo2, hi2 = min(lo2, data[i, 2]), max(hi2, data[i, 2])
    cell = r_max / SUB
    while True:  # coarser cells when the grid would be much larger than the data
        d0 = int((hi0 - lo0) / cell) + 1
        d1 = int((hi1 - lo1) / cell) + 1
        d2 = int((hi2 - lo2) / cell) + 1
        if d0 * d1 * d2 <= 8 * SUB**3 * n + 64:
            break
        cell *= 2.0
    cells = d0 * d1 * d2
    key = np.empty(n, dtype=np.int64)
    count = np.zeros(cells + 1, dtype=np.int64)
    for i in range(n):
        c0 = min(_cell(data[i, 0], lo0, cell, d0), d0 - 1)
        c1 = min(_cell(data[i, 1], lo1, cell, d1), d1 - 1)
        c2 = min(_cell(data[i, 2], lo2, cell, d2), d2 - 1)
        key[i] = (c0 * d1 + c1) * d2 + c2
        count[key[i] + 1] += 1
    for c in range(cells):
        count[c + 1] += count[c]
    order = np.empty(n, dtype=np.int64)
    fill = count[:cells].copy()
    for i in range(n):
        order[fill[key[i]]] = i
        fill[key[i]] += 1
    sx = np.empty(n)
    sy = np.empty(n)
    sz = np.empty(n)
    for e in range(n):
        j = order[e]
        sx[e], sy[e], sz[e] = data[j, 0], data[j, 1], data[j, 2]
    for t in range(nq):  # own: points in cell order, neighbouring points scan the same memory
        i = order[t] if own else t
        ri = radius[i]
        if not ri > 0.0:
            continue
        bound = ri * ri
        x, y, z = query[i, 0], query[i, 1], query[i, 2]
        c0 = _cell(x, lo0, cell, d0)
        c1 = _cell(y, lo1, cell, d1)
        c2 = _cell(z, lo2, cell, d2)
        z_lo, z_hi = max(c2 - SUB, 0), min(c2 + SUB, d2 - 1)
        if z_lo > z_hi:
            continue
        bd = best_d[i]
        bj = best_j[i]
        m = 0
        for a in range(max(c0 - SUB, 0), min(c0 + SUB + 1, d0)):
            for b in range(max(c1 - SUB, 0), min(c1 + SUB + 1, d1)):
                row = (a * d1 + b) * d2
                for e in range(count[row + z_lo], count[row + z_hi + 1]):
                    e0 = x - sx[e]
                    e1 = y - sy[e]
                    e2 = z - sz[e]
                    dd = (e0 * e0 + e1 * e1) + e2 * e2
                    if not dd < bound:
                        continue
                    j = order[e]
                    if own and j == i:
                        continue
                    if m == k and (dd > bd[k - 1] or (dd == bd[k - 1] and j > bj[k - 1])):
                        continue
                    at = m if m < k else k - 1  # insert (dd, j) into the sorted list
                    while at > 0 and (bd[at - 1] > dd or (bd[at - 1] == dd and bj[at - 1] > j)):
                        bd[at] = bd[at - 1]
                        bj[at] = bj[at - 1]
                        at -= 1
                    bd[at] = dd
                    bj[at] = j
                    if m < k:
                        m += 1
        found[i] = m
    return best_d, best_j, found


@njit(cache=True, nogil=True)
def nearest_lists(
    position: FloatArray, radius: FloatArray, k: int
) -> tuple[IntArray, IntArray, FloatArray]:
    """Each fish's ``k`` nearest other fish within its own ``radius``: CSR lists
    ``(start, neighbour, distance)``, nearest first - the kd-tree query's answer
    (see :func:`_knn`; only exactly equal distances may come in another order)."""
    n = position.shape[0]
    # np.bool_: a bare True / False is a literal type, one _knn compile per value
    best_d, best_j, found = _knn(position, position, radius, k, bool(np.bool_(True)))
    start = np.zeros(n + 1, dtype=np.int64)
    for i in range(n):
        start[i + 1] = start[i] + found[i]
    total = start[n]
    out_j = np.empty(total, dtype=np.int64)
    out_d = np.empty(total, dtype=np.float64)
    for i in range(n):
        at = start[i]
        for s in range(found[i]):
            out_j[at + s] = best_j[i, s]
            out_d[at + s] = np.sqrt(best_d[i, s])
    return start, out_j, out_d


@njit(cache=True, nogil=True)
def nearest_spheres(
    position: FloatArray, centres: FloatArray, bound: float, k: int
) -> tuple[IntArray, FloatArray]:
    """The ``k`` nearest sphere centres within ``bound`` of each fish, ``(n, k)`` nearest
    first, sentinel ``len(centres)`` / ``inf`` (the kd-tree query's answer, see
    :func:`_knn`)."""
    n, m = position.shape[0], centres.shape[0]
    radius = np.full(n, bound)
    best_d, best_j, found = _knn(position, centres, radius, k, bool(np.bool_(False)))
    index = np.full((n, k), m, dtype=np.int64)
    dist = np.full((n, k), np.inf)
    for i in range(n):
        for s in range(found[i]):
            index[i, s] = best_j[i, s]
            dist[i, s] = np.sqrt(best_d[i, s])
    return index, dist
