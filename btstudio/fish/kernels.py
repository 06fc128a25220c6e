"""Compiled per-fish loops of the fish layer (numba, GIL released).

Each kernel reproduces its numpy formulation bit for bit (same operations in the same
order, no fast-math), so swapping one in never changes a seeded run:

* :func:`nearest_others` — the all-pairs k nearest school mates of one species
  (``perception``), distances as the kd-tree computes them, ties to the lower index
  (a stable sort's order, NaN last);
* :func:`flow_waypoints` — the flow-field cell lookup of every fish plus ``steps``
  moves along ``next_cell`` (``navigation.FlowField.waypoint``).

Import this module lazily (inside functions): ``btstudio validate`` never loads numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _before(a: float, b: float) -> bool:
    """Whether ``a`` sorts strictly before ``b`` (numpy's order: NaN after everything)."""
    if np.isnan(a):
        return False
    if np.isnan(b):
        return True
    return a < b


@njit(cache=True, nogil=True)
def nearest_others(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Distances and local indices of each point's ``min(k, m - 1)`` nearest other points.

    Equal to ``argsort(d, kind="stable")[:, :k]`` over the all-pairs distance matrix
    ``d[i, j] = |points[j] - points[i]|`` with ``d[i, i] = inf``.
    """
    m = points.shape[0]
    kk = min(k, m - 1)
    dist = np.empty((m, kk))
    index = np.empty((m, kk), dtype=np.int64)
    row = np.empty(m)
    for i in range(m):
        for j in range(m):
            dx = points[j, 0] - points[i, 0]
            dy = points[j, 1] - points[i, 1]
            dz = points[j, 2] - points[i, 2]
            row[j] = np.sqrt(dx * dx + dy * dy + dz * dz)
        row[i] = np.inf
        count = 0
        for j in range(m):
            dj = row[j]
            # stable insertion: after every kept entry that does not sort after dj
            pos = count
            while pos > 0 and _before(dj, dist[i, pos - 1]):
                pos -= 1
            if pos >= kk:
                continue
            last = min(count, kk - 1)
            for q in range(last, pos, -1):
                dist[i, q] = dist[i, q - 1]
                index[i, q] = index[i, q - 1]
            dist[i, pos] = dj
            index[i, pos] = j
            if count < kk:
                count += 1
    return dist, index


@njit(cache=True, nogil=True)
def flow_waypoints(
    positions: np.ndarray, cell_size: np.ndarray, next_cell: np.ndarray, steps: int
) -> np.ndarray:
    """The centre of the cell ``steps`` moves ahead on the flow field's path from each
    position (the position's cell clamped into the grid first)."""
    n = positions.shape[0]
    shape = next_cell.shape
    out = np.empty((n, 3))
    ijk = np.empty(3, dtype=np.int64)
    for r in range(n):
        for a in range(3):
            c = np.int64(np.floor(positions[r, a] / cell_size[a]))
            ijk[a] = min(max(c, 0), shape[a] - 1)
        for _ in range(max(1, steps)):
            i, j, k = ijk[0], ijk[1], ijk[2]
            ijk[0] = next_cell[i, j, k, 0]
            ijk[1] = next_cell[i, j, k, 1]
            ijk[2] = next_cell[i, j, k, 2]
        for a in range(3):
            out[r, a] = (ijk[a] + 0.5) * cell_size[a]
    return out
