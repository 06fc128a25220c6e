"""Compiled radar filters: the spatial query's answer as CSR arrays, per-behaviour views.

The kd-tree query (:mod:`btstudio.sim.radar`) answers ``(n, k)`` arrays with a sentinel
for "no neighbour"; :func:`compact_neighbours` flattens them into CSR form
(``start[i] .. start[i + 1]`` are fish i's neighbours, nearest first) so the steering
kernels walk only real neighbours. :func:`in_view` is the filter every flocking
behaviour applies to those candidates: within its radius, inside its field of view
(``cos_half`` = cosine of half the angle, below -1.5 for all around; coincident fish
always count) and, with ``same_species``, of the fish's own species.
"""

from __future__ import annotations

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


@njit(cache=True, nogil=True, inline="always")
def in_view(
    i: int,
    other: int,
    d: float,
    position: FloatArray,
    forward: FloatArray,
    species: IntArray,
    radius: float,
    cos_half: float,
    same_species: bool,
) -> bool:
    """Whether neighbour ``other`` at distance ``d`` counts for fish ``i`` (see module)."""
    if not d < radius:
        return False
    if cos_half >= -1.5 and not d <= 1e-12:
        ahead = (
            (position[other, 0] - position[i, 0]) * forward[i, 0]
            + (position[other, 1] - position[i, 1]) * forward[i, 1]
        ) + (position[other, 2] - position[i, 2]) * forward[i, 2]
        if not ahead / max(d, 1e-12) >= cos_half:
            return False
    return not (same_species and species[other] != species[i])
