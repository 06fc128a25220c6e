"""The steering behaviours for one fish, compiled (called by :mod:`steering.kernels`).

Each function computes one behaviour's raw force for one fish and returns it as three
floats. The caller (:func:`steering.kernels._group_raw`) reads the fish's state and its
row's parameters (catalogue order, see :mod:`steering.tables`) and hands them over as
plain numbers: a compiled call reference-counts every array argument on entry and exit,
which was most of the pass's run time when each behaviour took eight arrays; now only
the behaviours that walk other fish or spheres (avoidance, flocking) take arrays. What
a behaviour changes (corner turn, wander point) or shows (debug geometry) is returned.

The formulas are those documented in :mod:`btstudio.steering.behaviours` and are written
in the same operation order as the vectorised numpy versions there (which the tests keep
as the oracle), so the results are bit-identical to them, not merely close.

These kernels are called only from compiled code: :data:`inner` compiles them without the
Python-callable wrappers (less to compile on a cold cache).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from btstudio.sim.vecmath import FloatArray, IntArray

EPS = 1e-12
Vec = tuple[float, float, float]

_NO_ENTRY_POINTS: dict[str, Any] = {"no_cpython_wrapper": True, "no_cfunc_wrapper": True}
inner = njit(cache=True, nogil=True, **_NO_ENTRY_POINTS)
"""``@njit`` for kernels only compiled code calls (no Python or C entry points)."""


@inner
def dot3(a0: float, a1: float, a2: float, b0: float, b1: float, b2: float) -> float:
    """A 3-vector dot product summed as numpy's ``einsum("ij,ij->i")`` sums it here.

    Its SIMD loop adds ``(a0 b0 + a2 b2) + a1 b1``; summing in that order keeps the
    kernels bit-identical to the array code (measured, tests/steering/test_steer_kernels).
    """
    return (a0 * b0 + a2 * b2) + a1 * b1


@inner
def norm3(x: float, y: float, z: float) -> float:
    """``|v|`` as :func:`vecmath.lengths` computes it (see :func:`dot3`)."""
    return math.sqrt(dot3(x, y, z, x, y, z))


@inner
def normalized(x: float, y: float, z: float) -> Vec:
    """Unit vector (zero stays zero): ``v * (1 / |v|)`` as :func:`vecmath.normalized`."""
    n = norm3(x, y, z)
    s = 1.0 / max(n, EPS) if n > EPS else 0.0
    return x * s, y * s, z * s


@inner
def _sign(x: float) -> float:
    if x > 0.0:
        return 1.0
    if x < 0.0:
        return -1.0
    return x  # 0 (or NaN) as np.sign


@inner
def containment(
    p: Vec,
    f: Vec,
    speed: float,
    radius: float,
    max_force: float,
    prm: tuple[float, float, float, float, float],
    centre: Vec,
    v0: float,
    v2: float,
    turn: int,
    group_escape: bool,
) -> tuple[float, float, float, int, float, float, float, float]:
    """Wall feeler push with the corner escape (``behaviours.containment``).

    ``prm``: the row's first five parameters; ``v0, v2``: the fish's provenance x and z;
    ``turn``: its corner turn. Returns the force, the (new) corner turn, and the feeler
    tip and penetration for the debug record."""
    base = prm[0]
    length = max(base + prm[1] * speed, 1e-6)
    bm = max(base * 0.5, 1e-6)
    gain = max_force * prm[2]
    f0, f1, f2 = f
    h0, h1, h2 = centre[0] - radius, centre[1] - radius, centre[2] - radius
    q0, q1, q2 = p[0] - centre[0], p[1] - centre[1], p[2] - centre[2]
    t0, t1, t2 = q0 + f0 * length, q1 + f1 * length, q2 + f2 * length
    tip0 = max(abs(t0) - h0, 0.0) * _sign(t0) / length
    tip1 = max(abs(t1) - h1, 0.0) * _sign(t1) / length
    tip2 = max(abs(t2) - h2, 0.0) * _sign(t2) / length
    body0 = max(abs(q0) - (h0 - bm), 0.0) * _sign(q0) / bm
    body1 = max(abs(q1) - (h1 - bm), 0.0) * _sign(q1) / bm
    body2 = max(abs(q2) - (h2 - bm), 0.0) * _sign(q2) / bm
    p0 = (tip0 if abs(tip0) >= abs(body0) else body0) * -gain
    p1 = (tip1 if abs(tip1) >= abs(body1) else body1) * -gain
    p2 = (tip2 if abs(tip2) >= abs(body2) else body2) * -gain
    if group_escape:
        zone = prm[3]
        in_corner = (abs(q0) - (h0 - zone) > 0.0) and (abs(q2) - (h2 - zone) > 0.0)
        in_corner = in_corner and prm[4] > 0.5
        if in_corner or turn != 0:
            side_tip = max(abs(tip0), abs(tip2))
            if not in_corner:
                turn = 0
            elif turn == 0 and side_tip > 0.0:
                if abs(v0) + abs(v2) < 1e-15:
                    v0, v2 = f0, f2
                turn = 1 if q2 * v0 - q0 * v2 >= 0.0 else -1
            if turn != 0:
                ratio = max(side_tip, max(abs(body0), abs(body2)))
                l0, _, l2 = normalized(f2, 0.0, -f0)
                s = float(turn) * gain * ratio
                along = min(dot3(p0, 0.0, p2, f0, f1, f2), 0.0)
                p0 = l0 * s + f0 * along
                p2 = l2 * s + f2 * along
            if in_corner:  # out of the corner, in full in its inner half (``_corner_escape``)
                deep = min(abs(q0) - (h0 - zone), abs(q2) - (h2 - zone)) / max(zone, 1e-9)
                if deep > 0.0:
                    s0, s2 = _sign(q0), _sign(q2)
                    out = gain * min(deep * 2.0, 1.0)
                    if turn == 0:  # along the bisector
                        p0 -= s0 * (out * 0.7071067811865476)
                        p2 -= s2 * (out * 0.7071067811865476)
                    elif float(turn) == s0 * s2:  # along the exit: off the z wall
                        p2 -= s2 * out
                    else:  # off the x wall
                        p0 -= s0 * out
    pen = max(max(abs(tip0) * length, abs(tip1) * length), abs(tip2) * length)
    return p0, p1, p2, turn, t0 + centre[0], t1 + centre[1], t2 + centre[2], pen


@inner
def avoidance(
    i: int,
    p: Vec,
    f: Vec,
    speed: float,
    radius: float,
    max_force: float,
    prm: tuple[float, float, float, float, float],
    centres: FloatArray,
    radii: FloatArray,
    candidates: IntArray,
) -> tuple[float, float, float, float, int]:
    """Cylinder test against fish ``i``'s candidate spheres, soft barrier
    (``behaviours.avoidance``; the caller skips it when there are no spheres or no
    candidates). Returns the force, the cylinder's length and the threat (-1: none)."""
    m = radii.shape[0]
    kc = candidates.shape[1]
    length = prm[0] + prm[1] * speed
    clearance = max(prm[4], 1e-6)
    body = radius + clearance
    f0, f1, f2 = f
    best_a = np.inf
    best_j = -1
    b_lat0 = b_lat1 = b_lat2 = b_ld = b_r = b_reach = 0.0
    deep = -np.inf
    d_l0 = d_l1 = d_l2 = d_dist = 0.0
    for j in range(kc):
        c = candidates[i, j]
        if c >= m:
            continue
        l0 = centres[c, 0] - p[0]
        l1 = centres[c, 1] - p[1]
        l2 = centres[c, 2] - p[2]
        ahead = dot3(l0, l1, l2, f0, f1, f2)
        a0, a1, a2 = l0 - ahead * f0, l1 - ahead * f1, l2 - ahead * f2
        lat_d = norm3(a0, a1, a2)
        big_r = radii[c]
        reach = big_r + body
        if ahead >= 0.0 and ahead <= length + big_r and lat_d <= reach and ahead < best_a:
            best_a, best_j = ahead, j
            b_lat0, b_lat1, b_lat2, b_ld, b_r, b_reach = a0, a1, a2, lat_d, big_r, reach
        dist = norm3(l0, l1, l2)
        depth = reach - dist
        if depth > deep:
            deep = depth
            d_l0, d_l1, d_l2, d_dist = l0, l1, l2, dist
    o0 = o1 = o2 = 0.0
    threat = -1
    if best_j >= 0:
        if b_ld > 1e-9:
            s = max(b_ld, 1e-12)
            s0, s1, s2 = -b_lat0 / s, -b_lat1 / s, -b_lat2 / s
        else:
            s0, s1, s2 = normalized(f2, 0.0, -f0)
            s0, s1, s2 = -s0, -s1, -s2
        lm = length
        prox = lm / max(best_a - b_r, lm / 10.0)
        overlap = (b_reach - b_ld) / b_reach
        lat_scale = max_force * prm[2] * overlap * prox
        brake = max_force * prm[3] * prox
        o0 = s0 * lat_scale + -f0 * brake
        o1 = s1 * lat_scale + -f1 * brake
        o2 = s2 * lat_scale + -f2 * brake
        threat = candidates[i, best_j]
    if deep > 0.0:
        s = max(d_dist, 1e-12)
        scale = max_force * 2.0 * deep / clearance
        o0 += -d_l0 / s * scale
        o1 += -d_l1 / s * scale
        o2 += -d_l2 / s * scale
    return o0, o1, o2, length, threat


@inner
def steer_to(d0: float, d1: float, d2: float, v: Vec, mf: float, ms: float) -> Vec:
    """``(desired - velocity) * max_force / max_speed``."""
    scale = mf / ms
    return (d0 - v[0]) * scale, (d1 - v[1]) * scale, (d2 - v[2]) * scale


@inner
def seek_point(t: Vec, slow: float, p: Vec, v: Vec, mf: float, ms: float) -> Vec:
    """Seek a point (NaN: none) with arrival inside ``slow`` (``targets.seek_points``)."""
    if np.isnan(t[0]):
        return 0.0, 0.0, 0.0
    o0, o1, o2 = t[0] - p[0], t[1] - p[1], t[2] - p[2]
    speed = ms
    if slow > 0:
        arrive = min(norm3(o0, o1, o2) / max(slow, 1e-12), 1.0)
        speed = speed * arrive
    u0, u1, u2 = normalized(o0, o1, o2)
    return steer_to(u0 * speed, u1 * speed, u2 * speed, v, mf, ms)


@inner
def flee_point(t: Vec, panic: float, p: Vec, v: Vec, mf: float, ms: float) -> Vec:
    """Flee a point (NaN: none), only within ``panic`` when > 0 (``targets.flee_points``)."""
    if np.isnan(t[0]):
        return 0.0, 0.0, 0.0
    a0, a1, a2 = p[0] - t[0], p[1] - t[1], p[2] - t[2]
    if panic > 0 and not norm3(a0, a1, a2) < panic:
        return 0.0, 0.0, 0.0
    u0, u1, u2 = normalized(a0, a1, a2)
    return steer_to(u0 * ms, u1 * ms, u2 * ms, v, mf, ms)


@inner
def predicted(p: Vec, q: Vec, v: Vec, speed: float, cap: float, ms: float) -> Vec:
    """Future position of a target fish at ``q`` moving at ``v`` (``speed``), seen from
    ``p`` (``targets.predicted_positions``; the caller gives NaN for no target)."""
    o0, o1, o2 = q[0] - p[0], q[1] - p[1], (q[2] - p[2])
    horizon = min(norm3(o0, o1, o2) / (ms + speed), cap)
    return q[0] + v[0] * horizon, q[1] + v[1] * horizon, q[2] + v[2] * horizon


@inner
def flocking(
    code: int,
    p: Vec,
    f: Vec,
    prm: tuple[float, float, float, float, float, float],
    lo: int,
    hi: int,
    position: FloatArray,
    forward: FloatArray,
    nb_index: IntArray,
    nb_dist: FloatArray,
    mf: float,
) -> tuple[float, float, float, int]:
    """Separation (6), cohesion (7), alignment (8) or swarming (9); also the count seen.

    The neighbours are entries ``lo .. hi - 1`` of the radar's lists: fish ``p``'s list
    for this row's flocking slot (:data:`steering.tables.FLOCK_SLOT`), already filtered
    by radius, field of view and species and capped at ``max_neighbours``, nearest
    first. ``prm``: the row's radius and its parameters 3 to 7 (swarming's).
    """
    radius = prm[0]
    s0 = s1 = s2 = 0.0
    count = 0
    p0, p1, p2 = p
    for e in range(lo, hi):
        d = nb_dist[e]
        k = nb_index[e]
        o0 = position[k, 0] - p0
        o1 = position[k, 1] - p1
        o2 = position[k, 2] - p2
        count += 1
        if code == 8:
            s0 += forward[k, 0]
            s1 += forward[k, 1]
            s2 += forward[k, 2]
        elif code == 6:
            dd = max(d, 1e-6)
            w = 1.0 / (dd * dd)
            s0 += w * o0
            s1 += w * o1
            s2 += w * o2
        elif code == 7:
            s0 += o0
            s1 += o1
            s2 += o2
        else:
            dd = max(d, 1e-6)
            rs = dd / prm[1]
            n, m = prm[4], prm[5]
            mag = -n * prm[2] / rs ** (n + 1.0) + m * prm[3] / rs ** (m + 1.0)
            s0 += mag * (-o0 / dd)
            s1 += mag * (-o1 / dd)
            s2 += mag * (-o2 / dd)
    if code == 6:
        k6 = mf * radius
        return -s0 * k6, -s1 * k6, -s2 * k6, count
    if code == 7:
        c = float(max(count, 1))
        k7 = mf / radius
        return s0 / c * k7, s1 / c * k7, s2 / c * k7, count
    if code == 8:
        if count == 0:
            return 0.0, 0.0, 0.0, 0
        c = float(count)
        return (s0 / c - f[0]) * mf, (s1 / c - f[1]) * mf, (s2 / c - f[2]) * mf, count
    return s0 * mf, s1 * mf, s2 * mf, count


@inner
def level(
    y: float,
    low: float,
    high: float,
    prm: tuple[float, float, float, float],
    height: float,
    mf: float,
) -> Vec:
    """Vertical push back into the depth band (``attitude.level``): the row's own band
    where set (``prm[2:4]``), else the fish's ``low .. high``."""
    low = low if np.isnan(prm[2]) else prm[2]
    high = high if np.isnan(prm[3]) else prm[3]
    below = max(low * height - y, 0.0)
    above = max(y - high * height, 0.0)
    return 0.0, (below - above) * (mf * prm[1] / prm[0]), 0.0


@inner
def wander(
    u: Vec,
    prm: tuple[float, float, float, float, float],
    f: Vec,
    v: Vec,
    w: Vec,
    mf: float,
) -> tuple[float, float, float, float, float, float]:
    """Jitter the wander point ``w`` by the pre-drawn uniforms ``u`` (``targets.wander``;
    ``v``: the provenance); returns the force and the new wander point."""
    rate = prm[2]
    w0 = w[0] + (-1.0 + 2.0 * u[0]) * rate
    w1 = w[1] + (-1.0 + 2.0 * u[1]) * rate
    w2 = w[2] + (-1.0 + 2.0 * u[2]) * rate
    bias = prm[4]
    if bias > 0:
        v0, v1, v2 = normalized(v[0], v[1], v[2])
        br = bias * rate
        w0, w1, w2 = w0 + v0 * br, w1 + v1 * br, w2 + v2 * br
    w0, w1, w2 = normalized(w0, w1, w2)
    t0 = f[0] * prm[0] + w0 * prm[1]
    t1 = (f[1] * prm[0] + w1 * prm[1]) * prm[3]
    t2 = f[2] * prm[0] + w2 * prm[1]
    n0, n1, n2 = normalized(t0, t1, t2)
    return n0 * mf, n1 * mf, n2 * mf, w0, w1, w2
