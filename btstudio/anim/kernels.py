"""The compiled animation frame: gait, spine, path, bender, stiffness, frames and fins.

One call of :func:`update_frame` advances every fish of a :class:`~.locomotion.Locomotion`
(all species at once): per fish it runs the same algorithm, in the same floating-point
order where it matters, as the vectorised numpy reference (:mod:`.reference`) and the
per-fish Python loop of the benchmark, which the tests hold it to (1e-9).

Layout (Python only lays out data): fish are padded to the largest segment count
``S_max``; ``segs[i]`` is fish ``i``'s own count and only its first ``segs[i]`` bones,
offsets and joints ``0..segs[i]`` are meaningful (padded joints repeat the tail, padded
frames the last segment's). Per-fish scalar parameters are the columns of ``params``
(the ``P_*`` indices below); the spring matrices and bender windows are per layout
(``layout[i]`` indexes them). Ring buffers are padded to the largest capacity.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numba import njit

from btstudio.anim import path_kernels as pk
from btstudio.anim.fins import DISPLAY_DAMPING, DISPLAY_DORSAL, DISPLAY_PECTORAL

# columns of the per-fish parameter matrix
P_STROUHAL = 0
P_TAIL_AMPLITUDE = 1
P_HALF_SPEED = 2
P_MAX_FREQUENCY = 3
P_BLEND = 4
P_TURN_START = 5
P_TURN_END = 6
P_TURN_MIN = 7
P_STIFFNESS = 8
P_SMOOTHING = 9
P_SPEED_SMOOTHING = 10
P_STAGE_LAG = 11
P_DRIVE_SCALE = 12
P_TAIL_GAIN = 13
P_CRUISE = 14
P_PECT_ANGLE = 15  # pairs: [at rest, at cruise]
P_PECT_AMPLITUDE = 17
P_PECT_RATE = 19
P_PECT_PHASE = 21
P_DORSAL_ANGLE = 22
P_DORSAL_AMPLITUDE = 24
P_DORSAL_RATE = 26
P_CAUDAL_AMPLITUDE = 28
P_CAUDAL_LAG = 30
P_WAVE_GAIN = 31
N_PARAMS = 32

LATTICE = 24
BLEND_TIME = 0.25  # seconds: time constant of the turn-dependent blend
TRIM_MARGIN = 4  # support points kept beyond the tail's section
_EPS = 1e-12
_TWO_PI = 2.0 * math.pi
_STEP_PHASE = 2.0 * math.pi / LATTICE
_NO_ENTRY_POINTS: dict[str, Any] = {"no_cpython_wrapper": True, "no_cfunc_wrapper": True}
_inner = njit(cache=True, nogil=True, **_NO_ENTRY_POINTS)
"""``@njit`` for the kernels only :func:`update_frame` calls: no Python or C entry points
(their wrappers would be compiled on a cold cache for nothing)."""


@njit(cache=True, nogil=True, inline="always")
def _lerp(params: np.ndarray, i: int, col: int, s: float) -> float:
    a = params[i, col]
    return a + (params[i, col + 1] - a) * s


@_inner
def _matvec(
    powers: np.ndarray,
    lay: int,
    k: int,
    x: np.ndarray,
    i: int,
    rows: int,
    size: int,
    out: np.ndarray,
) -> None:
    """``out[:rows] = powers[lay, k, :rows, :size] @ x[i, :size]``, four rows at a time:
    each row's sum keeps its order (same bits), the four chains overlap in the CPU."""
    m = powers[lay, k]
    r = 0
    while r + 4 <= rows:
        a0 = a1 = a2 = a3 = 0.0
        for c in range(size):
            xc = x[i, c]
            a0 += m[r, c] * xc
            a1 += m[r + 1, c] * xc
            a2 += m[r + 2, c] * xc
            a3 += m[r + 3, c] * xc
        out[r], out[r + 1], out[r + 2], out[r + 3] = a0, a1, a2, a3
        r += 4
    while r < rows:
        acc = 0.0
        for c in range(size):
            acc += m[r, c] * x[i, c]
        out[r] = acc
        r += 1


@_inner
def _advance_spring(
    x: np.ndarray,
    i: int,
    tmp: np.ndarray,
    lat: int,
    steps: int,
    drive: float,
    size: int,
    powers: np.ndarray,
    inputs: np.ndarray,
    lay: int,
) -> int:
    """``steps`` lattice steps of fish ``i``'s chain (``Phi^k`` at once, k <= LATTICE,
    layout ``lay``'s tables); the new lattice point."""
    while steps > 0:
        k = min(steps, LATTICE)
        _matvec(powers, lay, k, x, i, size, size, tmp)
        for r in range(size):
            x[i, r] = tmp[r] + drive * inputs[lay, lat, k, r]
        lat = (lat + k) % LATTICE
        steps -= k
    return lat


@_inner
def measure_beat(
    beat: np.ndarray, i: int, lateral: float, dt: float, past: float, dtheta: float
) -> None:
    """Track fish ``i``'s drawn tail beat (row ``i`` of ``beat``): its lateral excursion
    over each drive cycle.

    ``lateral`` is the tail joint's offset from the snout along the path's side vector
    at the head; ``past`` the drive phase beyond the cycle's end if the cycle ended in
    this frame (else negative), ``dtheta`` the frame's phase advance. At a cycle's end the
    cycle's peak-to-peak excursion and its duration (the end time interpolated inside
    the frame) become the achieved amplitude and frequency.
    """
    beat[i, 0] = min(beat[i, 0], lateral)
    beat[i, 1] = max(beat[i, 1], lateral)
    if past < 0.0 or dtheta <= 0.0:
        beat[i, 2] += dt
        return
    after = dt * min(past / dtheta, 1.0)  # time from the cycle's end to now
    period = beat[i, 2] + dt - after
    if beat[i, 1] >= beat[i, 0] and period > 0.0 and not math.isnan(beat[i, 2]):
        beat[i, 3] = beat[i, 1] - beat[i, 0]
        beat[i, 4] = 1.0 / period
    beat[i, 0] = lateral
    beat[i, 1] = lateral
    beat[i, 2] = after


@njit(cache=True, nogil=True)
def update_frame(
    pos: np.ndarray,
    vel: np.ndarray,
    fwd: np.ndarray,
    ups: np.ndarray,
    world_up: bool,
    dt: float,
    layout: np.ndarray,
    segs: np.ndarray,
    length: np.ndarray,
    bones: np.ndarray,
    params: np.ndarray,
    mode: np.ndarray,
    windows: np.ndarray,
    powers: np.ndarray,
    inputs: np.ndarray,
    speed: np.ndarray,
    blend: np.ndarray,
    turn: np.ndarray,
    x: np.ndarray,
    lattice: np.ndarray,
    frac: np.ndarray,
    z: np.ndarray,
    ring: np.ndarray,
    newest: np.ndarray,
    count: np.ndarray,
    capacity: np.ndarray,
    spacing: np.ndarray,
    pect: np.ndarray,
    dors: np.ndarray,
    joints: np.ndarray,
    seg_fwd: np.ndarray,
    seg_side: np.ndarray,
    seg_up: np.ndarray,
    fins: np.ndarray,
    freq: np.ndarray,
    amplitude: np.ndarray,
    centre: np.ndarray,
    offsets: np.ndarray,
    raw_count: np.ndarray,
    beat: np.ndarray,
    display: np.ndarray,
) -> None:
    """Advance every fish by ``dt``; state arrays in place, pose into the output arrays.

    ``fins`` columns: pectoral left, pectoral right, dorsal raise, dorsal, caudal.
    ``beat`` columns (the tail beat as drawn, see :func:`measure_beat`): lowest and
    highest lateral tail excursion of the running beat, its time so far, then the last
    complete beat's peak-to-peak excursion (m) and frequency (Hz). ``display`` (0..1 per
    fish) blends in the display posture of :func:`~btstudio.anim.fins.spread_fins`.
    """
    n = pos.shape[0]
    s_max = bones.shape[1]
    cap_max = ring.shape[1]
    raw = np.empty((cap_max + 1, 3))
    smooth = np.empty((2 * cap_max + 1, 3))
    tangent = np.empty((2 * cap_max + 1, 3))
    side = np.empty((2 * cap_max + 1, 3))
    rel = np.empty((max(2 * cap_max + 3, windows[:, :, 1].max() + 2), 3))
    tmp = np.empty(2 * s_max)
    small = np.empty(3)
    d = np.empty((s_max, 3))
    perp = np.empty((s_max, 3))
    cs = np.empty((s_max, 2))
    beta = 1.0 - math.exp(-dt / BLEND_TIME)
    rad = math.pi / 180.0
    last_sm, alpha = math.nan, 1.0
    # int(np.int64(1)), not 1: a literal argument makes numba compile _matvec twice
    # (once for Literal[int](1), once for int64)
    one = int(np.int64(1))
    for i in range(n):
        s = segs[i]
        lay = layout[i]
        body = length[i]
        # gait: smoothed speed -> tail-beat frequency and amplitude
        sm = params[i, P_SPEED_SMOOTHING]
        if sm != last_sm:  # one exp per run of fish with the same setting
            last_sm = sm
            alpha = 1.0 if sm <= 0 else 1.0 - math.exp(-dt / sm)
        v0, v1, v2 = vel[i, 0], vel[i, 1], vel[i, 2]
        speed_now = math.sqrt(v0 * v0 + v1 * v1 + v2 * v2)
        speed[i] += alpha * (speed_now - speed[i])
        u = speed[i] / body
        uc = max(u, 0.0)
        amax, uh = params[i, P_TAIL_AMPLITUDE], params[i, P_HALF_SPEED]
        f = min(params[i, P_STROUHAL] * (uc + uh) / amax, params[i, P_MAX_FREQUENCY])
        half_tail = 0.5 * (amax * uc / (uc + uh)) * body
        freq[i] = f
        amplitude[i] = 2.0 * half_tail
        # spring spine on the phase lattice
        dtheta = 2.0 * math.pi * f * dt
        drive = half_tail * params[i, P_DRIVE_SCALE]
        total = frac[i] + dtheta / _STEP_PHASE
        steps = int(math.floor(total))
        frac[i] = total - steps
        size = 2 * s
        lat_before = lattice[i]
        lat = _advance_spring(x, i, tmp, lat_before, steps, drive, size, powers, inputs, lay)
        lattice[i] = lat
        fr = frac[i]
        _matvec(powers, lay, one, x, i, s, size, tmp)
        for r in range(s):
            # one step's input from this lattice point = level * gamma
            ahead = tmp[r] + drive * inputs[lay, lat, 1, r]
            z[i, r] = x[i, r] + fr * (ahead - x[i, r])
        theta = (lat + fr) * _STEP_PHASE
        # blend, dropping in tight turns (last frame's turn)
        span = params[i, P_TURN_END] - params[i, P_TURN_START]
        drop = min(max((turn[i] * (180.0 / math.pi) - params[i, P_TURN_START]) / span, 0.0), 1.0)
        factor = 1.0 - drop * (1.0 - params[i, P_TURN_MIN] / 100.0)
        blend[i] += beta * (params[i, P_BLEND] / 100.0 * factor - blend[i])
        b = blend[i] * params[i, P_WAVE_GAIN]
        m = mode[i]
        lag = params[i, P_STAGE_LAG]
        if m == 0:
            for j in range(s):
                offsets[i, j] = z[i, j] * b
        elif m == 1:
            gain = (params[i, P_TAIL_GAIN] - 1.0) / max(s - 1, 1)
            top = 1.0 + gain * (s - 1)
            for j in range(s):
                prof = (1.0 + gain * j) / top
                offsets[i, j] = (half_tail * prof) * math.sin(theta - lag * j) * b
        else:
            for j in range(s):
                offsets[i, j] = 0.0
        # the path: new support points, head first, optionally smoothed
        cap = capacity[i]
        nw, cnt = pk.push(ring, i, newest[i], count[i], cap, spacing[i], pos)
        newest[i] = nw
        nraw = pk.logical_path(ring, i, nw, cnt, cap, pos, raw)
        raw_count[i] = nraw
        smoothing = params[i, P_SMOOTHING] > 0.5
        if smoothing:
            npath = pk.subdivide_path(raw, nraw, smooth)
            path = smooth
        else:
            npath = nraw
            path = raw
        pk.frames(path, npath, fwd, ups, i, world_up, tangent, side, small)
        tail = pk.bend(path, side, npath, s, i, offsets, bones, fwd, windows, lay, centre, rel)
        for j in range(s + 1, s_max + 1):
            for c in range(3):
                centre[i, j, c] = centre[i, s, c]
        # turn over the body: head tangent against the tail section's tangent
        fx, fy, fz = fwd[i, 0], fwd[i, 1], fwd[i, 2]
        hx, hy, hz = tangent[0, 0], tangent[0, 1], tangent[0, 2]
        hn = math.sqrt(hx * hx + hy * hy + hz * hz)
        if hn <= _EPS:
            hx, hy, hz = fx, fy, fz
        else:
            hn = 1.0 / hn
            hx, hy, hz = hx * hn, hy * hn, hz * hn
        qx, qy, qz = tangent[tail, 0], tangent[tail, 1], tangent[tail, 2]
        qn = math.sqrt(qx * qx + qy * qy + qz * qz)
        if qn <= _EPS:
            qx, qy, qz = fx, fy, fz
        else:
            qn = 1.0 / qn
            qx, qy, qz = qx * qn, qy * qn, qz * qn
        turn[i] = math.acos(min(max(hx * qx + hy * qy + hz * qz, -1.0), 1.0))
        tail_raw = tail // 2 if smoothing else tail
        count[i] = min(max(tail_raw + 2 + TRIM_MARGIN - 1, 1), cnt)
        # stiffness, frames
        pk.stiffen(centre, i, bones, s, params[i, P_STIFFNESS], joints, d, perp, cs)
        for j in range(s + 1, s_max + 1):
            for c in range(3):
                joints[i, j, c] = joints[i, s, c]
        pk.segment_frames(joints, i, s, ups, seg_fwd, seg_side, seg_up, small)
        lateral = 0.0
        for c in range(3):
            lateral += (joints[i, s, c] - joints[i, 0, c]) * side[0, c]
        past = (lat + frac[i]) if lat_before + steps >= LATTICE else -1.0
        measure_beat(beat, i, lateral, dt, past * _STEP_PHASE, dtheta)
        for j in range(s, s_max):
            for c in range(3):
                seg_fwd[i, j, c] = seg_fwd[i, s - 1, c]
                seg_side[i, j, c] = seg_side[i, s - 1, c]
                seg_up[i, j, c] = seg_up[i, s - 1, c]
        # fins
        tail_phase = theta - (s if m == 0 else s - 1) * lag
        sf = min(max(u / params[i, P_CRUISE], 0.0), 1.0)
        pect[i] = (pect[i] + _TWO_PI * _lerp(params, i, P_PECT_RATE, sf) * dt) % _TWO_PI
        dors[i] = (dors[i] + _TWO_PI * _lerp(params, i, P_DORSAL_RATE, sf) * dt) % _TWO_PI
        mean = _lerp(params, i, P_PECT_ANGLE, sf) * rad
        amp = _lerp(params, i, P_PECT_AMPLITUDE, sf) * rad
        fins[i, 0] = max(mean + amp * math.sin(pect[i]), 0.0)
        fins[i, 1] = max(mean + amp * math.sin(pect[i] + params[i, P_PECT_PHASE] * rad), 0.0)
        fins[i, 2] = _lerp(params, i, P_DORSAL_ANGLE, sf) * rad
        fins[i, 3] = _lerp(params, i, P_DORSAL_AMPLITUDE, sf) * rad * math.sin(dors[i])
        caudal = _lerp(params, i, P_CAUDAL_AMPLITUDE, sf) * rad
        fins[i, 4] = caudal * math.sin(tail_phase - params[i, P_CAUDAL_LAG] * rad)
        shown = display[i]
        if shown > 0.0:  # spread_fins: pectorals wide and stilled, dorsal erected
            shown = min(shown, 1.0)
            keep = 1.0 - DISPLAY_DAMPING * shown
            rest = 1.0 - shown
            fins[i, 0] = DISPLAY_PECTORAL + (fins[i, 0] * keep - DISPLAY_PECTORAL) * rest
            fins[i, 1] = DISPLAY_PECTORAL + (fins[i, 1] * keep - DISPLAY_PECTORAL) * rest
            fins[i, 2] = DISPLAY_DORSAL + (fins[i, 2] - DISPLAY_DORSAL) * rest
            fins[i, 3] = fins[i, 3] * keep
