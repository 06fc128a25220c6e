"""Containment with the corner escape of thesis 5.5.2.

**Walls.** A feeler of length ``L = feeler_length + look_ahead * speed`` points ahead.
The walls are inset by the fish's radius (``r .. size - r`` on each axis). Per axis the
penetration is ``max(tip beyond the inset wall, body beyond the wall inset by another
feeler_length / 2)`` - the body term catches a fish sliding sideways along the glass.
The force is ``max_force * gain * penetration / L`` along the inward wall normal.

**Corners.** A fish within ``corner_zone`` of an x wall and a z wall at once is in a
corner. The first time (``fish.corner_turn == 0``) it decides from its provenance vector
which way to turn: if ``|prov.x| > |prov.z|`` it came along the x axis, so it must leave
along z (away from the z wall), else along x (away from the x wall). The turn is the sense
that rotates its recent travel direction toward that escape direction (+1 = left, i.e.
counter-clockwise seen from above, -1 = right), so a fish circling the tank keeps circling
the same way - the thesis's table of four corners, derived instead of tabulated. The
decision is kept without re-deciding while the feeler still penetrates a side wall; the
horizontal wall forces are then replaced by ``turn * left(forward) * max_force * gain *
penetration / L``, perpendicular to the heading (plus the body term, so a fish pressed
into the glass is still pushed off). Leaving the corner zone, or a free feeler, ends the
turn. Bottom and surface always act along their normals.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray, left_of
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry


def containment(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry) -> FloatArray:
    world = ctx.world
    size = world.tank.size
    p = ctx.position[idx]
    f = ctx.forward[idx]
    r = ctx.radius[idx][:, None]
    mf = ctx.max_force[idx]
    base = float(entry.param("feeler_length"))
    length = base + float(entry.param("look_ahead")) * ctx.speed[idx]
    tip = p + f * length[:, None]
    lo = r
    hi = size[None, :] - r
    body_margin = base * 0.5
    pen_lo = np.maximum(np.maximum(lo - tip, 0.0), np.maximum(lo + body_margin - p, 0.0))
    pen_hi = np.maximum(np.maximum(tip - hi, 0.0), np.maximum(p - (hi - body_margin), 0.0))
    gain = mf * float(entry.param("gain")) / length
    push = (pen_lo - pen_hi) * gain[:, None]
    if bool(entry.param("corner_escape")):
        push = _corner_escape(ctx, idx, entry, p, f, lo, hi, tip, gain, push, body_margin)
    if ctx.debug is not None:
        ctx.debug.feeler_tip[idx] = tip
        ctx.debug.feeler_penetration[idx] = np.maximum(pen_lo, pen_hi).max(axis=1)
        ctx.debug.corner_turn[idx] = world.fish.corner_turn[idx]
    return push


def _corner_escape(
    ctx: SteerContext, idx: IntArray, entry: BehaviourEntry, p: FloatArray, f: FloatArray,
    lo: FloatArray, hi: FloatArray, tip: FloatArray, gain: FloatArray, push: FloatArray,
    body_margin: float,
) -> FloatArray:
    fish = ctx.world.fish
    zone = float(entry.param("corner_zone"))
    near_lo = p - lo < zone
    near_hi = hi - p < zone
    near_x = near_lo[:, 0] | near_hi[:, 0]
    near_z = near_lo[:, 2] | near_hi[:, 2]
    in_corner = near_x & near_z
    tip_pen = np.maximum(np.maximum(lo - tip, 0.0), np.maximum(tip - hi, 0.0))
    side_pen = np.maximum(tip_pen[:, 0], tip_pen[:, 2])
    turn = fish.corner_turn[idx]
    active = in_corner & (side_pen > 0.0)
    turn = np.where(active, turn, 0)
    new = active & (turn == 0)
    if new.any():
        rows = np.flatnonzero(new)
        prov = fish.provenance[idx[rows]]
        # outward normal signs of the corner's two walls
        nx = np.where(near_lo[rows, 0], -1.0, 1.0)
        nz = np.where(near_lo[rows, 2], -1.0, 1.0)
        along_x = np.abs(prov[:, 0]) > np.abs(prov[:, 2])
        escape = np.zeros((rows.size, 3))
        escape[:, 2] = np.where(along_x, -nz, 0.0)
        escape[:, 0] = np.where(along_x, 0.0, -nx)
        travel = prov.copy()
        travel[:, 1] = 0.0
        still = np.einsum("ij,ij->i", travel, travel) < 1e-18
        travel[still] = f[rows][still]
        sense = np.einsum("ij,ij->i", left_of(travel), escape)
        turn[rows] = np.where(sense >= 0.0, 1, -1)
    fish.corner_turn[idx] = turn
    rows = np.flatnonzero(turn != 0)
    if rows.size:
        body_lo = np.maximum(lo[rows] + body_margin - p[rows], 0.0)
        body_hi = np.maximum(p[rows] - (hi[rows] - body_margin), 0.0)
        body = (body_lo - body_hi) * gain[rows][:, None]
        steer = left_of(f[rows]) * (turn[rows] * gain[rows] * side_pen[rows])[:, None]
        push[rows, 0] = steer[:, 0] + body[:, 0]
        push[rows, 2] = steer[:, 2] + body[:, 2]
    return push
