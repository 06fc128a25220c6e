"""Spherical obstacle avoidance (thesis 5.2.6) with a cylinder test ahead of the fish.

The cylinder has the fish's radius and length ``L = min_length + look_ahead * speed``.
Candidate spheres come from the radar (centres within reach). In the fish's frame a
sphere (centre c, radius R) at forward distance ``a = (c - p) . f`` and lateral offset
``l = (c - p) - a f`` is a threat when ``0 <= a <= L + R`` and ``|l| <= R + r + s``
(``s`` = ``clearance``, a safety margin around the body); the threat is the one with the
smallest ``a``. With the proximity factor
``k = L / max(a - R, L / 10)`` (1 far away, up to 10 close in):

* lateral force ``-l_hat * max_force * lateral_gain * (R + r + s - |l|) / (R + r + s) * k``
  (a sphere dead ahead, ``l = 0``, is passed on the fish's right: ``f x up``);
* braking ``-f * max_force * braking * k``.

A fish whose body comes within the clearance of a sphere's surface (sliding along it, or
hit from behind or the side) is pushed straight out along ``p - c`` with
``max_force * 2 * (R + r + s - |p - c|) / s`` - a soft barrier before contact.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.radar import padded
from btstudio.sim.vecmath import FloatArray, IntArray, einsum, left_of
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry
from btstudio.steering.row_params import RowParams


def avoidance_length(
    ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams
) -> FloatArray:
    """Cylinder length of each fish in ``idx``."""
    p = RowParams.of(entry, len(idx))
    return p["min_length"] + p["look_ahead"] * ctx.speed[idx]


def obstacle_avoidance(
    ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams
) -> FloatArray:
    entry = RowParams.of(entry, len(idx))
    obstacles = ctx.world.obstacles
    m = len(obstacles)
    out = np.zeros((len(idx), 3))
    if m == 0 or ctx.obstacle_index.shape[1] == 0 or len(idx) == 0:
        return out
    cand = ctx.rows(ctx.obstacle_index, idx)  # (k, c)
    valid = cand < m
    length = avoidance_length(ctx, idx, entry)
    if ctx.debug is not None:
        ctx.debug.avoidance_length[idx] = length
    near = np.asarray(valid.any(axis=1))
    if near.all():
        out[:] = _avoid(
            ctx,
            idx,
            cand,
            valid,
            length,
            entry["clearance"],
            entry["lateral_gain"],
            entry["braking"],
        )
    elif near.any():  # only fish with a sphere in reach can get a force
        sub = near.nonzero()[0]
        out[sub] = _avoid(
            ctx,
            idx[sub],
            cand[sub],
            valid[sub],
            length[sub],
            entry["clearance"][sub],
            entry["lateral_gain"][sub],
            entry["braking"][sub],
        )
    return out


def _avoid(
    ctx: SteerContext,
    idx: IntArray,
    cand: IntArray,
    valid: np.ndarray,
    length: FloatArray,
    clearance: FloatArray,
    lateral_gain: FloatArray,
    braking: FloatArray,
) -> FloatArray:
    """The avoidance force of fish ``idx`` with candidate spheres ``cand`` (see above)."""
    obstacles = ctx.world.obstacles
    out = np.zeros((len(idx), 3))
    centres = np.take(padded(obstacles.centres, 1e9), cand, axis=0)
    radii = np.take(padded(obstacles.radii, 0.0), cand)
    p = ctx.rows(ctx.position, idx)
    f = ctx.rows(ctx.forward, idx)
    r = ctx.rows(ctx.radius, idx)
    mf = ctx.rows(ctx.max_force, idx)
    local = centres - p[:, None, :]
    ahead = einsum("ijk,ik->ij", local, f)
    lateral = local - ahead[:, :, None] * f[:, None, :]
    lat_d = np.sqrt(einsum("ijk,ijk->ij", lateral, lateral))
    clearance = np.maximum(clearance, 1e-6)
    reach = radii + (r + clearance)[:, None]
    threat = valid & (ahead >= 0.0) & (ahead <= length[:, None] + radii) & (lat_d <= reach)
    key = np.where(threat, ahead, np.inf)
    pick = np.argmin(key, axis=1)
    has = np.isfinite(key.min(axis=1))
    if has.any():
        rows = has.nonzero()[0]
        j = pick[rows]
        lat = lateral[rows, j]
        ld = lat_d[rows, j]
        side = np.where(
            ld[:, None] > 1e-9, -lat / np.maximum(ld, 1e-12)[:, None], -left_of(f[rows])
        )
        big_r = radii[rows, j]
        gap = ahead[rows, j] - big_r
        lm = length[rows]
        prox = lm / np.maximum(gap, lm / 10.0)
        overlap = (reach[rows, j] - ld) / reach[rows, j]
        lateral_f = side * (mf[rows] * lateral_gain[rows] * overlap * prox)[:, None]
        brake = -f[rows] * (mf[rows] * braking[rows] * prox)[:, None]
        out[rows] = lateral_f + brake
        if ctx.debug is not None:
            ctx.debug.avoidance_threat[idx[rows]] = cand[rows, j]
    # soft barrier: push out a body within the clearance of a sphere's surface
    dist = np.sqrt(einsum("ijk,ijk->ij", local, local))
    depth = np.where(valid, reach - dist, -np.inf)
    deepest = np.argmax(depth, axis=1)
    d_max = depth.max(axis=1)
    inside = (d_max > 0.0).nonzero()[0]
    if inside.size:
        j = deepest[inside]
        away = -local[inside, j] / np.maximum(dist[inside, j], 1e-12)[:, None]
        scale = mf[inside] * 2.0 * d_max[inside] / clearance[inside]
        out[inside] += away * scale[:, None]
    return out
