"""Skinning fish meshes onto spine joints, for all fish at once, and the fish batch.

Every rest vertex (:class:`~btstudio.render.fish_mesh.RestMesh`) sits at a spine parameter
``t`` with an offset in the local (forward, side, up) frame, so a skinned position is a
linear function of the joints and the length-scaled joint frames. :class:`FishBatch`
and :func:`skin` skin with the compiled kernel (:mod:`.skin_kernels`, one call per
species group); the matrix form here (:class:`SkinMatrices`, :func:`spine_stack`,
:func:`skin_into`: one product ``(V, 4J) @ (4J, F·3)`` per group plus the fin rotations,
linear in cos/sin of the fin angles) is its numpy reference, kept for the tests and
the benchmark. No per-fish Python loop in either.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from btstudio.render.fish_mesh import _FIN_ANGLE, _ROTATE_ABOUT_UP, BODY, RestMesh
from btstudio.render.skin_kernels import SkinTable, skin_group

Array = np.ndarray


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
    v = mesh.vertex_count
    pos = np.empty((fish, v, 3), np.float32)
    nrm = np.empty((fish, v, 3), np.float32)
    skin_table_into(SkinTable.build(mesh, joint_count), joints, frames, fin_angles, pos, nrm)
    return pos, nrm


def skin_table_into(
    table: SkinTable,
    joints: Array,
    frames: tuple[Array, Array, Array] | None,
    fin_angles: Array | None,
    out_pos: Array,
    out_norm: Array,
) -> None:
    """Skin with the compiled kernel into ``out_* (F, V, 3)`` float32 (fish-major)."""
    joints = np.ascontiguousarray(joints, dtype=np.float64)
    fish, jc, _ = joints.shape
    if frames is None:
        stacked = np.zeros((fish, 3, jc - 1, 3))
    else:
        stacked = np.ascontiguousarray(np.stack(frames, axis=1), dtype=np.float64)
    angles = (
        np.zeros((fish, 4)) if fin_angles is None else np.ascontiguousarray(fin_angles, np.float64)
    )
    skin_group(
        joints, stacked, frames is not None, angles,
        table.joint, table.frac, table.offset, table.normal,
        table.fin_column, table.fin_sign, table.fin_rot, out_pos, out_norm,
    )  # fmt: skip


def one_sided_triangles(mesh: RestMesh) -> Array:
    """The mesh's triangles for drawing with back faces culled: the body as it is (wound
    outward), the flat fins once per side, and the open tail ring closed by a two-sided
    cap, so culling hides nothing that is visible without it and halves the triangles
    software OpenGL rasterises."""
    tri = mesh.triangles.astype(np.int64)
    fin = ~np.all(mesh.group[tri] == BODY, axis=1)
    parts = [tri, tri[fin][:, ::-1]]
    body = np.nonzero(mesh.group == BODY)[0]
    if len(body) >= 3:
        ring = body[mesh.t[body] >= mesh.t[body].max() - 1e-12]  # the last ring, in order
        if len(ring) >= 3:
            fan = np.stack([np.full(len(ring) - 2, ring[0]), ring[1:-1], ring[2:]], axis=1)
            parts += [fan, fan[:, ::-1]]
    return np.concatenate(parts)


class FishBatch:
    """All fish of a scene as one vertex/index buffer, skinned in one pass per group.

    Triangles are :func:`one_sided_triangles` (the GL side culls back faces).
    Vertices are grouped (one group per species/spine layout) and stored fish-major
    inside each group (the V vertices of a fish together, so the indices of a triangle
    are close, as a vertex cache wants), so skinning writes straight into the batch with
    one kernel call per group and the GL side draws all fish with a single indexed draw
    call. Rebuild when the fish set changes.
    """

    def __init__(self, meshes: list[RestMesh], groups: list[tuple[int, Array, int]]) -> None:
        """``groups``: (species index, global fish indices, joint count) per group."""
        self.meshes = meshes
        self.groups: list[tuple[int, Array, SkinTable, int]] = []  # species, fish, table, base
        colours, indices = [], []
        self.indices_per_fish: list[int] = []  # per group: index count of one fish
        base = 0
        for s, fish, joint_count in groups:
            mesh = meshes[s]
            n = len(fish)
            if n == 0:
                continue
            self.groups.append((s, np.asarray(fish), SkinTable.build(mesh, joint_count), base))
            colours.append(np.tile(mesh.colour.astype(np.float32), (n, 1)))
            tri = one_sided_triangles(mesh)
            self.indices_per_fish.append(3 * len(tri))
            local = tri[None, :, :] + mesh.vertex_count * np.arange(n)[:, None, None]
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
        for (s, fish, table, base), j, fr, fa in zip(
            self.groups, joints, frames, fin_angles, strict=True
        ):
            n = self.meshes[s].vertex_count * len(fish)
            pos = self.positions[base : base + n].reshape(len(fish), -1, 3)
            nrm = self.normals[base : base + n].reshape(len(fish), -1, 3)
            skin_table_into(table, j, fr, fa, pos, nrm)
        return self.positions, self.normals

    def fish_vertices(self, index: int) -> Array:
        """Indices into the batch's vertices that belong to fish ``index``."""
        for s, fish, _, base in self.groups:
            hit = np.nonzero(fish == index)[0]
            if len(hit):
                v = self.meshes[s].vertex_count
                return base + int(hit[0]) * v + np.arange(v)
        raise IndexError(index)
