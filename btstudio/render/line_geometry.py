"""Line-segment geometry for the overlays: the LineSet batch and vectorised primitives.

Circles/arcs, arrows and crosses for many rows at once, and fast row-wise frames, so the
overlay builders (:mod:`btstudio.render.overlays`) never loop over fish in Python.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Array = np.ndarray
_UP = np.array([0.0, 1.0, 0.0])


@dataclass(frozen=True)
class LineSet:
    """Line segments with one RGBA colour each."""

    segments: Array  # (N, 2, 3)
    colours: Array  # (N, 4)

    @classmethod
    def empty(cls) -> LineSet:
        return cls(np.zeros((0, 2, 3), np.float32), np.zeros((0, 4), np.float32))

    @classmethod
    def of(cls, segments: Array, colour: tuple[float, ...] | Array) -> LineSet:
        seg = np.asarray(segments, float).reshape(-1, 2, 3)
        col = np.asarray(colour, float)
        if col.ndim == 1:
            col = np.tile(col, (len(seg), 1))
        if col.shape[1] == 3:
            col = np.hstack([col, np.ones((len(col), 1))])
        return cls(seg.astype(np.float32), col.astype(np.float32))

    def __len__(self) -> int:
        return len(self.segments)


def concat(sets: list[LineSet]) -> LineSet:
    sets = [s for s in sets if len(s)]
    if not sets:
        return LineSet.empty()
    return LineSet(
        np.concatenate([s.segments for s in sets]), np.concatenate([s.colours for s in sets])
    )


def cross(a: Array, b: Array) -> Array:
    """Row-wise cross product of (N, 3) arrays (np.cross is slow for many small calls)."""
    a = np.asarray(a, float)
    b = np.broadcast_to(np.asarray(b, float), a.shape)
    out = np.empty(a.shape)
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out


def frames_of(forward: Array) -> tuple[Array, Array, Array]:
    """Unit forward, side and up per row (side horizontal unless heading is vertical).

    Written out for few rows (the live view calls it every frame): side = forward × y is
    (-f_z, 0, f_x), without the general cross product and norms.
    """
    f = np.asarray(forward, float)
    fwd = f / np.maximum(np.sqrt((f * f).sum(axis=1)), 1e-12)[:, None]
    side = np.zeros_like(fwd)
    side[:, 0] = -fwd[:, 2]
    side[:, 2] = fwd[:, 0]
    norm = np.sqrt(side[:, 0] * side[:, 0] + side[:, 2] * side[:, 2])
    bad = norm < 1e-6
    if bad.any():
        side[bad] = (1.0, 0.0, 0.0)
        norm[bad] = 1.0
    side /= norm[:, None]
    return fwd, side, cross(side, fwd)


def circles(
    centres: Array,
    a: Array,
    b: Array,
    radius: Array,
    segments: int = 24,
    start: float = 0.0,
    stop: float = 2 * np.pi,
) -> Array:
    """Polyline circles/arcs as segments (N·segments, 2, 3): centre + r(cos·a + sin·b)."""
    ang = np.linspace(start, stop, segments + 1)
    r = np.asarray(radius, float).reshape(-1, 1, 1)
    pts = centres[:, None] + r * (
        np.cos(ang)[None, :, None] * a[:, None] + np.sin(ang)[None, :, None] * b[:, None]
    )
    return np.stack([pts[:, :-1], pts[:, 1:]], axis=2).reshape(-1, 2, 3)


def arrows(starts: Array, vectors: Array, head: float = 0.25) -> Array:
    """Arrows as 3 segments each (shaft + two head strokes): (N·3, 2, 3)."""
    ends = starts + vectors
    length = np.linalg.norm(vectors, axis=1, keepdims=True)
    keep = length[:, 0] > 1e-9
    starts, ends, vectors, length = starts[keep], ends[keep], vectors[keep], length[keep]
    if not len(starts):
        return np.zeros((0, 2, 3))
    d, side, up = frames_of(vectors)
    h = head * length
    back = ends - d * h
    wing = side * h * 0.45 + up * h * 0.2
    return np.stack(
        [
            np.stack([starts, ends], 1),
            np.stack([ends, back + wing], 1),
            np.stack([ends, back - wing], 1),
        ],
        axis=1,
    ).reshape(-1, 2, 3)


def crosses(points: Array, size: float | Array) -> Array:
    """Three-axis crosses at points: (N·3, 2, 3)."""
    s = np.asarray(size, float).reshape(-1, 1)
    out = []
    for axis in np.eye(3):
        out.append(np.stack([points - s * axis, points + s * axis], 1))
    return np.stack(out, 1).reshape(-1, 2, 3)
