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

from btstudio.anim.vec import cross

_EPS = 1e-12


def _normalize(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    """Unit vectors along ``v``; where ``v`` is (nearly) zero, ``fallback`` instead."""
    n = np.sqrt(np.einsum("...i,...i->...", v, v))[..., None]
    out = v / np.maximum(n, _EPS)
    bad = n[..., 0] <= _EPS
    if bad.any():
        out[bad] = np.broadcast_to(fallback, v.shape)[bad]
    return out


def vertex_frames(
    path: np.ndarray, count: np.ndarray, forward: np.ndarray, up: np.ndarray,
    world_up: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Raw tangents (pointing headward, not normalised) and unit side vectors per vertex.

    Tangents are central differences, the ends one-sided; the side is
    ``normalize(tangent x up)`` (normalising the tangent first would not change it). A
    degenerate tangent uses the fish's forward, a vertical one any horizontal side.
    Vertices past ``count`` hold stale but finite data (they are only ever clipped
    into, never used as intersection targets). ``world_up`` says ``up`` is (0, 1, 0)
    for every fish.
    """
    t = np.empty_like(path)
    t[:, 1:-1] = path[:, :-2] - path[:, 2:]
    t[:, 0] = path[:, 0] - path[:, 1]
    t[:, -1] = path[:, -2] - path[:, -1]
    rows = np.arange(path.shape[0])
    last = count - 1
    t[rows, last] = path[rows, last - 1] - path[rows, last]
    if world_up:  # t x (0, 1, 0) = (-t_z, 0, t_x): the common case, a third of the work
        side = np.zeros_like(t)
        side[..., 0] = -t[..., 2]
        side[..., 2] = t[..., 0]
        n2 = t[..., 0] * t[..., 0] + t[..., 2] * t[..., 2]
    else:
        side = cross(t, up[:, None, :])
        n2 = np.einsum("fmi,fmi->fm", side, side)
    t2 = np.einsum("fmi,fmi->fm", t, t)
    bad = n2 <= 1e-18 * np.maximum(t2, 1e-300)
    side /= np.sqrt(np.maximum(n2, 1e-300))[..., None]
    if bad.any():
        fwd = np.broadcast_to(forward[:, None], t.shape)[bad]
        tb = np.where((t2[bad] > 0.0)[:, None], t[bad], fwd)
        alt = cross(tb, np.broadcast_to(up[:, None], t.shape)[bad])
        vertical = np.einsum("bi,bi->b", alt, alt) <= 1e-18 * np.einsum("bi,bi->b", tb, tb)
        alt[vertical] = cross(tb[vertical], np.array([1.0, 0.0, 0.0]))
        side[bad] = _normalize(alt, np.array([0.0, 0.0, 1.0]))
    return t, side


def unit_tangent(tangents: np.ndarray, index: np.ndarray, forward: np.ndarray) -> np.ndarray:
    """Unit tangent at vertex ``index`` (per fish) of raw ``tangents``."""
    return _normalize(tangents[np.arange(tangents.shape[0]), index], forward)


def bend(
    path: np.ndarray,
    count: np.ndarray,
    sides: np.ndarray,
    offsets: np.ndarray,
    bones: np.ndarray,
    forward: np.ndarray,
    windows: list[int],
) -> tuple[np.ndarray, np.ndarray]:
    """Joints (fish, S+1, 3) and the path section of each joint (fish, S+1).

    ``offsets`` (fish, S) is the lateral offset of joints 1..S, ``bones`` (fish, S) the
    bone lengths in metres; ``windows[j]`` the number of path sections searched for
    bone ``j`` (enough for the arc of that bone bent round a tight turn). Internally the
    path is laid out coordinate-major so every window is gathered with one ``take``.
    """
    fish, m, _ = path.shape
    s = bones.shape[1]
    rows = np.arange(fish)
    soa = np.empty((6, fish * m))
    soa[:3] = path.reshape(fish * m, 3).T
    soa[3:] = sides.reshape(fish * m, 3).T
    base = (rows * m)[:, None]
    joints = np.empty((fish, s + 1, 3))
    sections = np.zeros((fish, s + 1), dtype=np.int64)
    joints[:, 0] = path[:, 0]
    last_vertex = count - 1
    direction = -forward
    k = np.zeros(fish, dtype=np.int64)
    for j in range(s):
        window = windows[j]
        steps = np.arange(window + 1)
        centre = joints[:, j]
        length = bones[:, j]
        idx = np.minimum(k[:, None] + steps[None, :], last_vertex[:, None]) + base
        g = np.take(soa, idx, axis=1)  # (6, fish, window + 1)
        rel = g[:3] + offsets[None, :, j, None] * g[3:] - centre.T[:, :, None]
        d2 = np.einsum("cfw,cfw->fw", rel[:, :, 1:], rel[:, :, 1:])
        # clipped indices repeat the last real vertex, so the first "outside" is real
        outside = d2 >= (length * length)[:, None]
        found = outside.any(axis=1)
        exhausted = ~found & (k + window > last_vertex)
        e = np.where(found, np.argmax(outside, axis=1), window - 1)
        at = rows * (window + 1) + e
        flat_rel = rel.reshape(3, -1)
        a_pt = np.take(flat_rel, at, axis=1)  # (3, fish)
        seg = np.take(flat_rel, at + 1, axis=1) - a_pt
        qa = np.einsum("cf,cf->f", seg, seg)
        qb = np.einsum("cf,cf->f", a_pt, seg)
        qc = np.einsum("cf,cf->f", a_pt, a_pt) - length * length
        disc = qb * qb - qa * qc
        t = (np.sqrt(np.maximum(disc, 0.0)) - qb) / np.maximum(qa, _EPS)
        t = np.clip(np.where(qa > _EPS, t, 1.0), 0.0, 1.0)
        target = (a_pt + t * seg).T
        new_dir = _normalize(target, direction)
        if exhausted.any():
            new_dir[exhausted] = direction[exhausted]
        direction = new_dir
        joints[:, j + 1] = centre + length[:, None] * direction
        k = np.where(exhausted, k, np.minimum(k + e, np.maximum(last_vertex - 1, 0)))
        sections[:, j + 1] = k
    return joints, sections


def stiffen(joints: np.ndarray, bones: np.ndarray, stiffness: float) -> np.ndarray:
    """Flatten every joint angle by the factor ``1 - stiffness`` (thesis §7 outlook).

    Bone ``j``'s angle to its parent bone is scaled, keeping its bending direction, and
    the joints are rebuilt bone by bone from the head, so lengths stay exact and the
    head bone keeps following the path.
    """
    if stiffness <= 0.0:
        return joints
    dirs = (joints[:, 1:] - joints[:, :-1]) / bones[..., None]
    a, b = dirs[:, :-1], dirs[:, 1:]
    cos = np.clip(np.einsum("fsi,fsi->fs", a, b), -1.0, 1.0)
    perp = b - cos[..., None] * a
    sin = np.sqrt(np.einsum("fsi,fsi->fs", perp, perp))
    angle = np.arctan2(sin, cos) * (1.0 - stiffness)
    c_new, s_new = np.cos(angle), np.sin(angle)
    new = np.empty_like(dirs)
    new[:, 0] = dirs[:, 0]
    parent = dirs[:, 0]
    for j in range(1, bones.shape[1]):
        pj = perp[:, j - 1]
        e = pj - np.einsum("fi,fi->f", pj, parent)[:, None] * parent
        norm = np.sqrt(np.einsum("fi,fi->f", e, e))
        e /= np.maximum(norm, _EPS)[:, None]  # a straight joint has e = 0 and stays straight
        parent = c_new[:, j - 1, None] * parent + s_new[:, j - 1, None] * e
        parent /= np.sqrt(np.einsum("fi,fi->f", parent, parent))[:, None]
        new[:, j] = parent
    out = np.empty_like(joints)
    out[:, 0] = joints[:, 0]
    out[:, 1:] = joints[:, :1] + np.cumsum(new * bones[..., None], axis=1)
    return out
