"""The per-tick part of the run metrics (:class:`~btstudio.engine.run_metrics.Metrics`)
as one compiled pass over the fish (numba, GIL released).

At game sizes the report's ~60 small numpy calls per tick cost more than the step they
measure; :func:`sample_counts` does the same arithmetic in the same order (numpy's
summation order for the norms and the per-species sums, no fast-math), so the report
is bit for bit the one the numpy formulation gave. Import lazily: ``btstudio validate``
never loads numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from btstudio.bt.status import RUNNING, SUCCESS

_SUCCESS, _RUNNING = int(SUCCESS), int(RUNNING)  # compile-time constants


@njit(cache=True, nogil=True)
def _norm3(x: float, y: float, z: float) -> float:
    """``np.linalg.norm`` of one 3-vector (numpy sums the squares left to right)."""
    return np.sqrt((x * x + y * y) + z * z)


@njit(cache=True, nogil=True)
def sample_counts(
    pos: np.ndarray,
    finite: np.ndarray,
    velocity: np.ndarray,
    radius: np.ndarray,
    body_length: np.ndarray,
    band_low: np.ndarray,
    band_high: np.ndarray,
    species: np.ndarray,
    size: np.ndarray,
    centre: np.ndarray,
    height: float,
    cand: np.ndarray,
    centres: np.ndarray,
    radii: np.ndarray,
    streak: np.ndarray,
    band_in: np.ndarray,
    band_n: np.ndarray,
    pol_sum: np.ndarray,
    pol_n: np.ndarray,
) -> tuple[int, int, int]:
    """One tick of the metrics for fish at ``pos`` (non-finite ones already moved to the
    tank centre; ``finite`` marks the others): returns (outside, penetrations, longest
    corner streak) and updates ``streak`` and the per-species accumulators in place.

    ``cand`` are each fish's candidate obstacle spheres (sentinel rows of ``centres`` /
    ``radii`` are padding that never touches a fish)."""
    n = pos.shape[0]
    n_species = band_in.shape[0]
    outside = 0
    penetrations = 0
    longest = 0
    count = np.zeros(n_species, dtype=np.int64)
    inside = np.zeros(n_species, dtype=np.int64)
    unit_sum = np.zeros((n_species, 3))
    for i in range(n):
        r = radius[i]
        out = False
        for a in range(3):
            if pos[i, a] - r < 0.0 or pos[i, a] + r > size[a]:
                out = True
        if out:
            outside += 1
        for q in range(cand.shape[1]):
            c = cand[i, q]
            d = _norm3(
                centres[c, 0] - pos[i, 0], centres[c, 1] - pos[i, 1], centres[c, 2] - pos[i, 2]
            )
            if d < radii[c] + r:
                penetrations += 1
                break
        corner = True
        for a in (0, 2):
            half = centre[a] - r
            depth = np.abs(pos[i, a] - centre[a]) - (half - 0.5 * body_length[i])
            if not depth > 0.0:
                corner = False
        streak[i] = streak[i] + 1 if corner else 0
        if streak[i] > longest:
            longest = streak[i]
        if not finite[i]:
            continue
        k = species[i]
        y = pos[i, 1] / height
        if y >= band_low[i] and y <= band_high[i]:
            inside[k] += 1
        vx, vy, vz = velocity[i, 0], velocity[i, 1], velocity[i, 2]
        speed = max(_norm3(vx, vy, vz), 1e-12)
        if count[k] == 0:
            unit_sum[k, 0], unit_sum[k, 1], unit_sum[k, 2] = vx / speed, vy / speed, vz / speed
        else:
            unit_sum[k, 0] += vx / speed
            unit_sum[k, 1] += vy / speed
            unit_sum[k, 2] += vz / speed
        count[k] += 1
    for k in range(n_species):
        if count[k] == 0:
            continue
        band_in[k] += float(inside[k])
        band_n[k] += count[k]
        pol_sum[k] += _norm3(unit_sum[k, 0], unit_sum[k, 1], unit_sum[k, 2]) / count[k]
        pol_n[k] += 1
    return outside, penetrations, longest


@njit(cache=True, nogil=True)
def branch_counts(
    node_status: np.ndarray,
    rows: np.ndarray,
    agents: np.ndarray,
    species: np.ndarray,
    labels: int,
    counts: np.ndarray,
) -> None:
    """The statistics' branch count of one tick (``SessionStats.record``), added into
    ``counts[species * labels + branch]``: an agent's branch is the first of ``rows``
    whose status is SUCCESS or RUNNING, else ``len(rows)`` (none);
    ``species[a]`` is the species (a number of the caller's) of agent ``a`` (the slot's
    agents, not only those ticked: ``agents`` index it)."""
    for i in range(agents.shape[0]):
        a = agents[i]
        branch = rows.shape[0]
        for r in range(rows.shape[0]):
            status = node_status[rows[r], a]
            if status in (_SUCCESS, _RUNNING):
                branch = r
                break
        counts[species[a] * labels + branch] += 1
