"""Fish body meshes: a rest mesh per species shape, skinned every frame onto spine joints.

Every rest vertex is described in the fish's local frame *relative to a point on the
spine*: ``t`` (0 = snout joint, 1 = last joint) picks that point by interpolating the
joints, and the offset (forward, side, up) in body-length units is applied along the
interpolated joint frame. Skinning is therefore a few small matrix products over all fish
at once (``W (V, J) @ joints (J, F·3)``) plus broadcasting — no per-fish Python loop —
which keeps the body wave and the curve bending of :mod:`btstudio.anim` visible exactly.
Fins are flat, double-sided parts that rotate about a hinge by the fin angles:
``fin_angles[:, 0..3]`` = pectoral left, pectoral right, dorsal, caudal (radians).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from btstudio.render.fish_shape import FishShape
from btstudio.render.mesh import vertex_normals

Array = np.ndarray

BODY, CAUDAL, PECT_L, PECT_R, DORSAL, ANAL = range(6)
_FIN_ANGLE = {
    CAUDAL: (3, 1.0),
    PECT_L: (0, 1.0),
    PECT_R: (1, -1.0),
    DORSAL: (2, 1.0),
    ANAL: (2, -1.0),
}
_ROTATE_ABOUT_UP = {CAUDAL}  # others rotate about the forward axis (side/up plane)
RINGS = 16
AROUND = 16
#: rings × vertices around the body per level of detail (crowds use ``low``)
DETAIL = {"high": (RINGS, AROUND), "low": (9, 8)}


@dataclass
class RestMesh:
    """One species' mesh in spine-relative form (see module docstring)."""

    t: Array  # (V,) position along the spine, 0..1
    offset: Array  # (V, 3) forward/side/up offset, body lengths
    pivot: Array  # (V, 3) hinge of the vertex's fin (same units)
    normal: Array  # (V, 3) rest normal in forward/side/up components
    colour: Array  # (V, 3)
    group: Array  # (V,) BODY, CAUDAL, ...
    triangles: Array  # (T, 3) uint32

    @property
    def vertex_count(self) -> int:
        return len(self.t)


def _profile(t: Array, hump: float, tip: float, peduncle: float) -> Array:
    """Relative thickness along the body: rounded snout, peak at ``hump``, thin peduncle."""
    t = np.clip(t, 0.0, 1.0)
    front = tip + (1 - tip) * np.sin(0.5 * np.pi * np.clip(t / hump, 0, 1)) ** 0.6
    back = (
        peduncle
        + (1 - peduncle) * np.cos(0.5 * np.pi * np.clip((t - hump) / (1 - hump), 0, 1)) ** 1.4
    )
    return np.where(t <= hump, front, back)


def _body_half_sizes(shape: FishShape, t: Array) -> tuple[Array, Array, Array]:
    """Half width, upper half height and lower half height at ``t``."""
    half_h = 0.5 * shape.height * _profile(t, shape.hump, 0.12, 0.22)
    half_w = 0.5 * shape.width * _profile(t, shape.hump * 0.9, 0.18, 0.28)
    return half_w, half_h, half_h * (1.0 - 0.45 * shape.flat_belly)


def _colour_at(shape: FishShape, t: Array, v: Array, side: Array) -> Array:
    """Pattern colour at body coordinates: back/belly shading, patches, an eye."""
    mix = np.clip((v + 0.35) / 1.1, 0, 1) ** 1.2
    colour = (
        np.asarray(shape.belly)[None] * (1 - mix)[:, None]
        + np.asarray(shape.back)[None] * mix[:, None]
    )
    for patch in shape.patches:
        inside = (t >= patch.t[0]) & (t <= patch.t[1]) & (v >= patch.v[0]) & (v <= patch.v[1])
        colour[inside] = patch.colour
    eye = (np.abs(t - 0.085) < 0.03) & (v > 0.05) & (v < 0.6) & (np.abs(side) > 0.6)
    colour[eye] = (0.03, 0.03, 0.04)
    return colour


def _body(shape: FishShape, ring_count: int, around: int) -> tuple[Array, ...]:
    rings = 0.5 - 0.5 * np.cos(np.linspace(0, np.pi, ring_count))  # dense at snout and tail
    rings[0] = 0.0
    theta = np.linspace(0, 2 * np.pi, around, endpoint=False)
    tt, th = np.meshgrid(rings, theta, indexing="ij")
    half_w, half_up, half_down = _body_half_sizes(shape, tt)
    sin, cos = np.sin(th), np.cos(th)
    side = half_w * cos
    up = np.where(sin >= 0, half_up, half_down) * sin
    t = tt.ravel()
    offset = np.stack([np.zeros_like(t), side.ravel(), up.ravel()], axis=1)
    offset[:around] = 0.0  # snout tip: one point
    colour = _colour_at(shape, t, sin.ravel(), cos.ravel())
    tris = []
    for r in range(ring_count - 1):
        for k in range(around):
            a, b = r * around + k, r * around + (k + 1) % around
            c, d = a + around, b + around
            tris += [(a, c, b), (b, c, d)]
    return t, offset, np.zeros_like(offset), colour, np.full(len(t), BODY), np.array(tris)


def _fin_part(
    points: Sequence[tuple[float, float, float, float]],
    tris: list[tuple[int, int, int]],
    pivot: tuple[float, float, float],
    group: int,
    colour: Array,
) -> tuple[Array, ...]:
    """A flat fin from (t, forward, side, up) points sharing one hinge ``pivot``."""
    arr = np.array(points, float)
    n = len(arr)
    return (
        arr[:, 0],
        arr[:, 1:],
        np.tile(pivot, (n, 1)),
        np.tile(colour, (n, 1)),
        np.full(n, group),
        np.array(tris),
    )


def _fins(shape: FishShape) -> list[tuple[Array, ...]]:
    fin_colour = np.asarray(shape.fins)
    parts = []
    c = shape.caudal
    _, ped_h, ped_low = _body_half_sizes(shape, np.array(1.0))
    base = float(ped_h) * 1.1
    notch = c.length * (1 - c.fork * 0.8)
    parts.append(
        _fin_part(
            [
                (1, 0, 0, base),
                (1, -c.length, 0, c.spread),
                (1, -notch, 0, 0),
                (1, -c.length, 0, -c.spread),
                (1, 0, 0, -float(ped_low) * 1.1),
                (1, 0.02, 0, 0),
            ],
            [(0, 1, 2), (2, 3, 4), (0, 2, 5), (5, 2, 4)],
            (0, 0, 0),
            CAUDAL,
            fin_colour,
        )
    )
    for fin, group, sign in ((shape.dorsal, DORSAL, 1.0), (shape.anal, ANAL, -1.0)):
        if fin.height <= 0 or fin.end <= fin.start:
            continue
        ts = np.linspace(fin.start, fin.end, 4)
        _, up_h, low_h = _body_half_sizes(shape, ts)
        body = up_h if sign > 0 else low_h
        pts, tris = [], []
        for i, ti in enumerate(ts):
            rise = fin.height * (1.0 - 0.7 * i / 3) * sign
            pts += [(ti, 0, 0, sign * body[i] * 0.9), (ti + 0.08, 0, 0, sign * body[i] + rise)]
            if i:
                a = 2 * (i - 1)
                tris += [(a, a + 1, a + 2), (a + 1, a + 3, a + 2)]
        pivot_up = float(sign * body.mean() * 0.9)
        parts.append(_fin_part(pts, tris, (0, 0, pivot_up), group, fin_colour))
    p = shape.pectoral
    half_w, up_h, low_h = _body_half_sizes(shape, np.array(p.at))
    for group, sign in ((PECT_L, -1.0), (PECT_R, 1.0)):
        s0, u0 = sign * float(half_w) * 0.85, -float(low_h) * 0.35
        parts.append(
            _fin_part(
                [
                    (p.at, 0, s0, u0),
                    (p.at, -0.04, s0, u0 - 0.01),
                    (p.at, -p.length * 0.8, s0 + sign * p.length * 0.55, u0 - p.length * 0.3),
                ],
                [(0, 1, 2)],
                (0, s0, u0),
                group,
                fin_colour * 1.05,
            )
        )
    return parts


def build_rest_mesh(shape: FishShape, detail: str = "high") -> RestMesh:
    """Generate a species' rest mesh (body plus caudal, dorsal, anal and pectoral fins)."""
    ring_count, around = DETAIL[detail]
    parts = [_body(shape, ring_count, around), *_fins(shape)]
    ts, offs, pivots, cols, groups, tris = [], [], [], [], [], []
    base = 0
    for t, off, piv, col, grp, tri in parts:
        ts.append(t)
        offs.append(off)
        pivots.append(piv)
        cols.append(col)
        groups.append(grp)
        tris.append(tri + base)
        base += len(t)
    t = np.concatenate(ts)
    offset = np.concatenate(offs)
    triangles = np.concatenate(tris).astype(np.uint32)
    straight = offset.copy()
    straight[:, 0] -= t  # straight fish: forward axis points from tail to snout
    normal = vertex_normals(straight, triangles)
    normal[:around] = (1.0, 0.0, 0.0)
    return RestMesh(
        t,
        offset,
        np.concatenate(pivots),
        normal,
        np.clip(np.concatenate(cols), 0, 1),
        np.concatenate(groups),
        triangles,
    )
