"""Containment with the corner escape of thesis 5.5.2.

**Walls.** A feeler of length ``L = feeler_length + look_ahead * speed`` points ahead.
The walls are inset by the fish's radius (``r .. size - r`` on each axis). Per axis and
side the push ratio is ``max(tip_penetration / L, body_penetration / b)``: the feeler
tip beyond the inset wall, or the body centre closer than ``b = feeler_length / 2`` to
it (this catches a fish sliding fast along the glass at a shallow angle, whose feeler
barely touches; at the inset wall itself the ratio is 1). The force is
``max_force * gain * ratio`` along the inward wall normal.

**Corners.** A fish within ``corner_zone`` of an x wall and a z wall at once is in a
corner. The first time (``fish.corner_turn == 0``) it decides from its provenance vector
which way to turn, so that it keeps the sense in which it has been circling the tank:
the turn is the sign of the provenance vector's angular momentum about the tank's
vertical centre axis, ``sign(d.z * prov.x - d.x * prov.z)`` with ``d = p - centre``
(+1 = left, i.e. counter-clockwise seen from above; -1 = right). Where the thesis's
table applies cleanly (the fish came straight along one wall, ``|prov.x| >> |prov.z|``
or the reverse) this gives the same answer as the table; where the fish's recent path
mixes both walls (short walls, or a corner reached soon after the last one) the
table's "larger component" test picks the wrong wall and turns the fish back, while the
angular momentum still reads the circling sense correctly. The decision is kept without
re-deciding while the feeler still penetrates a side wall. The horizontal wall force
is then replaced by ``turn * left(forward) * max_force * gain * ratio`` - perpendicular
to the heading, with ``ratio`` the larger of the side walls' tip ratio and body ratio -
plus the braking part of the wall force (its component against the heading), so a fast
fish slows while it turns instead of hitting the glass. The turn is kept while the fish
is in the corner zone (a free feeler only pauses it: re-deciding each time the feeler
touched again let a fish dither in the corner); leaving the zone ends it. In the zone
a push out of the corner is added whatever the heading and speed, ``max_force * gain *
min(2 depth / corner_zone, 1)`` (``depth``: the smaller of the two walls' depths into
the zone), so it is in full in the inner half of the zone: a slow or hemmed-in fish (a
crowd at 500 fish pressing it into the glass, decoration next to the corner) does not
stay there, whatever its body length (the run report counts a corner from half a body
length, up to 5.5 cm for a pleco; the push used to start only 4 cm from the walls and
left a slow pleco or gourami between the two). It acts along the corner's bisector while
no turn is decided, else along the turn's exit (off the wall the fish came along, so it
keeps circling the tank the way it was going). Bottom and surface always act along
their normals.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray, einsum, left_of
from btstudio.steering.context import SteerContext
from btstudio.steering.profile import BehaviourEntry
from btstudio.steering.row_params import RowParams


def containment(ctx: SteerContext, idx: IntArray, entry: BehaviourEntry | RowParams) -> FloatArray:
    prm = RowParams.of(entry, len(idx))
    world = ctx.world
    centre = world.tank.centre
    p = ctx.rows(ctx.position, idx)  # read-only below: no copy when idx is every fish
    f = ctx.rows(ctx.forward, idx)
    r = ctx.rows(ctx.radius, idx)
    mf = ctx.rows(ctx.max_force, idx)
    base = prm["feeler_length"]
    length = np.maximum(base + prm["look_ahead"] * ctx.rows(ctx.speed, idx), 1e-6)
    body_margin = np.maximum(base * 0.5, 1e-6)[:, None]
    half = centre[None, :] - r[:, None]  # inset half-size per fish and axis
    q = p - centre  # position relative to the tank centre
    q_tip = q + f * length[:, None]
    tip = np.maximum(np.abs(q_tip) - half, 0.0) * np.sign(q_tip) / length[:, None]
    body = np.maximum(np.abs(q) - (half - body_margin), 0.0) * np.sign(q) / body_margin
    gain = mf * prm["gain"]
    ratio = np.where(np.abs(tip) >= np.abs(body), tip, body)
    push = ratio * -gain[:, None]
    escape = prm.flag("corner_escape")
    if escape.any():
        push = _corner_escape(ctx, idx, prm, escape, q, f, half, tip, body, gain, push)
    if ctx.debug is not None:
        ctx.debug.feeler_tip[idx] = q_tip + centre
        ctx.debug.feeler_penetration[idx] = (np.abs(tip) * length[:, None]).max(axis=1)
        ctx.debug.corner_turn[idx] = world.fish.corner_turn[idx]
    return push


def _corner_escape(
    ctx: SteerContext,
    idx: IntArray,
    prm: RowParams,
    escape: np.ndarray,
    q: FloatArray,
    f: FloatArray,
    half: FloatArray,
    tip: FloatArray,
    body: FloatArray,
    gain: FloatArray,
    push: FloatArray,
) -> FloatArray:
    """Replace the horizontal wall force of fish in a corner by the kept turn (+ braking)."""
    fish = ctx.world.fish
    depth = np.abs(q) - (half - prm["corner_zone"][:, None])
    in_corner = (depth[:, 0] > 0.0) & (depth[:, 2] > 0.0) & escape
    turn = fish.corner_turn[idx]
    if not in_corner.any() and not turn.any():
        return push
    side_tip = np.maximum(np.abs(tip[:, 0]), np.abs(tip[:, 2]))
    turn = np.where(in_corner, turn, 0)
    new = in_corner & (turn == 0) & (side_tip > 0.0)
    if new.any():
        rows = new.nonzero()[0]
        prov = fish.provenance[idx[rows]].copy()
        still = np.abs(prov[:, 0]) + np.abs(prov[:, 2]) < 1e-15
        prov[still] = f[rows][still]
        d = q[rows]
        sense = d[:, 2] * prov[:, 0] - d[:, 0] * prov[:, 2]
        turn[rows] = np.where(sense >= 0.0, 1, -1)
    fish.corner_turn[idx] = turn
    rows = (turn != 0).nonzero()[0]
    if rows.size:
        side_body = np.maximum(np.abs(body[rows, 0]), np.abs(body[rows, 2]))
        ratio = np.maximum(side_tip[rows], side_body)
        heading = f[rows]
        steer = left_of(heading) * (turn[rows] * gain[rows] * ratio)[:, None]
        normal = push[rows].copy()
        normal[:, 1] = 0.0
        along = np.minimum(einsum("ij,ij->i", normal, heading), 0.0)
        brake = heading * along[:, None]
        push[rows, 0] = steer[:, 0] + brake[:, 0]
        push[rows, 2] = steer[:, 2] + brake[:, 2]
    rows = in_corner.nonzero()[0]
    if rows.size:  # out of the corner, in full in its inner half
        zone = np.maximum(prm["corner_zone"][rows], 1e-9)
        deep = np.minimum(depth[rows, 0], depth[rows, 2]) / zone
        act = deep > 0.0
        out = gain[rows] * np.minimum(deep * 2.0, 1.0)
        s0, s2 = np.sign(q[rows, 0]), np.sign(q[rows, 2])
        t = turn[rows]
        free = act & (t == 0)  # along the bisector
        half = out * 0.7071067811865476
        push[rows, 0] -= np.where(free, s0 * half, 0.0)
        push[rows, 2] -= np.where(free, s2 * half, 0.0)
        exit_z = t == s0 * s2  # the turn's exit runs along the x wall: off the z wall
        push[rows, 2] -= np.where(act & (t != 0) & exit_z, s2 * out, 0.0)
        push[rows, 0] -= np.where(act & (t != 0) & ~exit_z, s0 * out, 0.0)
    return push
