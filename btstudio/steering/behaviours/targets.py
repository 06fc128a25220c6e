"""Seek, flee, pursuit, evade and wander (thesis 5.2; corrected pursuit prediction).

Targets come from the world's intents (``seek_target``, ``flee_target``,
``pursue_index``, ``evade_index``); a fish without a target gets a zero force. Seek-like
forces are ``(desired - velocity) * max_force / max_speed``: from rest, seeking gives
exactly ``max_force`` toward the target.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray, lengths, normalized, per_row
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry
from btstudio.steering.row_params import RowParams


def _steer_to(ctx: SteerContext, idx: IntArray, desired: FloatArray) -> FloatArray:
    scale = ctx.max_force[idx] / ctx.max_speed[idx]
    return (desired - ctx.velocity[idx]) * scale[:, None]


def seek_points(
    ctx: SteerContext, idx: IntArray, target: FloatArray, slowing_radius: float | FloatArray = 0.0
) -> FloatArray:
    """Seek ``target`` rows (NaN rows give zero); arrival slow-down inside the radius."""
    ok = ~np.isnan(target[:, 0])
    out = np.zeros((len(idx), 3))
    if not ok.any():
        return out
    sub = idx[ok]
    offset = target[ok] - ctx.position[sub]
    speed = ctx.max_speed[sub]
    slow = per_row(slowing_radius, len(idx))[ok]
    if (slow > 0).any():
        arrive = np.minimum(lengths(offset) / np.maximum(slow, 1e-12), 1.0)
        speed = speed * np.where(slow > 0, arrive, 1.0)
    out[ok] = _steer_to(ctx, sub, normalized(offset) * speed[:, None])
    return out


def flee_points(
    ctx: SteerContext, idx: IntArray, target: FloatArray, panic_radius: float | FloatArray = 0.0
) -> FloatArray:
    """Flee ``target`` rows (NaN rows, or beyond ``panic_radius`` when > 0, give zero)."""
    ok = ~np.isnan(target[:, 0])
    away = np.zeros((len(idx), 3))
    away[ok] = ctx.position[idx[ok]] - target[ok]
    panic = per_row(panic_radius, len(idx))
    if (panic > 0).any():
        ok &= (panic <= 0) | (lengths(away) < panic)
    out = np.zeros((len(idx), 3))
    if ok.any():
        sub = idx[ok]
        out[ok] = _steer_to(ctx, sub, normalized(away[ok]) * ctx.max_speed[sub][:, None])
    return out


def predicted_positions(
    ctx: SteerContext, idx: IntArray, target: IntArray, max_prediction: float | FloatArray = np.inf
) -> FloatArray:
    """Future position of each target fish: ``p_t + v_t * T``, NaN rows for no target.

    ``T = distance / (own max speed + target speed)`` (SEED-NOTES 3), capped.
    """
    n = ctx.n
    ok = (target >= 0) & (target < n) & (target != idx)
    out = np.full((len(idx), 3), np.nan)
    if not ok.any():
        return out
    t = target[ok]
    me = idx[ok]
    offset = ctx.position[t] - ctx.position[me]
    dist = lengths(offset)
    horizon = dist / (ctx.max_speed[me] + ctx.speed[t])
    cap = per_row(max_prediction, len(idx))[ok]
    horizon = np.minimum(horizon, cap)
    out[ok] = ctx.position[t] + ctx.velocity[t] * horizon[:, None]
    return out


def seek(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    return seek_points(ctx, idx, ctx.world.intents.seek_target[idx], p["slowing_radius"])


def flee(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    return flee_points(ctx, idx, ctx.world.intents.flee_target[idx], p["panic_radius"])


def pursuit(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    future = predicted_positions(ctx, idx, ctx.world.intents.pursue_index[idx], p["max_prediction"])
    return seek_points(ctx, idx, future)


def evade(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    p = RowParams.of(entry, len(idx))
    future = predicted_positions(ctx, idx, ctx.world.intents.evade_index[idx])
    return flee_points(ctx, idx, future, p["panic_radius"])


def wander(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    """Jitter each fish's wander point (seeded world RNG), project, steer toward it.

    The wander point ``w`` is a unit vector (stored in ``fish.wander``); each step
    ``w <- normalize(w + rate * U(-1, 1)^3 [+ bias * rate * prov_hat])``. The target is
    ``distance * forward + radius * w`` (vertical part scaled by ``vertical``); the force
    is ``max_force`` toward it.
    """
    p = RowParams.of(entry, len(idx))
    fish = ctx.world.fish
    rate = p["rate"][:, None]
    w = fish.wander[idx] + ctx.world.rng.uniform(-1.0, 1.0, size=(len(idx), 3)) * rate
    bias = p["provenance_bias"]
    if (bias > 0).any():
        w += normalized(fish.provenance[idx]) * (bias[:, None] * rate)
    w = normalized(w)
    fish.wander[idx] = w
    target = ctx.forward[idx] * p["distance"][:, None] + w * p["radius"][:, None]
    target[:, 1] *= p["vertical"]
    return normalized(target) * ctx.max_force[idx][:, None]
