"""The positional curve bender: joints placed on the travelled path by sphere intersection.

Thesis §4.4.2 (second, non-hierarchical variant) and §4.5. Starting at the snout, a
sphere of radius = bone length around the current joint is intersected with the path;
the intersection is the next joint. The path is walked from the section the current
joint lies on toward older sections while they stay inside the sphere (the thesis's
"walk on while sections still intersect"): the first section whose far end leaves the
sphere holds the joint, at the *larger* root of the segment-sphere equation, i.e. the
intersection farther along the path (the thesis's "farther / forward" rule). Combining
with the lateral wave, joint ``j`` is sought not on the path but on the path shifted
sideways by that joint's offset ``z_j``: each path vertex moves along its side vector
``tangent x up``, so the offset lines stay parallel to their path sections and, unlike
per-section rays, join up at bends without gaps.

Every joint is finally put at exactly one bone length from its parent along the found
direction, so bone lengths hold to rounding in every case, including the fallbacks:
no exit in the window (the path coils inside the sphere) uses the last window section;
a segment missing the sphere uses its closest point; a path that runs out (never, with
the seeded virtual past, unless the buffer is overrun) continues the previous bone
straight.
"""

from __future__ import annotations

import numpy as np

from btstudio.anim.vec import cross, einsum

_EPS = 1e-12


def _normalize(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Unit vectors along ``v``; where ``v`` is (nearly) zero, ``fallback`` instead."""
    n = np.sqrt(einsum("...i,...i->...", v, v))[..., None]
    out = v / np.maximum(n, _EPS)
    bad = n[..., 0] <= _EPS
    if bad.any():
        out[bad] = np.broadcast_to(fallback, v.shape)[bad]
    return out


def vertex_frames(
    geo: np.ndarray,
    count: np.ndarray,
    forward: np.ndarray,
    up: np.ndarray,
    world_up: bool = False,
) -> np.ndarray:
    """Fill the side vectors of a path and return its raw tangents.

    ``geo`` is (6, fish, m): rows 0-2 the path (coordinate-major), rows 3-5 receive the
    unit side vectors ``normalize(tangent x up)``. The returned tangents (3, fish, m)
    point headward and are not normalised (that would not change the sides). They are
    central differences, the ends one-sided; a degenerate tangent uses the fish's
    forward, a vertical one any horizontal side. Vertices past ``count`` hold stale but
    finite data (only ever clipped into, never intersection targets). ``world_up`` says
    ``up`` is (0, 1, 0) for every fish.
    """
    path = geo[:3]
    t = np.empty_like(path)
    np.subtract(path[:, :, :-2], path[:, :, 2:], out=t[:, :, 1:-1])
    t[:, :, 0] = path[:, :, 0] - path[:, :, 1]
    t[:, :, -1] = path[:, :, -2] - path[:, :, -1]
    rows = np.arange(path.shape[1])
    last = count - 1
    t[:, rows, last] = path[:, rows, last - 1] - path[:, rows, last]
    side = geo[3:]
    if world_up:  # t x (0, 1, 0) = (-t_z, 0, t_x): the common case, a third of the work
        np.negative(t[2], out=side[0])
        side[1] = 0.0
        side[2] = t[0]
        n2 = t[0] * t[0] + t[2] * t[2]
    else:
        side[:] = cross(t.transpose(1, 2, 0), up[:, None, :]).transpose(2, 0, 1)
        n2 = einsum("cfm,cfm->fm", side, side)
    t2 = einsum("cfm,cfm->fm", t, t)
    bad = n2 <= 1e-18 * np.maximum(t2, 1e-300)
    side /= np.sqrt(np.maximum(n2, 1e-300))
    if bad.any():
        fi, mi = np.nonzero(bad)
        tb = np.where((t2[bad] > 0.0)[:, None], t[:, fi, mi].T, forward[fi])
        alt = cross(tb, up[fi])
        vertical = einsum("bi,bi->b", alt, alt) <= 1e-18 * einsum("bi,bi->b", tb, tb)
        alt[vertical] = cross(tb[vertical], np.array([1.0, 0.0, 0.0]))
        side[:, fi, mi] = _normalize(alt, np.array([0.0, 0.0, 1.0])).T
    return t


def unit_tangent(tangents: np.ndarray, index: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """Unit tangent (fish, 3) at vertex ``index`` (per fish) of raw ``tangents`` (3, f, m)."""
    rows = np.arange(tangents.shape[1])
    return _normalize(tangents[:, rows, index].T, forward)


def bend(
    geo: np.ndarray,
    count: np.ndarray,
    offsets: np.ndarray,
    bones: np.ndarray,
    forward: np.ndarray,
    windows: list[tuple[int, int]],
) -> tuple[np.ndarray, np.ndarray]:
    """Joints (fish, S+1, 3) and the path section of each joint (fish, S+1).

    ``geo`` (6, fish, m) holds the path and its side vectors (see :func:`vertex_frames`),
    ``offsets`` (fish, S) the lateral offsets of joints 1..S, ``bones`` (fish, S) the
    bone lengths in metres; ``windows[j] = (skip, size)``: for bone ``j`` the search
    starts ``skip`` vertices past the current joint's section (vertices that close lie
    well inside the sphere: a chord is never longer than its arc) and covers ``size``
    sections (enough for the arc of the bone bent round a tight turn). Each window is
    gathered with one ``take`` from the coordinate-major layout.
    """
    _, fish, m = geo.shape
    s = bones.shape[1]
    rows = np.arange(fish)
    flat = geo.reshape(6, fish * m)
    base = (rows * m)[:, None]
    joints = np.empty((s + 1, 3, fish))
    sections = np.zeros((fish, s + 1), dtype=np.int64)
    joints[0] = geo[:3, :, 0]
    last_vertex = count - 1
    last_col = last_vertex[:, None]
    last_section = np.maximum(last_vertex - 1, 0)
    direction = -forward.T
    k = np.zeros(fish, dtype=np.int64)
    length2 = bones * bones
    for j in range(s):
        skip, window = windows[j]
        centre = joints[j]
        start = k + skip
        idx = np.minimum(start[:, None] + np.arange(window + 1)[None, :], last_col)
        idx += base
        g = np.take(flat, idx, axis=1)  # (6, fish, window + 1)
        rel = g[:3]
        rel += offsets[None, :, j, None] * g[3:]
        rel -= centre[:, :, None]
        d2 = einsum("cfw,cfw->fw", rel, rel)
        # clipped indices repeat the last real vertex, so the first "outside" is real
        outside = d2[:, 1:] >= length2[:, j, None]
        e = np.argmax(outside, axis=1)
        found = outside[rows, e]
        exhausted = None
        if not found.all():
            exhausted = ~found & (start + window > last_vertex)
            e = np.where(found, e, window - 1)
        at = rows * (window + 1) + e
        flat_rel = rel.reshape(3, -1)
        a_pt = np.take(flat_rel, at, axis=1)  # (3, fish)
        seg = np.take(flat_rel, at + 1, axis=1)
        seg -= a_pt
        qa = einsum("cf,cf->f", seg, seg)
        qb = einsum("cf,cf->f", a_pt, seg)
        qc = einsum("cf,cf->f", a_pt, a_pt) - length2[:, j]
        disc = np.maximum(qb * qb - qa * qc, 0.0)
        t = (np.sqrt(disc) - qb) / np.maximum(qa, _EPS)
        t = np.minimum(np.maximum(t, 0.0), 1.0)
        target = a_pt + t * seg
        norm = np.sqrt(einsum("cf,cf->f", target, target))
        good = norm > _EPS
        new_dir = target / np.where(good, norm, 1.0)
        if exhausted is not None:
            good &= ~exhausted
        if not good.all():
            new_dir[:, ~good] = direction[:, ~good]
        direction = new_dir
        joints[j + 1] = centre + bones[:, j] * direction
        k_new = np.minimum(start + e, last_section)
        k = k_new if exhausted is None else np.where(exhausted, k, k_new)
        sections[:, j + 1] = k
    return joints.transpose(2, 0, 1).copy(), sections


def stiffen(joints: np.ndarray, bones: np.ndarray, stiffness: float) -> np.ndarray:
    """Flatten every joint angle by the factor ``1 - stiffness`` (thesis §7 outlook).

    Bone ``j``'s angle to its parent bone is scaled, keeping its bending direction, and
    the joints are rebuilt bone by bone from the head, so lengths stay exact and the
    head bone keeps following the path. Works bone-major (bone, xyz, fish) inside so
    the per-bone loop runs on contiguous rows.
    """
    if stiffness <= 0.0:
        return joints
    jt = np.ascontiguousarray(joints.transpose(1, 2, 0))
    bt = np.ascontiguousarray(bones.T)[:, None, :]
    d = (jt[1:] - jt[:-1]) / bt
    a, b = d[:-1], d[1:]
    cos = np.clip(einsum("scf,scf->sf", a, b), -1.0, 1.0)
    perp = b - cos[:, None] * a
    sin = np.sqrt(einsum("scf,scf->sf", perp, perp))
    angle = np.arctan2(sin, cos) * (1.0 - stiffness)
    c_new, s_new = np.cos(angle), np.sin(angle)
    new = np.empty_like(d)
    new[0] = d[0]
    parent = d[0]
    for j in range(1, bones.shape[1]):
        pj = perp[j - 1]
        e = pj - einsum("cf,cf->f", pj, parent) * parent
        e /= np.maximum(np.sqrt(einsum("cf,cf->f", e, e)), _EPS)  # straight: e = 0
        parent = c_new[j - 1] * parent + s_new[j - 1] * e
        parent /= np.sqrt(einsum("cf,cf->f", parent, parent))
        new[j] = parent
    out = np.empty_like(jt)
    out[0] = jt[0]
    np.cumsum(new * bt, axis=0, out=out[1:])
    out[1:] += jt[0]
    return np.ascontiguousarray(out.transpose(2, 0, 1))
