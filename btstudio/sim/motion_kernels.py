"""Compiled integration: water drag, move, face the velocity, provenance (one pass).

The arithmetic is exactly :meth:`btstudio.sim.world.World.integrate`'s motion model
(implicit drag ``v' = (v + F dt / m) / (1 + k dt / m)``, ``k = max_force / v_max``,
semi-implicit Euler for the position), written per fish in the same operation order so
results are bit-identical to the former array expression (numpy's ``einsum`` sums a
3-vector dot product as ``(x0 y0 + x2 y2) + x1 y1``, and so does the speed here).
"""

from __future__ import annotations

import math

from numba import njit

from btstudio.sim.vecmath import FloatArray, IntArray

CLEARANCE = 1e-6  # m: how far outside a surface the last line puts a fish


@njit(cache=True, nogil=True)
def integrate_fish(
    force: FloatArray,
    velocity: FloatArray,
    position: FloatArray,
    forward: FloatArray,
    provenance: FloatArray,
    mass: FloatArray,
    max_speed: FloatArray,
    max_force: FloatArray,
    speed_factor: FloatArray,
    dt: float,
    a: float,
    out_velocity: FloatArray,
    out_position: FloatArray,
    out_forward: FloatArray,
    out_provenance: FloatArray,
) -> None:
    """One step for every fish into the ``out_`` arrays (the inputs are left as they are)."""
    keep = 1.0 - a
    for i in range(force.shape[0]):
        sf = speed_factor[i]
        if sf < 1e-3:
            sf = 1e-3
        k = max_force[i] / (max_speed[i] * sf)
        inv_m = 1.0 / mass[i]
        push = dt * inv_m
        damp = 1.0 + k * dt * inv_m
        v0 = (velocity[i, 0] + force[i, 0] * push) / damp
        v1 = (velocity[i, 1] + force[i, 1] * push) / damp
        v2 = (velocity[i, 2] + force[i, 2] * push) / damp
        d0 = v0 * dt
        d1 = v1 * dt
        d2 = v2 * dt
        out_velocity[i, 0] = v0
        out_velocity[i, 1] = v1
        out_velocity[i, 2] = v2
        out_position[i, 0] = position[i, 0] + d0
        out_position[i, 1] = position[i, 1] + d1
        out_position[i, 2] = position[i, 2] + d2
        speed = math.sqrt((v0 * v0 + v2 * v2) + v1 * v1)  # einsum's order (see module)
        if speed > 1e-4 * max_speed[i]:
            s = max(speed, 1e-12)
            out_forward[i, 0] = v0 / s
            out_forward[i, 1] = v1 / s
            out_forward[i, 2] = v2 / s
        else:
            out_forward[i, 0] = forward[i, 0]
            out_forward[i, 1] = forward[i, 1]
            out_forward[i, 2] = forward[i, 2]
        out_provenance[i, 0] = d0 * a + provenance[i, 0] * keep
        out_provenance[i, 1] = d1 * a + provenance[i, 1] * keep
        out_provenance[i, 2] = d2 * a + provenance[i, 2] * keep


@njit(cache=True, nogil=True)
def _first_contact(
    a0: float, a1: float, a2: float, b0: float, b1: float, b2: float,
    c0: float, c1: float, c2: float, need: float,
) -> float:  # fmt: skip
    """The fraction ``t`` in [0, 1] of the step from ``a`` to ``b`` at which a body comes
    within ``need`` of ``c`` (2.0: it never does; 0.0: it started within)."""
    s0, s1, s2 = b0 - a0, b1 - a1, b2 - a2
    o0, o1, o2 = a0 - c0, a1 - c1, a2 - c2
    cc = (o0 * o0 + o1 * o1) + o2 * o2 - need * need
    if cc < 0.0:
        return 0.0
    aa = (s0 * s0 + s1 * s1) + s2 * s2
    bb = (o0 * s0 + o1 * s1) + o2 * s2
    if aa <= 0.0 or bb >= 0.0:
        return 2.0
    disc = bb * bb - aa * cc
    if disc < 0.0:
        return 2.0
    t = (-bb - math.sqrt(disc)) / aa
    return t if t <= 1.0 else 2.0


@njit(cache=True, nogil=True)
def project_out(
    before: FloatArray,
    position: FloatArray,
    velocity: FloatArray,
    radius: FloatArray,
    candidates: IntArray,
    centres: FloatArray,
    radii: FloatArray,
    size: FloatArray,
) -> int:
    """The last line, in place: a fish whose step from ``before`` to ``position`` runs its
    body into an obstacle sphere (``candidates[i]``: the spheres near its path, sentinel
    ``len(radii)``) stops at the first contact, :data:`CLEARANCE` outside the surface, and
    loses the velocity component into it (it slides on, it does not bounce); then a body
    poking through the glass, bottom or surface is put back inside the same way. The
    swept test means no step is long enough to jump through a sphere. Steering should
    never let this act; even a fish fleeing a tap of the largest strength at many times
    its cruising speed cannot pass through anything. Returns how many fish it moved."""
    moved = 0
    m = radii.shape[0]
    for i in range(position.shape[0]):
        r = radius[i]
        a0, a1, a2 = before[i, 0], before[i, 1], before[i, 2]
        p0, p1, p2 = position[i, 0], position[i, 1], position[i, 2]
        hit = False
        best, best_c = 2.0, -1
        for j in range(candidates.shape[1]):
            c = candidates[i, j]
            if c < m:
                t = _first_contact(
                    a0, a1, a2, p0, p1, p2, centres[c, 0], centres[c, 1], centres[c, 2],
                    radii[c] + r,
                )  # fmt: skip
                if t < best:
                    best, best_c = t, c
        for _ in range(2):  # the contact point may touch a neighbouring sphere: again
            if best_c < 0:
                break
            hit = True
            e0 = a0 + (p0 - a0) * best
            e1 = a1 + (p1 - a1) * best
            e2 = a2 + (p2 - a2) * best
            n0, n1, n2 = e0 - centres[best_c, 0], e1 - centres[best_c, 1], e2 - centres[best_c, 2]
            d = math.sqrt((n0 * n0 + n1 * n1) + n2 * n2)
            if d > 1e-12:
                n0, n1, n2 = n0 / d, n1 / d, n2 / d
            else:  # at the very centre: out upward
                n0, n1, n2 = 0.0, 1.0, 0.0
            out = radii[best_c] + r + CLEARANCE
            p0 = centres[best_c, 0] + n0 * out
            p1 = centres[best_c, 1] + n1 * out
            p2 = centres[best_c, 2] + n2 * out
            into = (velocity[i, 0] * n0 + velocity[i, 1] * n1) + velocity[i, 2] * n2
            if into < 0.0:
                velocity[i, 0] -= into * n0
                velocity[i, 1] -= into * n1
                velocity[i, 2] -= into * n2
            a0, a1, a2 = p0, p1, p2
            best, best_c = 2.0, -1
            for j in range(candidates.shape[1]):  # still inside another one?
                c = candidates[i, j]
                if c < m:
                    t = _first_contact(
                        p0, p1, p2, p0, p1, p2, centres[c, 0], centres[c, 1], centres[c, 2],
                        radii[c] + r,
                    )  # fmt: skip
                    if t < best:
                        best, best_c = t, c
        position[i, 0], position[i, 1], position[i, 2] = p0, p1, p2
        for k in range(3):
            lo = r + CLEARANCE
            hi = max(size[k] - r - CLEARANCE, lo)
            x = position[i, k]
            if x < lo or x > hi:
                hit = True
                if (x < lo and velocity[i, k] < 0.0) or (x > hi and velocity[i, k] > 0.0):
                    velocity[i, k] = 0.0
                position[i, k] = min(max(x, lo), hi)
        if hit:
            moved += 1
    return moved
