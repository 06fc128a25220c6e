"""The follow camera: keeps a selected fish in view, smoothly, from beside and behind it."""

from __future__ import annotations

import math

import numpy as np

from btstudio.render.camera import Camera

BODY_LENGTHS = 4.5  # camera distance in body lengths
MIN_DISTANCE, MAX_DISTANCE = 0.1, 0.45


def _inside(point: np.ndarray, size: np.ndarray, margin: float) -> bool:
    return bool(np.all(point > margin) and np.all(point < size - margin))


def follow_camera(
    joints: np.ndarray,
    previous: Camera | None,
    smoothing: float = 1.0,
    tank_size: np.ndarray | None = None,
) -> Camera:
    """A camera looking at the fish with ``joints`` (J, 3) from behind it, a little above.

    The camera stays inside the tank (it tries yaws around the ideal one and keeps the
    first whose eye is in the water), so glass and back wall never block the view.
    ``smoothing`` in (0, 1]: 1 jumps to the new pose, smaller values ease the target and
    yaw toward it (used every frame by the live view so the camera does not jitter).
    """
    head, tail = joints[0], joints[-1]
    centre = 0.5 * (head + tail)
    heading = head - tail
    length = float(np.linalg.norm(np.diff(joints, axis=0), axis=1).sum())
    heading[1] = 0.0
    norm = np.linalg.norm(heading)
    yaw_fish = math.degrees(math.atan2(heading[0], heading[2])) if norm > 1e-9 else 0.0
    ideal = (yaw_fish + 180.0 + 30.0) % 360.0  # behind the fish, a little to its side
    distance = float(np.clip(BODY_LENGTHS * length, MIN_DISTANCE, MAX_DISTANCE))
    cam = Camera(centre.copy(), ideal, 15.0, distance)
    if tank_size is not None:
        size = np.asarray(tank_size, float)
        for delta in (
            0.0,
            30.0,
            -30.0,
            60.0,
            -60.0,
            90.0,
            -90.0,
            120.0,
            -120.0,
            150.0,
            -150.0,
            180.0,
        ):
            cam.yaw = (ideal + delta) % 360.0
            if _inside(cam.eye(), size, 0.01):
                break
        else:
            cam.yaw = ideal
            while cam.distance > 0.05 and not _inside(cam.eye(), size, 0.005):
                cam.distance *= 0.8
    if previous is None or smoothing >= 1.0:
        return cam
    eased = previous.copy()
    eased.target = eased.target + smoothing * (cam.target - eased.target)
    delta = (cam.yaw - eased.yaw + 540.0) % 360.0 - 180.0
    eased.yaw = (eased.yaw + smoothing * 0.35 * delta) % 360.0
    eased.distance += smoothing * (cam.distance - eased.distance)
    return eased
