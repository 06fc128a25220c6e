"""Compiled radar filters: each flocking behaviour's own neighbour list, filtered, then capped.

A flocking behaviour counts a neighbour when it is within the behaviour's radius, inside
its field of view (``cos_half`` = cosine of half the angle, below -1.5 for all around;
coincident fish always count) and, with ``same_species``, of the fish's own species; of
those it keeps the ``max_neighbours`` nearest. :func:`filtered_lists` answers that for
every fish and every flocking behaviour of its profile in one grid pass (the filters come
before the cap, so a crowd of other fish close by never hides the school mates a
behaviour looks for), as CSR lists nearest first.
:func:`compact_neighbours` flattens a padded ``(n, k)`` scan into the same CSR form, and
:func:`nearest_spheres` answers the obstacle candidates of the kd-tree query.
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


SUB = 2  # cells per largest radius: a point scans (2 SUB + 1)^2 runs of 2 SUB + 1 cells


@njit(cache=True, nogil=True)
def _cell(x: float, lo: float, cell: float, dims: int) -> int:
    """Grid cell of coordinate ``x`` (may lie outside ``0 .. dims - 1`` by one or more)."""
    c = math.floor((x - lo) / cell)
    return int(min(max(c, -2.0), dims + 1.0))


@njit(cache=True, nogil=True)
def _grid(
    data: FloatArray, cell: float
) -> tuple[FloatArray, IntArray, float, IntArray, IntArray, FloatArray, FloatArray, FloatArray]:
    """A uniform grid over ``data``: ``(lo, dims, cell, count, order, sx, sy, sz)``.

    Cells of at least ``cell`` (coarser when the grid would be much larger than the data);
    ``order`` lists the points cell by cell (z fastest), ``count[c] .. count[c + 1]`` are
    cell c's positions in it and ``sx, sy, sz`` the coordinates in that order, so the
    cells along z of one column are one contiguous run.
    """
    n = data.shape[0]
    lo = np.empty(3)
    hi = np.empty(3)
    for a in range(3):
        lo[a] = data[0, a]
        hi[a] = data[0, a]
    for i in range(n):
        for a in range(3):
            lo[a] = min(lo[a], data[i, a])
            hi[a] = max(hi[a], data[i, a])
    dims = np.empty(3, dtype=np.int64)
    while True:
        for a in range(3):
            dims[a] = int((hi[a] - lo[a]) / cell) + 1
        if dims[0] * dims[1] * dims[2] <= 8 * SUB**3 * n + 64:
            break
        cell *= 2.0
    d0, d1, d2 = dims[0], dims[1], dims[2]
    cells = d0 * d1 * d2
    key = np.empty(n, dtype=np.int64)
    count = np.zeros(cells + 1, dtype=np.int64)
    for i in range(n):
        c0 = min(_cell(data[i, 0], lo[0], cell, d0), d0 - 1)
        c1 = min(_cell(data[i, 1], lo[1], cell, d1), d1 - 1)
        c2 = min(_cell(data[i, 2], lo[2], cell, d2), d2 - 1)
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
    return lo, dims, cell, count, order, sx, sy, sz


@njit(cache=True, nogil=True)
def _knn(
    query: FloatArray, data: FloatArray, radius: FloatArray, k: int
) -> tuple[FloatArray, IntArray, IntArray]:
    """Per query point the ``k`` nearest data points within its radius.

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
    lo, dims, cell, count, order, sx, sy, sz = _grid(data, r_max / SUB)
    lo0, lo1, lo2 = lo[0], lo[1], lo[2]
    d0, d1, d2 = dims[0], dims[1], dims[2]
    for i in range(nq):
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


SMALL = 48  # up to this many candidates a fish's are sorted whole, more go through a heap


@njit(cache=True, nogil=True)
def _sift(cd: FloatArray, cj: IntArray, at: int, m: int) -> None:
    """Move entry ``at`` down the min-heap ``cd[:m], cj[:m]`` (squared distance, then
    index)."""
    d, j = cd[at], cj[at]
    while True:
        c = 2 * at + 1
        if c >= m:
            break
        if c + 1 < m and (cd[c + 1] < cd[c] or (cd[c + 1] == cd[c] and cj[c + 1] < cj[c])):
            c += 1
        if not (cd[c] < d or (cd[c] == d and cj[c] < j)):
            break
        cd[at] = cd[c]
        cj[at] = cj[c]
        at = c
    cd[at] = d
    cj[at] = j


@njit(cache=True, nogil=True)
def filtered_lists(
    position: FloatArray,
    forward: FloatArray,
    species: IntArray,
    radius: FloatArray,
    cos_half: FloatArray,
    kin: IntArray,
    cap: IntArray,
) -> tuple[IntArray, IntArray, FloatArray]:
    """Per fish ``i`` and filter ``b`` (``radius[i, b]``, ``cos_half[i, b]``, ``kin[i, b]``,
    ``cap[i, b]``; see the module docstring) the ``cap`` nearest other fish that pass the
    filter: CSR lists ``(start, neighbour, distance)`` over ``i * B + b``, nearest first
    (exactly equal distances by index).

    One grid scan per fish (cells as in :func:`_knn`, bounded by the fish's largest filter
    radius) collects its candidates in reach once; they are then taken nearest first
    (sorted whole when there are at most :data:`SMALL`, else popped from a heap, so a
    dense school costs ``m log m`` at most, and usually far less) and each filter's list
    takes the ones that pass until it holds ``cap`` or the candidates leave its radius.
    So the radius, field-of-view and species tests come before the cap: fish of another
    species or behind the fish never take the place of those the behaviour counts. With
    ``o = p_j - p_i``, ``dd = (o_x^2 + o_y^2) + o_z^2`` and ``d = sqrt(dd)``: in the radius
    when ``dd < r * r``; in view when ``cos_half < -1.5`` (all around), ``d <= 1e-12``
    (coincident) or ``(o_x f_x + o_y f_y) + o_z f_z >= cos_half * d``; ranked by ``dd``,
    then index.
    """
    n = position.shape[0]
    nf = radius.shape[1]
    k_max = 1
    for i in range(n):
        for b in range(nf):
            k_max = max(k_max, cap[i, b])
    best_d = np.empty(n * nf * k_max, dtype=np.float64)
    best_j = np.empty(n * nf * k_max, dtype=np.int64)
    found = np.zeros(n * nf, dtype=np.int64)
    reach = np.zeros(n)
    r_max = 0.0
    for i in range(n):
        for b in range(nf):
            if cap[i, b] > 0:
                reach[i] = max(reach[i], radius[i, b])
        r_max = max(r_max, reach[i])
    cd = np.empty(max(n, 1))  # one fish's candidates in reach: squared distance, index
    cj = np.empty(max(n, 1), dtype=np.int64)
    if n > 1 and r_max > 0.0:
        lo, dims, cell, count, order, sx, sy, sz = _grid(position, r_max / SUB)
        for t in range(n):  # points in cell order: neighbouring points scan the same memory
            i = order[t]
            ri = reach[i]
            if not ri > 0.0:
                continue
            bound = ri * ri
            x, y, z = position[i, 0], position[i, 1], position[i, 2]
            f0, f1, f2 = forward[i, 0], forward[i, 1], forward[i, 2]
            own = species[i]
            c0 = _cell(x, lo[0], cell, dims[0])
            c1 = _cell(y, lo[1], cell, dims[1])
            c2 = _cell(z, lo[2], cell, dims[2])
            z_lo, z_hi = max(c2 - SUB, 0), min(c2 + SUB, dims[2] - 1)
            m = 0
            for a in range(max(c0 - SUB, 0), min(c0 + SUB + 1, dims[0])):
                for c in range(max(c1 - SUB, 0), min(c1 + SUB + 1, dims[1])):
                    row = (a * dims[1] + c) * dims[2]
                    for e in range(count[row + z_lo], count[row + z_hi + 1]):
                        o0 = sx[e] - x
                        o1 = sy[e] - y
                        o2 = sz[e] - z
                        dd = (o0 * o0 + o1 * o1) + o2 * o2
                        if dd < bound and order[e] != i:
                            cd[m] = dd
                            cj[m] = order[e]
                            m += 1
            if m <= SMALL:
                for q in range(1, m):  # insertion sort by (dd, index)
                    dd, j = cd[q], cj[q]
                    at = q
                    while at > 0 and (cd[at - 1] > dd or (cd[at - 1] == dd and cj[at - 1] > j)):
                        cd[at] = cd[at - 1]
                        cj[at] = cj[at - 1]
                        at -= 1
                    cd[at] = dd
                    cj[at] = j
                for b in range(nf):  # each list walks the sorted candidates
                    k = cap[i, b]
                    r2 = radius[i, b] * radius[i, b]
                    ch, kb = cos_half[i, b], kin[i, b] != 0
                    s = i * nf + b
                    got = 0
                    for q in range(m if k > 0 else 0):
                        dd, j = cd[q], cj[q]
                        if not dd < r2:
                            break
                        if kb and species[j] != own:
                            continue
                        if ch >= -1.5:  # the view test, inline (a call costs more here)
                            d = math.sqrt(dd)
                            o0, o1, o2 = position[j, 0] - x, position[j, 1] - y, position[j, 2] - z
                            if d > 1e-12 and not (o0 * f0 + o1 * f1) + o2 * f2 >= ch * d:
                                continue
                        best_d[s * k_max + got] = dd
                        best_j[s * k_max + got] = j
                        got += 1
                        if got == k:
                            break
                    found[s] = got
                continue
            for h in range(m // 2 - 1, -1, -1):
                _sift(cd, cj, h, m)
            open_lists = 0
            for b in range(nf):
                open_lists += cap[i, b] > 0
            while m > 0 and open_lists > 0:  # pop the nearest; every open list looks at it
                dd, j = cd[0], cj[0]
                m -= 1
                cd[0] = cd[m]
                cj[0] = cj[m]
                _sift(cd, cj, 0, m)
                for b in range(nf):
                    s = i * nf + b
                    k = cap[i, b]
                    if found[s] >= k:
                        continue
                    if not dd < radius[i, b] * radius[i, b]:  # nearest first: it is done
                        found[s] += k + 1  # marked done, taken back below
                        open_lists -= 1
                        continue
                    if kin[i, b] != 0 and species[j] != own:
                        continue
                    ch = cos_half[i, b]
                    if ch >= -1.5:
                        d = math.sqrt(dd)
                        o0, o1, o2 = position[j, 0] - x, position[j, 1] - y, position[j, 2] - z
                        if d > 1e-12 and not (o0 * f0 + o1 * f1) + o2 * f2 >= ch * d:
                            continue
                    best_d[s * k_max + found[s]] = dd
                    best_j[s * k_max + found[s]] = j
                    found[s] += 1
                    open_lists -= found[s] == k
            for b in range(nf):
                s = i * nf + b
                if found[s] > cap[i, b]:
                    found[s] -= cap[i, b] + 1
    start = np.zeros(n * nf + 1, dtype=np.int64)
    for s in range(n * nf):
        start[s + 1] = start[s] + found[s]
    out_j = np.empty(start[n * nf], dtype=np.int64)
    out_d = np.empty(start[n * nf], dtype=np.float64)
    for s in range(n * nf):
        at = start[s]
        base = s * k_max
        for q in range(found[s]):
            out_j[at + q] = best_j[base + q]
            out_d[at + q] = math.sqrt(best_d[base + q])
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
    best_d, best_j, found = _knn(position, centres, radius, k)
    index = np.full((n, k), m, dtype=np.int64)
    dist = np.full((n, k), np.inf)
    for i in range(n):
        for s in range(found[i]):
            index[i, s] = best_j[i, s]
            dist[i, s] = np.sqrt(best_d[i, s])
    return index, dist
