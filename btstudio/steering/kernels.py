"""The compiled steering pass: every fish, every profile, the three combiners, one call.

:func:`steer_all` walks the priority slots of the compiled profile tables
(:mod:`steering.tables`) and, slot by slot, every fish whose profile has a row there:
it computes the row's behaviour (:mod:`steering.behaviour_kernels`), low-passes it
through the fish's per-behaviour accumulator, weights it and hands it to the fish's
combiner (weighted truncated sum, truncated running sum that stops computing a fish's
lower priorities once its budget is spent, or prioritised dithering). The semantics are
those of :mod:`btstudio.steering.combiners`.

The walk goes combiner by combiner, slot by slot and, within a slot, behaviour by
behaviour in name order, fish in index order: exactly the order the vectorised
combiners evaluated their groups in. That order matters for the random numbers only:
they are drawn by numpy *before* the call (``rand``, standard uniforms from the world's
generator) and consumed here in that order, so the stream is the one the vectorised code
drew (wander: three per computed fish; dithering: one roll per undecided fish and row).
The call returns how many it consumed; the caller rewinds the generator to exactly that.

numba's on-disk cache of :func:`steer_all` holds the behaviour kernels compiled into it
but is keyed on this file alone: after editing :mod:`steering.behaviour_kernels`, delete
the ``*.nbi`` / ``*.nbc`` files under ``__pycache__`` (else the old behaviours run).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from btstudio.sim.vecmath import BoolArray, FloatArray, IntArray
from btstudio.steering.behaviour_kernels import (
    avoidance,
    containment,
    flee_point,
    flocking,
    inner,
    level,
    norm3,
    predicted,
    seek_point,
    wander,
)

# behaviour codes: the catalogue's order (steering.tables.NAMES)
CONTAINMENT, AVOIDANCE, EVADE, FLEE, SEEK, PURSUIT = 0, 1, 2, 3, 4, 5
SEPARATION, COHESION, ALIGNMENT, SWARMING, LEVEL, WANDER, BALANCE = 6, 7, 8, 9, 10, 11, 12
WEIGHTED, RUNNING, DITHERING = 0, 1, 2


@inner
def _group_raw(
    code: int,
    members: IntArray,
    rows: IntArray,
    m: int,
    raw: FloatArray,
    params: FloatArray,
    escape: bool,
    position: FloatArray,
    velocity: FloatArray,
    forward: FloatArray,
    speed: FloatArray,
    max_speed: FloatArray,
    max_force: FloatArray,
    radius: FloatArray,
    band_low: FloatArray,
    band_high: FloatArray,
    provenance: FloatArray,
    wander_point: FloatArray,
    seek_target: FloatArray,
    flee_target: FloatArray,
    centres: FloatArray,
    radii: FloatArray,
    species: IntArray,
    corner_turn: IntArray,
    pursue: IntArray,
    evade: IntArray,
    candidates: IntArray,
    nb_start: IntArray,
    nb_index: IntArray,
    nb_dist: FloatArray,
    tank: FloatArray,
    rand: FloatArray,
    cursor: int,
    debug: bool,
    tip: FloatArray,
    pen: FloatArray,
    length: FloatArray,
    threat: IntArray,
    cone_r: FloatArray,
    cone_fov: FloatArray,
    cone_n: IntArray,
) -> int:
    """Raw forces of behaviour ``code`` for the group ``members[:m]`` (rows ``rows``) into
    ``raw[:m]``; returns the advanced random cursor.

    One call per group, a plain loop per behaviour inside: arrays are handed over once per
    group, and each fish's behaviour gets its state and row as numbers (an array argument
    costs a reference count on each call's entry and exit).
    """
    if code == CONTAINMENT:
        centre = (tank[0], tank[1], tank[2])
        for g in range(m):
            i, r = members[g], rows[g]
            prm = (params[r, 0], params[r, 1], params[r, 2], params[r, 3], params[r, 4])
            x, y, z, turn, t0, t1, t2, depth = containment(
                (position[i, 0], position[i, 1], position[i, 2]),
                (forward[i, 0], forward[i, 1], forward[i, 2]),
                speed[i], radius[i], max_force[i], prm, centre,
                provenance[i, 0], provenance[i, 2], corner_turn[i], escape,
            )  # fmt: skip
            raw[g, 0], raw[g, 1], raw[g, 2] = x, y, z
            corner_turn[i] = turn
            if debug:
                tip[i, 0], tip[i, 1], tip[i, 2] = t0, t1, t2
                pen[i] = depth
    elif code == AVOIDANCE:
        spheres = radii.shape[0] > 0 and candidates.shape[1] > 0
        for g in range(m):
            i, r = members[g], rows[g]
            raw[g, 0], raw[g, 1], raw[g, 2] = 0.0, 0.0, 0.0
            if not spheres:
                continue
            prm = (params[r, 0], params[r, 1], params[r, 2], params[r, 3], params[r, 4])
            x, y, z, reach, near = avoidance(
                i,
                (position[i, 0], position[i, 1], position[i, 2]),
                (forward[i, 0], forward[i, 1], forward[i, 2]),
                speed[i], radius[i], max_force[i], prm, centres, radii, candidates,
            )  # fmt: skip
            raw[g, 0], raw[g, 1], raw[g, 2] = x, y, z
            if debug:
                length[i] = reach
                if near >= 0:
                    threat[i] = near
    elif code == FLEE or code == SEEK:  # noqa: SIM109 - plain compares in the kernel
        target = flee_target if code == FLEE else seek_target
        for g in range(m):
            i = members[g]
            t = (target[i, 0], target[i, 1], target[i, 2])
            p = (position[i, 0], position[i, 1], position[i, 2])
            v = (velocity[i, 0], velocity[i, 1], velocity[i, 2])
            mf, ms, slow = max_force[i], max_speed[i], params[rows[g], 0]
            if code == FLEE:
                raw[g, 0], raw[g, 1], raw[g, 2] = flee_point(t, slow, p, v, mf, ms)
            else:
                raw[g, 0], raw[g, 1], raw[g, 2] = seek_point(t, slow, p, v, mf, ms)
    elif code == PURSUIT or code == EVADE:  # noqa: SIM109 - plain compares in the kernel
        n = position.shape[0]
        for g in range(m):
            i = members[g]
            mf, ms, slow = max_force[i], max_speed[i], params[rows[g], 0]
            k = pursue[i] if code == PURSUIT else evade[i]
            p = (position[i, 0], position[i, 1], position[i, 2])
            v = (velocity[i, 0], velocity[i, 1], velocity[i, 2])
            t = (np.nan, np.nan, np.nan)
            if k >= 0 and k < n and k != i:
                q = (position[k, 0], position[k, 1], position[k, 2])
                w = (velocity[k, 0], velocity[k, 1], velocity[k, 2])
                t = predicted(p, q, w, speed[k], np.inf if code == EVADE else slow, ms)
            if code == PURSUIT:
                raw[g, 0], raw[g, 1], raw[g, 2] = seek_point(t, 0.0, p, v, mf, ms)
            else:
                raw[g, 0], raw[g, 1], raw[g, 2] = flee_point(t, slow, p, v, mf, ms)
    elif code >= SEPARATION and code <= SWARMING:
        width = (nb_start.shape[0] - 1) // position.shape[0]
        for g in range(m):
            i, r = members[g], rows[g]
            at = i * width + int(params[r, 9])
            x, y, z, count = flocking(
                code,
                (position[i, 0], position[i, 1], position[i, 2]),
                (forward[i, 0], forward[i, 1], forward[i, 2]),
                (params[r, 0], params[r, 3], params[r, 4], params[r, 5], params[r, 6],
                 params[r, 7]),
                nb_start[at], nb_start[at + 1], position, forward, nb_index, nb_dist,
                max_force[i],
            )  # fmt: skip
            raw[g, 0], raw[g, 1], raw[g, 2] = x, y, z
            if debug:
                cone_r[code, i] = params[r, 0]
                cone_fov[code, i] = params[r, 1]
                cone_n[code, i] = count
    elif code == LEVEL:
        for g in range(m):
            i, r = members[g], rows[g]
            prm4 = (params[r, 0], params[r, 1], params[r, 2], params[r, 3])
            raw[g, 0], raw[g, 1], raw[g, 2] = level(
                position[i, 1], band_low[i], band_high[i], prm4, tank[3], max_force[i]
            )
    elif code == WANDER:
        for g in range(m):
            i, r = members[g], rows[g]
            u = (rand[cursor], rand[cursor + 1], rand[cursor + 2])
            cursor += 3
            prm = (params[r, 0], params[r, 1], params[r, 2], params[r, 3], params[r, 4])
            x, y, z, w0, w1, w2 = wander(
                u, prm,
                (forward[i, 0], forward[i, 1], forward[i, 2]),
                (provenance[i, 0], provenance[i, 1], provenance[i, 2]),
                (wander_point[i, 0], wander_point[i, 1], wander_point[i, 2]),
                max_force[i],
            )  # fmt: skip
            raw[g, 0], raw[g, 1], raw[g, 2] = x, y, z
            wander_point[i, 0], wander_point[i, 1], wander_point[i, 2] = w0, w1, w2
    else:  # BALANCE
        for g in range(m):
            i = members[g]
            raw[g, 0] = 0.0
            raw[g, 1] = -forward[i, 1] * max_force[i] * params[rows[g], 0]
            raw[g, 2] = 0.0
    return cursor


@inner
def _truncate(x: float, y: float, z: float, limit: float) -> tuple[float, float, float]:
    n = norm3(x, y, z)
    s = limit / max(n, 1e-12) if n > limit else 1.0
    return x * s, y * s, z * s


@njit(cache=True, nogil=True)
def steer_all(
    profile_of: IntArray,
    tables_i: tuple[IntArray, ...],
    tables_f: tuple[FloatArray, ...],
    world_f: tuple[FloatArray, ...],
    world_i: tuple[IntArray, ...],
    tank: FloatArray,
    acc: FloatArray,
    rand: FloatArray,
    out: FloatArray,
    debug: bool,
    dbg_f: tuple[FloatArray, ...],
    dbg_i: tuple[IntArray, ...],
    dbg_acc: FloatArray,
    dbg_computed: BoolArray,
    row_force: FloatArray,
    row_cut: BoolArray,
    first: IntArray,
    fresh: BoolArray,
) -> int:
    """Every fish's combined force into ``out``; returns the random numbers consumed.

    ``acc[code, i]`` are the accumulators (updated); with ``debug`` the accumulated force
    of each computed row goes to ``dbg_acc[code, i]`` (``dbg_computed`` marks it), the
    row's weighted magnitude to ``row_force[i, slot]`` and whether the running sum's
    budget cut the row off (shortened, or not computed because it was spent) to
    ``row_cut[i, slot]``. ``first[code]`` (-1 on entry) gets the rank at which behaviour
    ``code`` was first computed this step (its accumulator is created in that order);
    ``acc[code]`` of a ``fresh`` code (no accumulator yet) is zeroed first.
    """
    row_start, combiner, code_of, slot_types, slot_raw = tables_i
    multiplier, weight, accum, probability, params = tables_f
    # unpacked once: per-fish calls get plain arrays (no tuple handling per call)
    position, velocity, forward, speed, max_speed, max_force, radius = world_f[:7]
    band_low, band_high, provenance, wander_point, seek_target, flee_target = world_f[7:13]
    centres, radii, nb_dist = world_f[13:]
    species, corner_turn, pursue, evade, candidates, nb_start, nb_index = world_i
    tip, pen, length, cone_r, cone_fov = dbg_f
    threat, cone_n = dbg_i
    n = profile_of.shape[0]
    depth = slot_types.shape[0]
    members = np.empty(n, dtype=np.int64)
    rows = np.empty(n, dtype=np.int64)
    raw = np.empty((n, 3))
    for code in range(fresh.shape[0]):
        if fresh[code]:
            acc[code, :, :] = 0.0
    live = np.zeros(n, dtype=np.bool_)  # running sum: still in budget; dithering: undecided
    # int(np.int64(0)) / bool(np.bool_(False)), not 0 / False: a literal first value is
    # typed Literal[int](0) while inference runs and int64 after, and numba compiled
    # _group_raw (and containment) once for each (measured: ~5 s of a cold start)
    cursor = int(np.int64(0))
    ranked = 0
    for i in range(n):
        out[i, 0] = 0.0
        out[i, 1] = 0.0
        out[i, 2] = 0.0
    for comb in range(3):
        present = False
        for i in range(n):
            live[i] = combiner[profile_of[i]] == comb
            present = present or live[i]
        if not present:
            continue
        for j in range(depth):
            for s in range(slot_types.shape[1]):
                code = slot_types[j, s]
                if code < 0:
                    break
                # the group: fish of this combiner, in play, with `code` at slot j
                m = int(np.int64(0))
                all_raw = True
                escape = bool(np.bool_(False))
                for i in range(n):
                    if not live[i]:
                        continue
                    p = profile_of[i]
                    r = row_start[p] + j
                    if r >= row_start[p + 1] or code_of[r] != code:
                        continue
                    if comb == DITHERING:
                        roll = rand[cursor] < probability[r]
                        cursor += 1
                        if not roll:
                            continue
                    members[m] = i
                    rows[m] = r
                    m += 1
                    all_raw = all_raw and accum[r] >= 1.0
                    escape = escape or params[r, 4] > 0.5
                if m == 0:
                    continue
                if first[code] < 0:
                    first[code] = ranked
                    ranked += 1
                raw_only = slot_raw[j, code] == 1 or (slot_raw[j, code] == -1 and all_raw)
                cursor = _group_raw(
                    code, members, rows, m, raw, params, escape, position, velocity,
                    forward, speed, max_speed, max_force, radius, band_low, band_high,
                    provenance, wander_point, seek_target, flee_target, centres, radii,
                    species, corner_turn, pursue, evade, candidates, nb_start, nb_index,
                    nb_dist, tank, rand, cursor, debug, tip, pen, length, threat, cone_r,
                    cone_fov, cone_n,
                )  # fmt: skip
                for g in range(m):
                    i = members[g]
                    p = profile_of[i]
                    r = rows[g]
                    x, y, z = raw[g, 0], raw[g, 1], raw[g, 2]
                    if not raw_only:
                        a = accum[r]
                        x = acc[code, i, 0] + (x - acc[code, i, 0]) * a
                        y = acc[code, i, 1] + (y - acc[code, i, 1]) * a
                        z = acc[code, i, 2] + (z - acc[code, i, 2]) * a
                    acc[code, i, 0] = x
                    acc[code, i, 1] = y
                    acc[code, i, 2] = z
                    if debug:
                        dbg_acc[code, i, 0] = x
                        dbg_acc[code, i, 1] = y
                        dbg_acc[code, i, 2] = z
                        dbg_computed[code, i] = True
                    w = weight[r]
                    x, y, z = x * w, y * w, z * w
                    size = norm3(x, y, z)
                    if debug:
                        row_force[i, j] = size
                    limit = max_force[i] * multiplier[p]
                    if comb == WEIGHTED:
                        out[i, 0] += x
                        out[i, 1] += y
                        out[i, 2] += z
                    elif comb == RUNNING:
                        o0, o1, o2 = out[i, 0], out[i, 1], out[i, 2]
                        remaining = limit - norm3(o0, o1, o2)
                        if size < remaining:
                            out[i, 0] = o0 + x
                            out[i, 1] = o1 + y
                            out[i, 2] = o2 + z
                        else:
                            k = max(remaining, 0.0) / max(size, 1e-300)
                            out[i, 0] = o0 + x * k
                            out[i, 1] = o1 + y * k
                            out[i, 2] = o2 + z * k
                            live[i] = False
                            if debug:
                                for jj in range(j, row_start[p + 1] - row_start[p]):
                                    row_cut[i, jj] = True
                    elif size > 1e-12 * limit:  # dithering: a non-zero force decides
                        out[i, 0], out[i, 1], out[i, 2] = _truncate(x, y, z, limit)
                        live[i] = False
        if comb == WEIGHTED:
            for i in range(n):
                p = profile_of[i]
                if combiner[p] == WEIGHTED:
                    limit = max_force[i] * multiplier[p]
                    out[i, 0], out[i, 1], out[i, 2] = _truncate(
                        out[i, 0], out[i, 1], out[i, 2], limit
                    )
    return cursor
