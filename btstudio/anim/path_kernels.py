"""Compiled per-fish path geometry: support points, smoothing, side vectors, bender.

The scalar (one fish at a time) forms of :mod:`.path_buffer`, :mod:`.path_smoothing`,
:mod:`.curve_bender` and :mod:`.segment_frames`, called from
:func:`.kernels.update_frame`. Paths are (vertices, 3) arrays, head first. Per-fish
data comes as the population's arrays and the fish's row ``i`` rather than as row
views: a view made per fish and handed to a call costs two atomic reference-count
updates, which were about a tenth of the frame.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

_EPS = 1e-12


@njit(cache=True, nogil=True)
def push(
    ring: np.ndarray, i: int, newest: int, count: int, cap: int, spacing: float, head: np.ndarray
) -> tuple[int, int]:
    """Store fish ``i``'s support points every ``spacing`` from its newest point to
    ``head[i]``."""
    lx, ly, lz = ring[i, newest, 0], ring[i, newest, 1], ring[i, newest, 2]
    dx, dy, dz = head[i, 0] - lx, head[i, 1] - ly, head[i, 2] - lz
    dist = math.sqrt(dx * dx + dy * dy + dz * dz)
    wanted = int(math.floor(dist / spacing))
    inserts = min(wanted, cap)
    if inserts == 0:
        return newest, count
    first = wanted - inserts
    slot = newest
    for m in range(1, inserts + 1):
        t = ((m + first) * spacing) / dist
        slot += 1  # (newest + m) % cap
        if slot == cap:
            slot = 0
        ring[i, slot, 0] = lx + t * dx
        ring[i, slot, 1] = ly + t * dy
        ring[i, slot, 2] = lz + t * dz
    return slot, min(count + inserts, cap)


@njit(cache=True, nogil=True)
def logical_path(
    ring: np.ndarray,
    i: int,
    newest: int,
    count: int,
    cap: int,
    head: np.ndarray,
    out: np.ndarray,
) -> int:
    """Fish ``i``'s head first, then its stored points newest first, into ``out``; the
    vertex count."""
    out[0, 0], out[0, 1], out[0, 2] = head[i, 0], head[i, 1], head[i, 2]
    for k in range(count):
        slot = newest - k  # (newest - k) % cap without the integer division it costs
        if slot < 0:
            slot += cap
        out[k + 1, 0] = ring[i, slot, 0]
        out[k + 1, 1] = ring[i, slot, 1]
        out[k + 1, 2] = ring[i, slot, 2]
    return count + 1


@njit(cache=True, nogil=True)
def subdivide_path(raw: np.ndarray, n: int, out: np.ndarray) -> int:
    """One cubic B-spline subdivision step of ``raw[:n]`` into ``out``; the new count."""
    for c in range(3):
        out[0, c] = raw[0, c]
        for k in range(n - 1):
            out[2 * k + 1, c] = (raw[k, c] + raw[k + 1, c]) * 0.5
        for k in range(1, n - 1):
            out[2 * k, c] = (raw[k - 1, c] + raw[k + 1, c]) * 0.125 + 0.75 * raw[k, c]
        out[2 * (n - 1), c] = raw[n - 1, c]
    return 2 * n - 1


@njit(cache=True, nogil=True)
def _cross_into(
    ax: float, ay: float, az: float, bx: float, by: float, bz: float, out: np.ndarray
) -> None:
    out[0] = ay * bz - az * by
    out[1] = az * bx - ax * bz
    out[2] = ax * by - ay * bx


@njit(cache=True, nogil=True)
def frames(
    path: np.ndarray,
    n: int,
    fwd: np.ndarray,
    up: np.ndarray,
    i: int,
    world_up: bool,
    tangent: np.ndarray,
    side: np.ndarray,
    tmp: np.ndarray,
) -> None:
    """Raw tangents (headward, unnormalised) and unit side vectors of the path vertices
    (fish ``i``'s forward and up)."""
    ux, uy, uz = up[i, 0], up[i, 1], up[i, 2]
    for k in range(n):
        a = k - 1 if k > 0 else 0
        b = k + 1 if k < n - 1 else n - 1
        if k == n - 1:
            a = n - 2
        tx = path[a, 0] - path[b, 0]
        ty = path[a, 1] - path[b, 1]
        tz = path[a, 2] - path[b, 2]
        tangent[k, 0], tangent[k, 1], tangent[k, 2] = tx, ty, tz
        if world_up:
            sx, sy, sz = -tz, 0.0, tx
            n2 = tx * tx + tz * tz
        else:
            _cross_into(tx, ty, tz, ux, uy, uz, tmp)
            sx, sy, sz = tmp[0], tmp[1], tmp[2]
            n2 = sx * sx + sy * sy + sz * sz
        t2 = tx * tx + ty * ty + tz * tz
        if n2 > 1e-18 * max(t2, 1e-300):
            inv = 1.0 / math.sqrt(max(n2, 1e-300))  # one division, not three
            side[k, 0], side[k, 1], side[k, 2] = sx * inv, sy * inv, sz * inv
            continue
        if t2 > 0.0:
            bx, by, bz = tx, ty, tz
        else:
            bx, by, bz = fwd[i, 0], fwd[i, 1], fwd[i, 2]
        _cross_into(bx, by, bz, ux, uy, uz, tmp)
        if tmp[0] ** 2 + tmp[1] ** 2 + tmp[2] ** 2 <= 1e-18 * (bx * bx + by * by + bz * bz):
            _cross_into(bx, by, bz, 1.0, 0.0, 0.0, tmp)
        norm = math.sqrt(tmp[0] * tmp[0] + tmp[1] * tmp[1] + tmp[2] * tmp[2])
        if norm <= _EPS:
            side[k, 0], side[k, 1], side[k, 2] = 0.0, 0.0, 1.0
        else:
            side[k, 0], side[k, 1], side[k, 2] = tmp[0] / norm, tmp[1] / norm, tmp[2] / norm


@njit(cache=True, nogil=True)
def bend(
    path: np.ndarray,
    side: np.ndarray,
    n: int,
    segs: int,
    i: int,
    offsets: np.ndarray,
    bones: np.ndarray,
    fwd: np.ndarray,
    windows: np.ndarray,
    lay: int,
    joints: np.ndarray,
    rel: np.ndarray,
) -> int:
    """Offset sphere-polyline intersection per joint (see :mod:`.curve_bender`).

    Fills fish ``i``'s ``joints[i, 0..segs]`` (its bones, offsets and forward are row
    ``i``, its bender windows ``windows[lay]``) and returns the path section of the
    tail joint.
    """
    joints[i, 0, 0], joints[i, 0, 1], joints[i, 0, 2] = path[0, 0], path[0, 1], path[0, 2]
    last = n - 1
    last_section = max(last - 1, 0)
    dx, dy, dz = -fwd[i, 0], -fwd[i, 1], -fwd[i, 2]
    k = 0
    for j in range(segs):
        skip = windows[lay, j, 0]
        window = windows[lay, j, 1]
        cx, cy, cz = joints[i, j, 0], joints[i, j, 1], joints[i, j, 2]
        z = offsets[i, j]
        start = k + skip
        length = bones[i, j]
        length2 = length * length
        e = -1
        for w in range(window + 1):
            v = min(start + w, last)
            rx = (path[v, 0] + z * side[v, 0]) - cx
            ry = (path[v, 1] + z * side[v, 1]) - cy
            rz = (path[v, 2] + z * side[v, 2]) - cz
            rel[w, 0], rel[w, 1], rel[w, 2] = rx, ry, rz
            if w > 0 and rx * rx + ry * ry + rz * rz >= length2:
                e = w - 1  # rel[e] and rel[e + 1] are both filled
                break
        exhausted = False
        if e < 0:
            exhausted = start + window > last
            e = window - 1
        ax, ay, az = rel[e, 0], rel[e, 1], rel[e, 2]
        gx, gy, gz = rel[e + 1, 0] - ax, rel[e + 1, 1] - ay, rel[e + 1, 2] - az
        qa = gx * gx + gy * gy + gz * gz
        qb = ax * gx + ay * gy + az * gz
        qc = (ax * ax + ay * ay + az * az) - length2
        disc = max(qb * qb - qa * qc, 0.0)
        t = (math.sqrt(disc) - qb) / max(qa, _EPS)
        t = min(max(t, 0.0), 1.0)
        tx, ty, tz = ax + t * gx, ay + t * gy, az + t * gz
        norm = math.sqrt(tx * tx + ty * ty + tz * tz)
        if norm > _EPS and not exhausted:
            inv = 1.0 / norm
            dx, dy, dz = tx * inv, ty * inv, tz * inv
        joints[i, j + 1, 0] = cx + length * dx
        joints[i, j + 1, 1] = cy + length * dy
        joints[i, j + 1, 2] = cz + length * dz
        if not exhausted:
            k = min(start + e, last_section)
    return k


@njit(cache=True, nogil=True)
def stiffen(
    centre: np.ndarray,
    i: int,
    bones: np.ndarray,
    segs: int,
    stiffness: float,
    out: np.ndarray,
    d: np.ndarray,
    perp: np.ndarray,
    cs: np.ndarray,
) -> None:
    """Flatten every joint angle of fish ``i`` by ``1 - stiffness``, rebuilding from the
    head: ``centre[i]`` (the bent joints) into ``out[i]``."""
    for c in range(3):
        out[i, 0, c] = centre[i, 0, c]
    if stiffness <= 0.0:
        for j in range(1, segs + 1):
            for c in range(3):
                out[i, j, c] = centre[i, j, c]
        return
    for j in range(segs):
        inv = 1.0 / bones[i, j]
        for c in range(3):
            d[j, c] = (centre[i, j + 1, c] - centre[i, j, c]) * inv
    keep = 1.0 - stiffness
    for j in range(segs - 1):
        cos = d[j, 0] * d[j + 1, 0] + d[j, 1] * d[j + 1, 1] + d[j, 2] * d[j + 1, 2]
        cos = min(max(cos, -1.0), 1.0)
        for c in range(3):
            perp[j, c] = d[j + 1, c] - cos * d[j, c]
        sin = math.sqrt(perp[j, 0] ** 2 + perp[j, 1] ** 2 + perp[j, 2] ** 2)
        angle = math.atan2(sin, cos) * keep
        cs[j, 0] = math.cos(angle)
        cs[j, 1] = math.sin(angle)
    hx, hy, hz = centre[i, 0, 0], centre[i, 0, 1], centre[i, 0, 2]
    px, py, pz = d[0, 0], d[0, 1], d[0, 2]
    ax = bones[i, 0] * px
    ay = bones[i, 0] * py
    az = bones[i, 0] * pz
    out[i, 1, 0], out[i, 1, 1], out[i, 1, 2] = ax + hx, ay + hy, az + hz
    for j in range(1, segs):
        qx, qy, qz = perp[j - 1, 0], perp[j - 1, 1], perp[j - 1, 2]
        dot = qx * px + qy * py + qz * pz
        ex, ey, ez = qx - dot * px, qy - dot * py, qz - dot * pz
        en = 1.0 / max(math.sqrt(ex * ex + ey * ey + ez * ez), _EPS)
        ex, ey, ez = ex * en, ey * en, ez * en
        c_new, s_new = cs[j - 1, 0], cs[j - 1, 1]
        px, py, pz = c_new * px + s_new * ex, c_new * py + s_new * ey, c_new * pz + s_new * ez
        pn = 1.0 / math.sqrt(px * px + py * py + pz * pz)
        px, py, pz = px * pn, py * pn, pz * pn
        b = bones[i, j]
        ax += px * b
        ay += py * b
        az += pz * b
        out[i, j + 1, 0] = ax + hx
        out[i, j + 1, 1] = ay + hy
        out[i, j + 1, 2] = az + hz


@njit(cache=True, nogil=True)
def segment_frames(
    joints: np.ndarray,
    i: int,
    segs: int,
    up: np.ndarray,
    fwd_out: np.ndarray,
    side_out: np.ndarray,
    up_out: np.ndarray,
    tmp: np.ndarray,
) -> None:
    """Fish ``i``'s per-segment (forward, side, up) into row ``i`` of the outputs:
    forward tail joint -> head joint, side = fwd x up."""
    ux, uy, uz = up[i, 0], up[i, 1], up[i, 2]
    for j in range(segs):
        fx = joints[i, j, 0] - joints[i, j + 1, 0]
        fy = joints[i, j, 1] - joints[i, j + 1, 1]
        fz = joints[i, j, 2] - joints[i, j + 1, 2]
        fn = 1.0 / max(math.sqrt(fx * fx + fy * fy + fz * fz), 1e-300)
        fx, fy, fz = fx * fn, fy * fn, fz * fn
        _cross_into(fx, fy, fz, ux, uy, uz, tmp)
        sn = math.sqrt(tmp[0] * tmp[0] + tmp[1] * tmp[1] + tmp[2] * tmp[2])
        if sn <= 1e-9:  # a bone along up (vertical): take any horizontal side
            _cross_into(fx, fy, fz, 1.0, 0.0, 0.0, tmp)
            sn = max(math.sqrt(tmp[0] * tmp[0] + tmp[1] * tmp[1] + tmp[2] * tmp[2]), 1e-300)
        else:
            sn = max(sn, 1e-9)
        sn = 1.0 / sn
        sx, sy, sz = tmp[0] * sn, tmp[1] * sn, tmp[2] * sn
        fwd_out[i, j, 0], fwd_out[i, j, 1], fwd_out[i, j, 2] = fx, fy, fz
        side_out[i, j, 0], side_out[i, j, 1], side_out[i, j, 2] = sx, sy, sz
        up_out[i, j, 0] = sy * fz - sz * fy
        up_out[i, j, 1] = sz * fx - sx * fz
        up_out[i, j, 2] = sx * fy - sy * fx
