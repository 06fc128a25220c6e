"""The aquarium camera: orbit/pan/zoom state, view and projection matrices, picking rays.

World axes follow the simulation: metres, x = tank width, y = up (0 = bottom), z = depth.
Matrices are 4×4 float64, column-vector convention (``clip = P @ V @ world``), so they
upload to GL with ``transpose=True`` (or as ``M.T`` in column-major order). Pixel
coordinates have their origin at the top-left corner (Qt mouse events, PNG rows).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

Array = np.ndarray


def perspective(fov_y_deg: float, aspect: float, near: float, far: float) -> Array:
    """OpenGL-style perspective projection (right-handed view, looking down -z)."""
    f = 1.0 / math.tan(math.radians(fov_y_deg) / 2.0)
    m = np.zeros((4, 4))
    m[0, 0] = f / aspect
    m[1, 1] = f
    m[2, 2] = (far + near) / (near - far)
    m[2, 3] = 2.0 * far * near / (near - far)
    m[3, 2] = -1.0
    return m


WORLD_UP = np.array([0.0, 1.0, 0.0])


def look_at(eye: Array, target: Array, up: Array = WORLD_UP) -> Array:
    """View matrix placing the camera at ``eye`` looking at ``target``."""
    eye = np.asarray(eye, float)
    forward = np.asarray(target, float) - eye
    forward /= np.linalg.norm(forward)
    side = np.cross(forward, up)
    if np.linalg.norm(side) < 1e-9:  # looking straight up/down: pick any side axis
        side = np.cross(forward, np.array([0.0, 0.0, -1.0]))
    side /= np.linalg.norm(side)
    true_up = np.cross(side, forward)
    m = np.eye(4)
    m[0, :3], m[1, :3], m[2, :3] = side, true_up, -forward
    m[:3, 3] = -m[:3, :3] @ eye
    return m


@dataclass
class Camera:
    """An orbit camera around ``target``: yaw/pitch in degrees, ``distance`` in metres.

    Yaw 0 looks from +z toward -z (the front glass is at the high-z side when
    ``front_sign`` of the tank is +1); pitch > 0 looks down from above.
    """

    target: Array = field(default_factory=lambda: np.array([0.6, 0.22, 0.22]))
    yaw: float = 0.0
    pitch: float = 8.0
    distance: float = 1.45
    fov_y: float = 45.0
    near: float = 0.02
    far: float = 20.0
    # the last view-projection and what it was made from (the view asks every frame)
    _made: tuple[tuple[float, ...], Array] | None = field(
        default=None, init=False, repr=False, compare=False
    )

    # -- matrices -----------------------------------------------------------------
    def eye(self) -> Array:
        """Camera position in world coordinates."""
        yaw, pitch = math.radians(self.yaw), math.radians(self.pitch)
        offset = np.array(
            [
                math.sin(yaw) * math.cos(pitch),
                math.sin(pitch),
                math.cos(yaw) * math.cos(pitch),
            ]
        )
        return np.asarray(self.target, float) + self.distance * offset

    def view(self) -> Array:
        up = np.array([0.0, 1.0, 0.0])
        if abs(self.pitch) > 89.0:  # top view: keep the front glass at the image bottom
            yaw = math.radians(self.yaw)
            up = np.array([-math.sin(yaw), 0.0, -math.cos(yaw)])
        return look_at(self.eye(), self.target, up)

    def projection(self, aspect: float) -> Array:
        return perspective(self.fov_y, aspect, self.near, self.far)

    def view_projection(self, width: int, height: int) -> Array:
        """``P @ V`` for a ``width`` × ``height`` image (remade only when the camera moved)."""
        key = (self.yaw, self.pitch, self.distance, self.fov_y, self.near, self.far)
        key += (float(width), float(height), *np.asarray(self.target, float).tolist())
        if self._made is None or self._made[0] != key:
            self._made = (key, self.projection(width / max(height, 1)) @ self.view())
        return self._made[1].copy()

    # -- interaction --------------------------------------------------------------
    def orbit(self, d_yaw: float, d_pitch: float) -> None:
        """Rotate around the target (degrees); pitch is kept within ±90°."""
        self.yaw = (self.yaw + d_yaw) % 360.0
        self.pitch = float(np.clip(self.pitch + d_pitch, -90.0, 90.0))

    def zoom(self, factor: float) -> None:
        """Multiply the distance by ``factor`` (< 1 moves closer), kept in a sane range."""
        self.distance = float(np.clip(self.distance * factor, 0.05, 10.0))

    def pan(self, dx_pixels: float, dy_pixels: float, height: int) -> None:
        """Move the target in the view plane so the scene follows the mouse."""
        view = self.view()
        side, up = view[0, :3], view[1, :3]
        metres_per_pixel = 2.0 * self.distance * math.tan(math.radians(self.fov_y) / 2) / height
        self.target = np.asarray(self.target, float) + metres_per_pixel * (
            -dx_pixels * side + dy_pixels * up
        )

    def copy(self) -> Camera:
        return Camera(
            np.array(self.target, float),
            self.yaw,
            self.pitch,
            self.distance,
            self.fov_y,
            self.near,
            self.far,
        )


def _fit_distance(width: float, height: float, fov_y: float, aspect: float, margin: float) -> float:
    """Distance at which a width×height rectangle fills the view (with ``margin``)."""
    t = math.tan(math.radians(fov_y) / 2)
    return margin * max(height / (2 * t), width / (2 * t * aspect))


def preset(name: str, tank_size: Array, front_sign: float = 1.0, aspect: float = 16 / 9) -> Camera:
    """Camera presets framing the whole tank: ``front``, ``top``, ``side``, ``three_quarter``.

    ``front_sign`` is +1 when the front glass is the z = depth side, -1 when it is z = 0.
    """
    w, h, d = (float(v) for v in np.asarray(tank_size, float))
    centre = np.array([w, h, d]) / 2.0
    base_yaw = 0.0 if front_sign > 0 else 180.0
    fov = 45.0
    if name == "front":
        return Camera(centre, base_yaw, 3.0, _fit_distance(w, h, fov, aspect, 1.1) + d / 2)
    if name == "top":
        return Camera(centre, base_yaw, 90.0, _fit_distance(w, d, fov, aspect, 1.12) + h / 2)
    if name == "side":
        return Camera(centre, base_yaw + 90.0, 3.0, _fit_distance(d, h, fov, aspect, 1.3) + w / 2)
    if name == "three_quarter":
        return Camera(centre, base_yaw + 30.0, 18.0, _fit_distance(w, h, fov, aspect, 1.4) + d)
    raise ValueError(f"unknown camera preset {name!r}; expected front, top, side or three_quarter")


PRESETS = ("front", "top", "side", "three_quarter")


def project(points: Array, view_projection: Array, width: int, height: int) -> tuple[Array, Array]:
    """Project world points (N,3) to pixels (N,2) (origin top-left) and their NDC depth (N,).

    Points behind the camera get NaN pixels.
    """
    pts = np.asarray(points, float).reshape(-1, 3)
    homo = np.hstack([pts, np.ones((len(pts), 1))]) @ view_projection.T
    w = homo[:, 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        ndc = homo[:, :3] / w[:, None]
    px = np.empty((len(pts), 2))
    px[:, 0] = (ndc[:, 0] + 1.0) * 0.5 * width
    px[:, 1] = (1.0 - ndc[:, 1]) * 0.5 * height
    px[w <= 0] = np.nan
    return px, ndc[:, 2]


def project_labels(
    labels: Sequence[tuple[Array, str, object]], camera: Camera, width: int, height: int
) -> list[tuple[float, float, str]]:
    """Pixel anchors ``(x, y, text)`` of labels ``(world anchor, text, ...)``; labels behind
    the camera are left out. One place for the studio view and the offscreen shot."""
    if not labels:
        return []
    px, _ = project(
        np.array([a for a, _, _ in labels]), camera.view_projection(width, height), width, height
    )
    return [
        (float(x), float(y), text)
        for (x, y), (_, text, _) in zip(px, labels, strict=True)
        if np.isfinite(x)
    ]


def pixel_ray(camera: Camera, x: float, y: float, width: int, height: int) -> tuple[Array, Array]:
    """World-space ray (origin, unit direction) through pixel (x, y), origin top-left."""
    inv = np.linalg.inv(camera.view_projection(width, height))
    ndc_x = 2.0 * x / width - 1.0
    ndc_y = 1.0 - 2.0 * y / height
    near = inv @ np.array([ndc_x, ndc_y, -1.0, 1.0])
    far = inv @ np.array([ndc_x, ndc_y, 1.0, 1.0])
    near, far = near[:3] / near[3], far[:3] / far[3]
    direction = far - near
    return near, direction / np.linalg.norm(direction)
