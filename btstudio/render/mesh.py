"""Plain triangle meshes (positions, normals, colours, indices) and primitive builders.

The GL layer uploads these arrays as they are: float32 (N, 3) attributes and a uint32
index array, so one batch of many objects is drawn with one call.
"""

from __future__ import annotations

from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

Array = np.ndarray


@dataclass
class Mesh:
    """An indexed triangle mesh; colours are per vertex, linear RGB."""

    positions: Array
    normals: Array
    colours: Array
    indices: Array

    @classmethod
    def empty(cls) -> Mesh:
        z = np.zeros((0, 3), np.float32)
        return cls(z, z.copy(), z.copy(), np.zeros(0, np.uint32))

    @property
    def vertex_count(self) -> int:
        return len(self.positions)

    def coloured(self, colour: Array) -> Mesh:
        cols = np.broadcast_to(np.asarray(colour, np.float32), self.positions.shape).copy()
        return Mesh(self.positions, self.normals, cols, self.indices)


def merge(meshes: Iterable[Mesh]) -> Mesh:
    """Concatenate meshes into one batch (indices shifted)."""
    items = [m for m in meshes if m.vertex_count]
    if not items:
        return Mesh.empty()
    offsets = np.cumsum([0] + [m.vertex_count for m in items[:-1]])
    return Mesh(
        np.concatenate([m.positions for m in items]).astype(np.float32),
        np.concatenate([m.normals for m in items]).astype(np.float32),
        np.concatenate([m.colours for m in items]).astype(np.float32),
        np.concatenate([m.indices + o for m, o in zip(items, offsets, strict=True)]).astype(
            np.uint32
        ),
    )


def _icosahedron() -> tuple[Array, Array]:
    p = (1 + 5**0.5) / 2
    v = np.array(
        [
            [-1, p, 0],
            [1, p, 0],
            [-1, -p, 0],
            [1, -p, 0],
            [0, -1, p],
            [0, 1, p],
            [0, -1, -p],
            [0, 1, -p],
            [p, 0, -1],
            [p, 0, 1],
            [-p, 0, -1],
            [-p, 0, 1],
        ],
        float,
    )
    f = np.array(
        [
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ]
    )
    return v / np.linalg.norm(v, axis=1, keepdims=True), f


_SPHERES: dict[int, tuple[Array, Array]] = {}


def unit_sphere(subdivisions: int = 2) -> tuple[Array, Array]:
    """Vertices (unit length) and triangles of a subdivided icosahedron (cached)."""
    if subdivisions in _SPHERES:
        return _SPHERES[subdivisions]
    verts, faces = _icosahedron()
    vlist = list(verts)
    for _ in range(subdivisions):
        cache: dict[tuple[int, int], int] = {}
        new_faces = []

        def mid(a: int, b: int, cache: dict[tuple[int, int], int] = cache) -> int:
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = vlist[a] + vlist[b]
                vlist.append(m / np.linalg.norm(m))
                cache[key] = len(vlist) - 1
            return cache[key]

        for a, b, c in faces:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            new_faces += [[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]
        faces = np.array(new_faces)
    _SPHERES[subdivisions] = (np.array(vlist), np.asarray(faces))
    return _SPHERES[subdivisions]


def vertex_normals(positions: Array, triangles: Array) -> Array:
    """Area-weighted vertex normals of a triangle list (T, 3)."""
    normals = np.zeros_like(positions, dtype=float)
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    face = np.cross(b - a, c - a)
    for i in range(3):
        np.add.at(normals, triangles[:, i], face)
    length = np.linalg.norm(normals, axis=1, keepdims=True)
    return normals / np.where(length > 0, length, 1.0)


def sphere(centre: Array, radius: float | Array, colour: Array, subdivisions: int = 2) -> Mesh:
    """A (possibly ellipsoidal, when ``radius`` is a 3-vector) sphere mesh."""
    verts, faces = unit_sphere(subdivisions)
    r = np.asarray(radius, float)
    pos = verts * r + np.asarray(centre, float)
    normals = verts / np.where(r == 0, 1, r)
    normals /= np.linalg.norm(normals, axis=1, keepdims=True)
    cols = np.broadcast_to(np.asarray(colour, np.float32), pos.shape)
    return Mesh(
        pos.astype(np.float32),
        normals.astype(np.float32),
        cols.astype(np.float32),
        faces.reshape(-1).astype(np.uint32),
    )


def tube(points: Array, radii: Array, colour: Array, sides: int = 8) -> Mesh:
    """A tapered tube along a polyline (points (K,3), radii (K,))."""
    pts = np.asarray(points, float)
    radii = np.asarray(radii, float)
    k = len(pts)
    tangent = np.gradient(pts, axis=0)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    ref = np.where(np.abs(tangent[:, 1:2]) > 0.9, np.array([1.0, 0, 0]), np.array([0, 1.0, 0]))
    n1 = np.cross(tangent, ref)
    n1 /= np.linalg.norm(n1, axis=1, keepdims=True)
    n2 = np.cross(tangent, n1)
    ang = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    dirs = np.cos(ang)[None, :, None] * n1[:, None] + np.sin(ang)[None, :, None] * n2[:, None]
    pos = pts[:, None] + radii[:, None, None] * dirs
    tris = []
    for i in range(k - 1):
        for j in range(sides):
            a, b = i * sides + j, i * sides + (j + 1) % sides
            tris += [[a, a + sides, b], [b, a + sides, b + sides]]
    cols = np.broadcast_to(np.asarray(colour, np.float32), (k * sides, 3))
    return Mesh(
        pos.reshape(-1, 3).astype(np.float32),
        dirs.reshape(-1, 3).astype(np.float32),
        cols.astype(np.float32),
        np.array(tris, np.uint32).reshape(-1),
    )
