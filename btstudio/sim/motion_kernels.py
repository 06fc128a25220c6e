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

from btstudio.sim.vecmath import FloatArray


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
