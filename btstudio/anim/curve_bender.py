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

_EPS = 1e-12


def _normalize(v: np.ndarray, fallback: np.ndarray) -> np.ndarray:
    n = np.sqrt(np.einsum("...i,...i->...", v, v))[..., None]
    return np.where(n > _EPS, v / np.maximum(n, _EPS), fallback)


def vertex_frames(
    path: np.ndarray, count: np.ndarray, forward: np.ndarray, up: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Unit tangents (pointing headward) and side vectors (tangent x up) per vertex.

    Tangents are central differences; the head uses its first section, a degenerate
    one the fish's forward. Vertices past ``count`` get the last valid tangent's data
    (they are never used as intersection targets, only clipped into).
    """
    t = np.empty_like(path)
    t[:, 1:-1] = path[:, :-2] - path[:, 2:]
    t[:, 0] = path[:, 0] - path[:, 1]
    t[:, -1] = path[:, -2] - path[:, -1]
    rows = np.arange(path.shape[0])
    last = count - 1
    t[rows, last] = path[rows, last - 1] - path[rows, last]
    fwd = np.broadcast_to(forward[:, None, :], path.shape)
    tangent = _normalize(t, fwd)
    upb = np.broadcast_to(up[:, None, :], path.shape)
    side = np.cross(tangent, upb)
    alt = np.cross(tangent, np.broadcast_to(np.array([1.0, 0.0, 0.0]), path.shape))
    side = _normalize(side, _normalize(alt, np.broadcast_to(np.array([0.0, 0.0, 1.0]), path.shape)))
    return tangent, side


def bend(
    path: np.ndarray,
    count: np.ndarray,
    sides: np.ndarray,
    offsets: np.ndarray,
    bones: np.ndarray,
    forward: np.ndarray,
    window: int,
) -> tuple[np.ndarray, np.ndarray]:
    """Joints (fish, S+1, 3) and the path section of each joint (fish, S+1).

    ``offsets`` (fish, S) is the lateral offset of joints 1..S, ``bones`` (fish, S) the
    bone lengths in metres; ``window`` the number of path sections searched per bone.
    """
    fish, m, _ = path.shape
    s = bones.shape[1]
    rows = np.arange(fish)
    joints = np.empty((fish, s + 1, 3))
    sections = np.zeros((fish, s + 1), dtype=np.int64)
    joints[:, 0] = path[:, 0]
    last_vertex = count - 1
    steps = np.arange(window + 1)
    direction = -forward
    k = np.zeros(fish, dtype=np.int64)
    for j in range(s):
        centre = joints[:, j]
        length = bones[:, j]
        idx = np.minimum(k[:, None] + steps[None, :], last_vertex[:, None])
        pts = path[rows[:, None], idx] + offsets[:, j, None, None] * sides[rows[:, None], idx]
        rel = pts - centre[:, None, :]
        d2 = np.einsum("fwi,fwi->fw", rel, rel)
        outside = d2[:, 1:] >= (length * length)[:, None]
        real = (k[:, None] + steps[None, 1:]) <= last_vertex[:, None]
        outside &= real
        found = outside.any(axis=1)
        exhausted = ~found & ~real[:, -1]
        e = np.where(found, np.argmax(outside, axis=1), window - 1)
        a_pt = rel[rows, e]
        seg = rel[rows, e + 1] - a_pt
        qa = np.einsum("fi,fi->f", seg, seg)
        qb = np.einsum("fi,fi->f", a_pt, seg)
        qc = np.einsum("fi,fi->f", a_pt, a_pt) - length * length
        disc = qb * qb - qa * qc
        safe_a = np.maximum(qa, _EPS)
        t = np.where(disc >= 0.0, (-qb + np.sqrt(np.maximum(disc, 0.0))) / safe_a, -qb / safe_a)
        t = np.clip(np.where(qa > _EPS, t, 1.0), 0.0, 1.0)
        target = a_pt + t[:, None] * seg
        new_dir = _normalize(target, direction)
        direction = np.where(exhausted[:, None], direction, new_dir)
        joints[:, j + 1] = centre + length[:, None] * direction
        k = np.where(exhausted, k, np.minimum(k + e, np.maximum(last_vertex - 1, 0)))
        sections[:, j + 1] = k
    return joints, sections


def stiffen(joints: np.ndarray, bones: np.ndarray, stiffness: float) -> np.ndarray:
    """Flatten every joint angle by the factor ``1 - stiffness`` (thesis §7 outlook).

    Bone ``j``'s angle to its parent bone is scaled about the same axis and each joint
    is rebuilt one bone length from its parent, so lengths stay exact and the head bone
    keeps following the path.
    """
    if stiffness <= 0.0:
        return joints
    bone_vec = joints[:, 1:] - joints[:, :-1]
    dirs = bone_vec / bones[..., None]
    out = joints.copy()
    parent_new = dirs[:, 0]
    keep = 1.0 - stiffness
    for j in range(1, bones.shape[1]):
        a, b = dirs[:, j - 1], dirs[:, j]
        cos = np.clip(np.einsum("fi,fi->f", a, b), -1.0, 1.0)
        perp = b - cos[:, None] * a
        sin = np.sqrt(np.einsum("fi,fi->f", perp, perp))
        angle = np.arctan2(sin, cos) * keep
        e = perp - np.einsum("fi,fi->f", perp, parent_new)[:, None] * parent_new
        e = _normalize(e, np.zeros_like(e))
        new = np.cos(angle)[:, None] * parent_new + np.sin(angle)[:, None] * e
        new = _normalize(new, parent_new)
        out[:, j + 1] = out[:, j] + bones[:, j, None] * new
        parent_new = new
    return out
