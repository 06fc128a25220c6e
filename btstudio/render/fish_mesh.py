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


def _vertex_normals(positions: Array, triangles: Array) -> Array:
    normals = np.zeros_like(positions)
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    face = np.cross(b - a, c - a)
    for i in range(3):
        np.add.at(normals, triangles[:, i], face)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return normals / np.where(length > 0, length, 1.0)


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
    normal = _vertex_normals(straight, triangles)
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


_WORLD_UP = np.array([0.0, 1.0, 0.0])


def segment_frames(joints: Array, world_up: Array = _WORLD_UP) -> tuple[Array, Array, Array]:
    """Forward (tail → head), side and up unit vectors per segment from joints (F, J, 3)."""
    forward = joints[:, :-1] - joints[:, 1:]
    forward /= np.maximum(np.linalg.norm(forward, axis=2, keepdims=True), 1e-12)
    side = np.cross(forward, world_up)
    norm = np.linalg.norm(side, axis=2, keepdims=True)
    side = np.where(norm > 1e-6, side / np.maximum(norm, 1e-12), np.array([0.0, 0.0, 1.0]))
    up = np.cross(side, forward)
    return forward, side, up


def _joint_frames(seg: Array) -> Array:
    """Per-joint directions (F, J, 3): ends from their segment, inner joints averaged."""
    inner = seg[:, :-1] + seg[:, 1:]
    out = np.concatenate([seg[:, :1], inner, seg[:, -1:]], axis=1)
    return out / np.maximum(np.linalg.norm(out, axis=2, keepdims=True), 1e-12)


def spine_weights(t: Array, joint_count: int) -> Array:
    """Interpolation matrix (V, J) mapping joints to the spine points at parameters ``t``."""
    x = np.clip(t, 0.0, 1.0) * (joint_count - 1)
    k = np.minimum(np.floor(x).astype(int), joint_count - 2)
    frac = x - k
    w = np.zeros((len(t), joint_count))
    rows = np.arange(len(t))
    w[rows, k] = 1 - frac
    w[rows, k + 1] = frac
    return w


@dataclass
class SkinMatrices:
    """A rest mesh folded into two matrices for a given joint count (see :func:`skin_into`).

    With X the stacked joints and length-scaled joint frames, ``pos @ X`` yields, for the
    V vertices, their positions with fins at rest, then for the Vf fin vertices the
    cosine and sine parts of their rotation: ``p_fin = p0 + cos(a)·P1 + sin(a)·P2``.
    Normals likewise from ``norm``. One matrix product per group keeps BLAS calls few.
    """

    pos: Array  # (V + 2·Vf, 4J) float32
    norm: Array  # (V + 2·Vf, 3J)
    vertex_count: int
    fin_rows: Array  # (Vf,) vertex index of each fin row
    fin_column: Array  # (Vf,) fin-angle column (0..3)
    fin_sign: Array  # (Vf,) +1/-1

    @classmethod
    def build(cls, mesh: RestMesh, joint_count: int) -> SkinMatrices:
        w = spine_weights(mesh.t, joint_count)
        c0, n0 = mesh.offset.copy(), mesh.normal.copy()
        p1s, p2s, m1s, m2s, rows, cols, signs = [], [], [], [], [], [], []
        for group, (column, sign) in _FIN_ANGLE.items():
            idx = np.nonzero(mesh.group == group)[0]
            if len(idx) == 0:
                continue
            i, j = (0, 1) if group in _ROTATE_ABOUT_UP else (1, 2)
            rel = mesh.offset[idx] - mesh.pivot[idx]
            nn = mesh.normal[idx]
            c1, c2, m1, m2 = (np.zeros((len(idx), 3)) for _ in range(4))
            c1[:, i], c1[:, j] = rel[:, i], rel[:, j]
            c2[:, i], c2[:, j] = -rel[:, j], rel[:, i]
            m1[:, i], m1[:, j] = nn[:, i], nn[:, j]
            m2[:, i], m2[:, j] = -nn[:, j], nn[:, i]
            c0[idx, i], c0[idx, j] = mesh.pivot[idx, i], mesh.pivot[idx, j]
            n0[idx, i], n0[idx, j] = 0.0, 0.0
            wi = w[idx]
            p1s.append(_pos_matrix(wi, c1, with_centre=False))
            p2s.append(_pos_matrix(wi, c2, with_centre=False))
            m1s.append(_norm_matrix(wi, m1))
            m2s.append(_norm_matrix(wi, m2))
            rows.append(idx)
            cols.append(np.full(len(idx), column))
            signs.append(np.full(len(idx), sign))
        pos = np.vstack([_pos_matrix(w, c0), *p1s, *p2s]).astype(np.float32)
        norm = np.vstack([_norm_matrix(w, n0), *m1s, *m2s]).astype(np.float32)
        return cls(
            pos,
            norm,
            mesh.vertex_count,
            _cat(rows, np.int64),
            _cat(cols, np.int64),
            _cat(signs, np.float32),
        )


def _cat(parts: list[Array], dtype: type) -> Array:
    return np.concatenate(parts).astype(dtype) if parts else np.zeros(0, dtype)


def _pos_matrix(w: Array, offset: Array, with_centre: bool = True) -> Array:
    centre = w if with_centre else np.zeros_like(w)
    parts = [centre] + [w * offset[:, k : k + 1] for k in range(3)]
    return np.hstack(parts).astype(np.float32)


def _norm_matrix(w: Array, normal: Array) -> Array:
    return np.hstack([w * normal[:, k : k + 1] for k in range(3)]).astype(np.float32)


def spine_stack(
    joints: Array, frames: tuple[Array, Array, Array] | None = None
) -> tuple[Array, Array]:
    """X matrices for skinning: positions (4J, F·3) and normals (3J, F·3), float32."""
    joints = np.asarray(joints, float)
    fwd_s, side_s, up_s = frames if frames is not None else segment_frames(joints)
    fr = [_joint_frames(np.asarray(a, float)) for a in (fwd_s, side_s, up_s)]
    length = np.linalg.norm(np.diff(joints, axis=1), axis=2).sum(axis=1)[:, None, None]
    f, j, _ = joints.shape
    pos = np.concatenate([joints] + [a * length for a in fr], axis=1)  # (F, 4J, 3)
    nrm = np.concatenate(fr, axis=1)
    return (
        pos.transpose(1, 0, 2).reshape(4 * j, f * 3).astype(np.float32),
        nrm.transpose(1, 0, 2).reshape(3 * j, f * 3).astype(np.float32),
    )


def skin_into(
    matrices: SkinMatrices,
    x_pos: Array,
    x_norm: Array,
    fin_angles: Array | None,
    out_pos: Array,
    out_norm: Array,
) -> None:
    """Skin into vertex-major buffers ``out_* (V, F·3)``: row v holds vertex v of every fish."""
    v, vf = matrices.vertex_count, len(matrices.fin_rows)
    res_pos = matrices.pos @ x_pos
    res_norm = matrices.norm @ x_norm
    out_pos[:] = res_pos[:v]
    out_norm[:] = res_norm[:v]
    if vf == 0:
        return
    fish = x_pos.shape[1] // 3
    angles = (
        np.zeros((fish, 4), np.float32)
        if fin_angles is None
        else np.asarray(fin_angles, np.float32)
    )
    a = matrices.fin_sign[:, None] * angles[:, matrices.fin_column].T  # (Vf, F)
    cos = np.repeat(np.cos(a), 3, axis=1)
    sin = np.repeat(np.sin(a), 3, axis=1)
    rows = matrices.fin_rows
    out_pos[rows] = res_pos[rows] + cos * res_pos[v : v + vf] + sin * res_pos[v + vf :]
    out_norm[rows] = res_norm[rows] + cos * res_norm[v : v + vf] + sin * res_norm[v + vf :]


def skin(
    mesh: RestMesh,
    joints: Array,
    frames: tuple[Array, Array, Array] | None = None,
    fin_angles: Array | None = None,
) -> tuple[Array, Array]:
    """Skin the rest mesh onto every fish: positions and normals, each (F, V, 3) float32.

    ``joints`` (F, J, 3) from snout to tail; ``frames`` optional per-segment (forward,
    side, up), each (F, J-1, 3) (derived from the joints when None); ``fin_angles`` (F, 4).
    Normals are not unit length (the shader normalises them).
    """
    joints = np.asarray(joints, float)
    fish, joint_count, _ = joints.shape
    matrices = SkinMatrices.build(mesh, joint_count)
    x_pos, x_norm = spine_stack(joints, frames)
    v = mesh.vertex_count
    pos = np.empty((v, fish * 3), np.float32)
    nrm = np.empty((v, fish * 3), np.float32)
    skin_into(matrices, x_pos, x_norm, fin_angles, pos, nrm)
    return (pos.reshape(v, fish, 3).transpose(1, 0, 2), nrm.reshape(v, fish, 3).transpose(1, 0, 2))


def body_radius(shape: FishShape, joint_count: int) -> Array:
    """Body half-height at each joint in body lengths (for picking spheres)."""
    _, half_up, half_down = _body_half_sizes(shape, np.linspace(0, 1, joint_count))
    return np.maximum(half_up, 0.04)


class FishBatch:
    """All fish of a scene as one vertex/index buffer, skinned in one pass per group.

    Vertices are grouped (one group per species/spine layout) and stored vertex-major
    inside each group (row v holds vertex v of every fish of the group), so skinning
    writes straight into the batch with one matrix product per group and the GL side
    draws all fish with a single indexed draw call. Rebuild when the fish set changes.
    """

    def __init__(self, meshes: list[RestMesh], groups: list[tuple[int, Array, int]]) -> None:
        """``groups``: (species index, global fish indices, joint count) per group."""
        self.meshes = meshes
        self.groups: list[tuple[int, Array, SkinMatrices, int]] = []  # species, fish, mats, base
        colours, indices = [], []
        base = 0
        for s, fish, joint_count in groups:
            mesh = meshes[s]
            n = len(fish)
            if n == 0:
                continue
            self.groups.append((s, np.asarray(fish), SkinMatrices.build(mesh, joint_count), base))
            colours.append(np.repeat(mesh.colour.astype(np.float32), n, axis=0))
            tri = mesh.triangles.astype(np.int64)
            local = tri[None, :, :] * n + np.arange(n)[:, None, None]
            indices.append((local + base).reshape(-1))
            base += mesh.vertex_count * n
        self.vertex_count = base
        self.colours = np.concatenate(colours) if colours else np.zeros((0, 3), np.float32)
        self.indices = (np.concatenate(indices) if indices else np.zeros(0)).astype(np.uint32)
        self.positions = np.zeros((base, 3), np.float32)
        self.normals = np.zeros((base, 3), np.float32)

    def skin(
        self,
        joints: list[Array],
        frames: list[tuple[Array, Array, Array] | None],
        fin_angles: list[Array | None],
    ) -> tuple[Array, Array]:
        """Skin every group (arguments in group order); the batch's (N, 3) positions/normals."""
        for (s, fish, matrices, base), j, fr, fa in zip(
            self.groups, joints, frames, fin_angles, strict=True
        ):
            x_pos, x_norm = spine_stack(j, fr)
            n = self.meshes[s].vertex_count * len(fish)
            pos = self.positions[base : base + n].reshape(-1, len(fish) * 3)
            nrm = self.normals[base : base + n].reshape(-1, len(fish) * 3)
            skin_into(matrices, x_pos, x_norm, fa, pos, nrm)
        return self.positions, self.normals

    def fish_vertices(self, index: int) -> Array:
        """Indices into the batch's vertices that belong to fish ``index``."""
        for s, fish, _, base in self.groups:
            hit = np.nonzero(fish == index)[0]
            if len(hit):
                v = self.meshes[s].vertex_count
                return base + np.arange(v) * len(fish) + int(hit[0])
        raise IndexError(index)
