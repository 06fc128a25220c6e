"""Lighting parameters from the day/night light level: sun, ambient, water fog, backdrop.

``light`` is the simulation clock's light level (0 = night, 1 = full day). Night keeps a
dim blue moonlight so the tank stays readable; dawn and dusk warm the key light.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

Array = np.ndarray


@dataclass(frozen=True)
class Lighting:
    """Uniforms of the lit shaders, all linear RGB."""

    direction: Array  # unit vector toward the key light
    key: Array  # key light colour × intensity
    ambient: Array
    fog: Array  # water colour the far scene fades into
    fog_density: float  # per metre
    background: Array  # clear colour (top of the tank view)
    caustics: float  # strength of the moving caustic pattern on lit surfaces


def _mix(a: tuple[float, ...], b: tuple[float, ...], t: float) -> Array:
    return np.asarray(a) * (1 - t) + np.asarray(b) * t


def lighting(light: float) -> Lighting:
    """Lighting for a light level in [0, 1]."""
    t = float(np.clip(light, 0.0, 1.0))
    warm = 4 * t * (1 - t)  # strongest at dawn/dusk
    key = _mix((0.10, 0.14, 0.28), (1.05, 1.0, 0.92), t) + warm * np.array([0.12, 0.04, -0.05])
    direction = np.array([0.25, 1.0, 0.35])
    return Lighting(
        direction=direction / np.linalg.norm(direction),
        key=key,
        ambient=_mix((0.05, 0.07, 0.14), (0.30, 0.36, 0.40), t),
        fog=_mix((0.01, 0.03, 0.07), (0.18, 0.38, 0.44), t),
        fog_density=0.35,
        background=_mix((0.005, 0.012, 0.03), (0.10, 0.22, 0.27), t),
        caustics=0.35 * t,
    )
