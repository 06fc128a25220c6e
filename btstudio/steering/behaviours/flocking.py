"""Cohesion, alignment, separation and Lennard-Jones swarming (thesis 5.3).

Each behaviour has its own ``radius`` and full field-of-view angle ``fov_deg``: a
neighbour k of fish i counts when ``|p_k - p_i| < radius`` and
``forward_i . (p_k - p_i) / |p_k - p_i| >= cos(fov_deg / 2)`` (coincident fish count).
Candidates are the radar's nearest neighbours (one index pass for all behaviours).
With ``same_species`` (default for cohesion, alignment and swarming, not separation)
only fish of the own species count: fish school with their kind but keep their distance
from everyone.

* cohesion: ``max_force * (mean(p_k) - p) / radius``
* alignment: ``max_force * (mean(forward_k) - forward)``
* separation: ``max_force * radius * sum((p - p_k) / |p - p_k|^2)``
* swarming: ``max_force * sum(F(d / scale) * (p - p_k) / d)`` with
  ``F(r) = -n A / r^(n+1) + m B / r^(m+1)`` (positive = repulsive).
"""

from __future__ import annotations

import math

import numpy as np

from btstudio.sim.vecmath import BoolArray, FloatArray, IntArray
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry


def neighbours_in_view(
    ctx: SteerContext, idx: IntArray, radius: float, fov_deg: float,
    same_species: bool = False,
) -> tuple[IntArray, FloatArray, FloatArray, BoolArray]:
    """``(neighbour_index, offset, distance, mask)`` for the fish ``idx``.

    ``offset[i, j] = p_k - p_i`` for the j-th radar neighbour k of fish ``idx[i]``; ``mask``
    marks the ones inside this behaviour's radius and field of view (and of the fish's
    own species when ``same_species``).
    """
    nb, offset, dist, cos_view = ctx.neighbour_geometry(idx)
    mask = dist < radius
    if fov_deg < 360.0:
        cos_half = math.cos(math.radians(fov_deg) / 2.0)
        mask &= (cos_view >= cos_half) | (dist <= 1e-12)
    if same_species and nb.shape[1]:
        mask &= ctx.neighbour_same_species(idx)
    return nb, offset, dist, mask


def _params(entry: BehaviourEntry) -> tuple[float, float]:
    return float(entry.param("radius")), float(entry.param("fov_deg"))


def _view(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry
          ) -> tuple[IntArray, FloatArray, FloatArray, BoolArray]:
    radius, fov = _params(entry)
    return neighbours_in_view(ctx, idx, radius, fov, bool(entry.param("same_species")))


def _record(ctx: SteerContext, entry: BehaviourEntry, idx: IntArray, mask: BoolArray) -> None:
    if ctx.debug is not None:
        radius, fov = _params(entry)
        ctx.debug.record_cone(entry.type, idx, radius, fov, mask.sum(axis=1))


def cohesion(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry) -> FloatArray:
    radius, _ = _params(entry)
    _, offset, _, mask = _view(ctx, idx, entry)
    _record(ctx, entry, idx, mask)
    count = mask.sum(axis=1)
    total = np.einsum("ij,ijk->ik", mask.astype(float), offset)
    centre_offset = total / np.maximum(count, 1)[:, None]
    return centre_offset * (ctx.max_force[idx] / radius)[:, None]


def alignment(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry) -> FloatArray:
    nb, _, _, mask = _view(ctx, idx, entry)
    _record(ctx, entry, idx, mask)
    count = mask.sum(axis=1)
    if nb.shape[1] == 0:
        return np.zeros((len(idx), 3))
    heading = np.einsum("ij,ijk->ik", mask.astype(float), ctx.neighbour_forward(idx))
    mean = heading / np.maximum(count, 1)[:, None]
    out = (mean - ctx.forward[idx]) * ctx.max_force[idx][:, None]
    out[count == 0] = 0.0
    return out


def separation(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry) -> FloatArray:
    radius, _ = _params(entry)
    _, offset, dist, mask = _view(ctx, idx, entry)
    _record(ctx, entry, idx, mask)
    weight = np.where(mask, 1.0 / np.maximum(dist, 1e-6) ** 2, 0.0)
    push = -np.einsum("ij,ijk->ik", weight, offset)
    return push * (ctx.max_force[idx] * radius)[:, None]


def swarming(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry) -> FloatArray:
    _, offset, dist, mask = _view(ctx, idx, entry)
    _record(ctx, entry, idx, mask)
    scale = float(entry.param("scale"))
    a, b = float(entry.param("a")), float(entry.param("b"))
    n, m = float(entry.param("n")), float(entry.param("m"))
    r = np.where(mask, np.maximum(dist, 1e-6) / scale, 1.0)
    magnitude = np.where(mask, -n * a / r ** (n + 1.0) + m * b / r ** (m + 1.0), 0.0)
    unit_away = -offset / np.where(mask, np.maximum(dist, 1e-6), 1.0)[:, :, None]
    force = np.einsum("ij,ijk->ik", magnitude, unit_away)
    return force * ctx.max_force[idx][:, None]
