"""Compiled CPU skinning: every fish of a group in one kernel call, fins included.

The same linear skinning as the matrix form of :mod:`.skinning` (its numpy reference,
:class:`~.skinning.SkinMatrices`): a rest vertex sits at spine parameter ``t`` between
joints ``k`` and ``k + 1`` (weights ``1 - frac``, ``frac``) with an offset in the local
(forward, side, up) frame, scaled by the fish's spine length; a fin vertex adds
``cos(a) P1 + sin(a) P2`` for its fin angle ``a``. The kernel uses only the two joints
a vertex depends on (the matrix form multiplies by all of them) and accumulates in
float64, writing float32 fish-major rows (all vertices of a fish together: a triangle's
vertices then sit close in the vertex buffer, which software OpenGL's vertex cache needs —
with vertex-major rows llvmpipe shaded each fish vertex ~5 times per draw).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numba import njit

from btstudio.render.fish_mesh import _FIN_ANGLE, _ROTATE_ABOUT_UP, RestMesh


@dataclass
class SkinTable:
    """A rest mesh laid out for :func:`skin_group` at one joint count."""

    joint: np.ndarray  # (V,) int64 first joint k of each vertex
    frac: np.ndarray  # (V,) weight of joint k + 1
    offset: np.ndarray  # (V, 3) rest offset (fin vertices: the pivot in the fin's plane)
    normal: np.ndarray  # (V, 3)
    fin_column: np.ndarray  # (V,) int64 fin-angle column 0..3, -1 for body vertices
    fin_sign: np.ndarray  # (V,)
    fin_rot: np.ndarray  # (V, 4, 3) cos / sin parts of position, then of the normal
    joint_count: int

    @classmethod
    def build(cls, mesh: RestMesh, joint_count: int) -> SkinTable:
        x = np.clip(mesh.t, 0.0, 1.0) * (joint_count - 1)
        k = np.minimum(np.floor(x).astype(np.int64), joint_count - 2)
        v = mesh.vertex_count
        offset = mesh.offset.astype(np.float64).copy()
        normal = mesh.normal.astype(np.float64).copy()
        column = np.full(v, -1, np.int64)
        sign = np.zeros(v)
        rot = np.zeros((v, 4, 3))
        for group, (col, sgn) in _FIN_ANGLE.items():
            idx = np.nonzero(mesh.group == group)[0]
            if len(idx) == 0:
                continue
            i, j = (0, 1) if group in _ROTATE_ABOUT_UP else (1, 2)
            rel = mesh.offset[idx] - mesh.pivot[idx]
            nn = mesh.normal[idx]
            rot[idx, 0, i], rot[idx, 0, j] = rel[:, i], rel[:, j]
            rot[idx, 1, i], rot[idx, 1, j] = -rel[:, j], rel[:, i]
            rot[idx, 2, i], rot[idx, 2, j] = nn[:, i], nn[:, j]
            rot[idx, 3, i], rot[idx, 3, j] = -nn[:, j], nn[:, i]
            offset[idx, i], offset[idx, j] = mesh.pivot[idx, i], mesh.pivot[idx, j]
            normal[idx, i], normal[idx, j] = 0.0, 0.0
            column[idx] = col
            sign[idx] = sgn
        return cls(k, x - k, offset, normal, column, sign, rot, joint_count)


@njit(cache=True, nogil=True)
def _frames_of(joints: np.ndarray, out: np.ndarray) -> None:
    """Segment frames from joints with the world up (y): forward, side, up rows."""
    for j in range(joints.shape[0] - 1):
        fx = joints[j, 0] - joints[j + 1, 0]
        fy = joints[j, 1] - joints[j + 1, 1]
        fz = joints[j, 2] - joints[j + 1, 2]
        n = max(math.sqrt(fx * fx + fy * fy + fz * fz), 1e-12)
        fx, fy, fz = fx / n, fy / n, fz / n
        sx, sy, sz = -fz, 0.0, fx  # forward x (0, 1, 0)
        sn = math.sqrt(sx * sx + sz * sz)
        if sn > 1e-6:
            sx, sz = sx / max(sn, 1e-12), sz / max(sn, 1e-12)
        else:
            sx, sy, sz = 0.0, 0.0, 1.0
        out[0, j, 0], out[0, j, 1], out[0, j, 2] = fx, fy, fz
        out[1, j, 0], out[1, j, 1], out[1, j, 2] = sx, sy, sz
        out[2, j, 0] = sy * fz - sz * fy
        out[2, j, 1] = sz * fx - sx * fz
        out[2, j, 2] = sx * fy - sy * fx


@njit(cache=True, nogil=True)
def _joint_frames(seg: np.ndarray, joints: int, out: np.ndarray) -> None:
    """Per-joint unit axes (3, J, 3): end joints their segment's, inner ones the mean."""
    for a in range(3):
        for j in range(joints):
            if j == 0:
                x, y, z = seg[a, 0, 0], seg[a, 0, 1], seg[a, 0, 2]
            elif j == joints - 1:
                x, y, z = seg[a, j - 1, 0], seg[a, j - 1, 1], seg[a, j - 1, 2]
            else:
                x = seg[a, j - 1, 0] + seg[a, j, 0]
                y = seg[a, j - 1, 1] + seg[a, j, 1]
                z = seg[a, j - 1, 2] + seg[a, j, 2]
            n = max(math.sqrt(x * x + y * y + z * z), 1e-12)
            out[a, j, 0], out[a, j, 1], out[a, j, 2] = x / n, y / n, z / n


@njit(cache=True, nogil=True)
def skin_group(
    joints: np.ndarray,
    frames: np.ndarray,
    has_frames: bool,
    fin_angles: np.ndarray,
    joint: np.ndarray,
    frac: np.ndarray,
    offset: np.ndarray,
    normal: np.ndarray,
    fin_column: np.ndarray,
    fin_sign: np.ndarray,
    fin_rot: np.ndarray,
    out_pos: np.ndarray,
    out_norm: np.ndarray,
) -> None:
    """Skin the F fish of ``joints`` (F, J, 3) into ``out_* (F, V, 3)`` float32.

    ``frames`` (F, 3, J-1, 3) per-segment forward/side/up when ``has_frames`` (else
    derived from the joints), ``fin_angles`` (F, 4) radians.
    """
    fish, jc = joints.shape[0], joints.shape[1]
    v_count = joint.shape[0]
    seg = np.empty((3, jc - 1, 3))
    unit = np.empty((3, jc, 3))
    # per joint, fish-contiguous: joint, forward*L, side*L, up*L, forward, side, up
    axes = np.empty((jc, fish, 7, 3))
    trig = np.empty((fish, 4, 2))
    for f in range(fish):
        if has_frames:
            seg[:] = frames[f]
        else:
            _frames_of(joints[f], seg)
        _joint_frames(seg, jc, unit)
        total = 0.0
        for j in range(jc - 1):
            dx = joints[f, j + 1, 0] - joints[f, j, 0]
            dy = joints[f, j + 1, 1] - joints[f, j, 1]
            dz = joints[f, j + 1, 2] - joints[f, j, 2]
            total += math.sqrt(dx * dx + dy * dy + dz * dz)
        for j in range(jc):
            for d in range(3):
                axes[j, f, 0, d] = joints[f, j, d]
                for a in range(3):
                    axes[j, f, 1 + a, d] = unit[a, j, d] * total
                    axes[j, f, 4 + a, d] = unit[a, j, d]
        for c in range(4):
            trig[f, c, 0] = math.cos(fin_angles[f, c])
            trig[f, c, 1] = math.sin(fin_angles[f, c])
    for v in range(v_count):
        k = joint[v]
        w1 = frac[v]
        w0 = 1.0 - w1
        col = fin_column[v]
        sign = fin_sign[v]
        r = fin_rot[v]
        for f in range(fish):
            ox, oy, oz = offset[v, 0], offset[v, 1], offset[v, 2]
            nx, ny, nz = normal[v, 0], normal[v, 1], normal[v, 2]
            if col >= 0:  # a fin vertex: rotate its offset and normal by the fin angle
                c, s = trig[f, col, 0], sign * trig[f, col, 1]
                ox += c * r[0, 0] + s * r[1, 0]
                oy += c * r[0, 1] + s * r[1, 1]
                oz += c * r[0, 2] + s * r[1, 2]
                nx += c * r[2, 0] + s * r[3, 0]
                ny += c * r[2, 1] + s * r[3, 1]
                nz += c * r[2, 2] + s * r[3, 2]
            a = axes[k, f]
            b = axes[k + 1, f]
            for d in range(3):
                pa = a[0, d] + ox * a[1, d] + oy * a[2, d] + oz * a[3, d]
                pb = b[0, d] + ox * b[1, d] + oy * b[2, d] + oz * b[3, d]
                out_pos[f, v, d] = w0 * pa + w1 * pb
                na = nx * a[4, d] + ny * a[5, d] + nz * a[6, d]
                nb = nx * b[4, d] + ny * b[5, d] + nz * b[6, d]
                out_norm[f, v, d] = w0 * na + w1 * nb
