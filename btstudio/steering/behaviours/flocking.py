"""Cohesion, alignment, separation and Lennard-Jones swarming (thesis 5.3).

Each behaviour has its own ``radius`` and full field-of-view angle ``fov_deg``: a
neighbour k of fish i counts when ``|p_k - p_i| < radius`` and
``forward_i . (p_k - p_i) / |p_k - p_i| >= cos(fov_deg / 2)`` (coincident fish count).
With ``same_species`` (default for cohesion, alignment and swarming, not separation)
only fish of the own species count: fish school with their kind but keep their distance
from everyone. Of the neighbours that pass these tests the ``max_neighbours`` nearest
count (the filters come first, then the cap). Candidates are the radar's dense scan of
every fish within the largest radius, nearest first; this vectorised form is the
compiled kernels' oracle (the kernels get the same lists filtered by the radar).

* cohesion: ``max_force * (mean(p_k) - p) / radius``
* alignment: ``max_force * (mean(forward_k) - forward)``
* separation: ``max_force * radius * sum((p - p_k) / |p - p_k|^2)``
* swarming: ``max_force * sum(F(d / scale) * (p - p_k) / d)`` with
  ``F(r) = -n A / r^(n+1) + m B / r^(m+1)`` (positive = repulsive).
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.vecmath import BoolArray, FloatArray, IntArray, einsum, per_row
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry
from btstudio.steering.row_params import RowParams


def neighbours_in_view(
    ctx: SteerContext,
    idx: IntArray,
    radius: float | FloatArray,
    fov_deg: float | FloatArray,
    same_species: bool | np.ndarray = False,
    max_neighbours: float | FloatArray = np.inf,
) -> tuple[IntArray, FloatArray, FloatArray, BoolArray]:
    """``(neighbour_index, offset, distance, mask)`` for the fish ``idx``.

    ``offset[i, j] = p_k - p_i`` for the j-th radar neighbour k of fish ``idx[i]``; ``mask``
    marks the ones inside this behaviour's radius and field of view (and of the fish's
    own species when ``same_species``), at most the ``max_neighbours`` nearest of them.
    Parameters may be scalars or one value per fish.
    """
    m = len(idx)
    nb, offset, dist, cos_view = ctx.neighbour_geometry(idx)
    radius_a = per_row(radius, m)
    fov_a = per_row(fov_deg, m)
    mask = dist < radius_a[:, None]
    if (fov_a < 360.0).any():
        cos_half = np.where(fov_a < 360.0, np.cos(np.radians(fov_a) / 2.0), -2.0)
        mask &= (cos_view >= cos_half[:, None]) | (dist <= 1e-12)
    kin = per_row(same_species, m, bool)
    if kin.any() and nb.shape[1]:
        same = ctx.neighbour_same_species(idx)
        mask &= same | ~kin[:, None]
    cap = per_row(max_neighbours, m)
    mask &= np.cumsum(mask, axis=1) <= cap[:, None]  # the scan is nearest first
    return nb, offset, dist, mask


def _view(
    ctx: SteerContext, idx: IntArray, p: RowParams
) -> tuple[IntArray, FloatArray, FloatArray, BoolArray]:
    return neighbours_in_view(
        ctx, idx, p["radius"], p["fov_deg"], p.flag("same_species"), p["max_neighbours"]
    )


def _record(ctx: SteerContext, p: RowParams, idx: IntArray, mask: BoolArray) -> None:
    if ctx.debug is not None:
        ctx.debug.record_cone(p.type, idx, p["radius"], p["fov_deg"], mask.sum(axis=1))


def cohesion(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    _, offset, _, mask = _view(ctx, idx, p)
    _record(ctx, p, idx, mask)
    count = mask.sum(axis=1)
    total = einsum("ij,ijk->ik", mask.astype(float), offset)
    centre_offset = total / np.maximum(count, 1)[:, None]
    return centre_offset * (ctx.max_force[idx] / p["radius"])[:, None]


def alignment(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    nb, _, _, mask = _view(ctx, idx, p)
    _record(ctx, p, idx, mask)
    count = mask.sum(axis=1)
    if nb.shape[1] == 0:
        return np.zeros((len(idx), 3))
    heading = einsum("ij,ijk->ik", mask.astype(float), ctx.neighbour_forward(idx))
    mean = heading / np.maximum(count, 1)[:, None]
    out = (mean - ctx.forward[idx]) * ctx.max_force[idx][:, None]
    out[count == 0] = 0.0
    return out


def separation(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    _, offset, dist, mask = _view(ctx, idx, p)
    _record(ctx, p, idx, mask)
    weight = np.where(mask, 1.0 / np.maximum(dist, 1e-6) ** 2, 0.0)
    push = -einsum("ij,ijk->ik", weight, offset)
    return push * (ctx.max_force[idx] * p["radius"])[:, None]


def swarming(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    _, offset, dist, mask = _view(ctx, idx, p)
    _record(ctx, p, idx, mask)
    scale = p["scale"][:, None]
    a, b = p["a"][:, None], p["b"][:, None]
    n, m = p["n"][:, None], p["m"][:, None]
    r = np.where(mask, np.maximum(dist, 1e-6) / scale, 1.0)
    magnitude = np.where(mask, -n * a / r ** (n + 1.0) + m * b / r ** (m + 1.0), 0.0)
    unit_away = -offset / np.where(mask, np.maximum(dist, 1e-6), 1.0)[:, :, None]
    force = einsum("ij,ijk->ik", magnitude, unit_away)
    return force * ctx.max_force[idx][:, None]
