"""Ray picking maths for the aquarium tools: fish under the cursor, surface and glass hits.

All functions take a world-space ray (origin, unit direction) from
:func:`btstudio.render.camera.pixel_ray` and return distances along it (``inf`` = miss).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Array = np.ndarray


def ray_spheres(origin: Array, direction: Array, centres: Array, radii: Array) -> Array:
    """Distance along the ray to the first hit of each sphere (inf where it misses).

    A ray starting inside a sphere hits it at distance 0.
    """
    c = np.asarray(centres, float).reshape(-1, 3) - origin
    r = np.broadcast_to(np.asarray(radii, float), (len(c),))
    along = c @ direction
    closest_sq = np.einsum("ij,ij->i", c, c) - along**2
    half_chord_sq = r**2 - closest_sq
    hit = half_chord_sq >= 0
    half = np.sqrt(np.where(hit, half_chord_sq, 0.0))
    near = along - half
    far = along + half
    t = np.where(near >= 0, near, np.where(far >= 0, 0.0, np.inf))
    return np.where(hit, t, np.inf)


def pick_fish(
    origin: Array, direction: Array, joints: Array, radii: Array, slack: float = 1.35
) -> int | None:
    """Index of the nearest fish whose body (spheres at its joints) the ray hits, or None.

    ``joints`` (F, J, 3) are the spine joints; ``radii`` (F,) or (F, J) the body radius at
    each joint. ``slack`` enlarges the spheres a little so small fish stay clickable.
    """
    joints = np.asarray(joints, float)
    if joints.size == 0:
        return None
    f, j, _ = joints.shape
    r = np.broadcast_to(np.asarray(radii, float).reshape(f, -1), (f, j)) * slack
    t = ray_spheres(origin, direction, joints.reshape(-1, 3), r.reshape(-1)).reshape(f, j)
    best = t.min(axis=1)
    index = int(np.argmin(best))
    return index if np.isfinite(best[index]) else None


def ray_plane_y(origin: Array, direction: Array, y: float) -> float:
    """Distance along the ray to the horizontal plane at height ``y`` (inf if parallel/behind)."""
    if abs(direction[1]) < 1e-12:
        return float("inf")
    t = (y - origin[1]) / direction[1]
    return float(t) if t >= 0 else float("inf")


@dataclass(frozen=True)
class BoxHit:
    """Where a ray meets the tank box: point, distance, outward normal, face name."""

    point: Array
    distance: float
    normal: Array
    face: str


_FACES = (
    (0, 0.0, "left", -1.0),
    (0, 1.0, "right", 1.0),
    (1, 0.0, "bottom", -1.0),
    (1, 1.0, "surface", 1.0),
    (2, 0.0, "back", -1.0),
    (2, 1.0, "front", 1.0),
)


def ray_tank(
    origin: Array, direction: Array, size: Array, front_sign: float = 1.0
) -> BoxHit | None:
    """First face of the tank box [0, size] that the ray enters (from outside) or leaves.

    Face names: left, right, bottom, surface, and front/back, where ``front`` is the
    glass facing the viewer (z = depth when ``front_sign`` > 0, z = 0 otherwise).
    """
    size = np.asarray(size, float)
    best: BoxHit | None = None
    for axis, frac, name, sign in _FACES:
        if abs(direction[axis]) < 1e-12:
            continue
        plane = frac * size[axis]
        t = (plane - origin[axis]) / direction[axis]
        if t < 0 or (best is not None and t >= best.distance):
            continue
        point = origin + t * direction
        others = [a for a in range(3) if a != axis]
        eps = 1e-9
        if all(-eps <= point[a] <= size[a] + eps for a in others):
            normal = np.zeros(3)
            normal[axis] = sign
            face = name
            if axis == 2 and front_sign < 0:
                face = "back" if name == "front" else "front"
            best = BoxHit(point, float(t), normal, face)
    return best


def surface_point(origin: Array, direction: Array, size: Array) -> Array | None:
    """Point on the water surface (y = height) inside the tank that the ray crosses, or None.

    Used by the feed tool: food drops where the user clicks on (or through) the surface.
    """
    size = np.asarray(size, float)
    t = ray_plane_y(origin, direction, float(size[1]))
    if not np.isfinite(t):
        return None
    point = origin + t * direction
    if 0 <= point[0] <= size[0] and 0 <= point[2] <= size[2]:
        return point
    return None


def feed_point(origin: Array, direction: Array, size: Array, margin: float = 0.01) -> Array | None:
    """Where the feed tool drops food for a click: on the water surface above the click.

    Looking from above, that is the surface point the ray crosses; looking through the
    glass (the surface is not under the cursor), it is the surface point above where the
    ray crosses the tank's middle depth plane. None if the ray misses the tank.
    """
    size = np.asarray(size, float)
    point = surface_point(origin, direction, size)
    if point is None:
        if abs(direction[2]) < 1e-12:
            return None
        t = (size[2] / 2 - origin[2]) / direction[2]
        if t < 0:
            return None
        point = origin + t * direction
        if not (0 <= point[0] <= size[0] and 0 <= point[1] <= size[1] * 1.05):
            return None
    low = np.array([margin, 0.0, margin])
    high = np.array([size[0] - margin, size[1], size[2] - margin])
    out = np.clip(point, low, high)
    out[1] = size[1]
    return out
