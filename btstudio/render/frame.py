"""What the renderer needs to draw one frame, as plain arrays (no sim/anim/engine types).

:mod:`btstudio.render.from_session` fills these from the real simulation objects; tests
and tools may fill them by hand. Units are metres and seconds, y up, 0 = tank bottom.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from btstudio.render.fish_shape import FishShape
from btstudio.render.overlay_data import OverlayData

Array = np.ndarray


@dataclass(frozen=True)
class TankView:
    """The tank box [0, size]; ``front_sign`` +1 puts the front glass at z = depth."""

    size: tuple[float, float, float] = (1.2, 0.5, 0.45)
    front_sign: float = 1.0
    sand_depth: float = 0.035  # mean sand height above the glass bottom
    water_level: float = 0.97  # surface height as a fraction of the tank height


@dataclass(frozen=True)
class Decoration:
    """A decoration object made of spheres (as the simulation's obstacles are)."""

    id: str
    kind: str  # rock | root | plant | wood | any other (drawn as stone)
    centres: Array  # (K, 3)
    radii: Array  # (K,)


@dataclass(frozen=True)
class RestPlace:
    """A place where fish rest (shown on demand)."""

    id: str
    kind: str
    position: Array  # (3,)
    radius: float


@dataclass(frozen=True)
class SpeciesLook:
    """A species' name and appearance."""

    name: str
    shape: FishShape


@dataclass
class FishFrame:
    """The pose of every fish this frame."""

    joints: Array  # (F, J, 3), snout first
    species: Array  # (F,) index into FrameInput.species
    frames: tuple[Array, Array, Array] | None = None  # per-segment forward/side/up (F, J-1, 3)
    fin_angles: Array | None = None  # (F, 4): pectoral L, pectoral R, dorsal, caudal (rad)

    @property
    def count(self) -> int:
        return int(self.joints.shape[0])

    @classmethod
    def empty(cls, joint_count: int = 8) -> FishFrame:
        return cls(np.zeros((0, joint_count, 3)), np.zeros(0, int))


@dataclass
class FrameInput:
    """One frame of the aquarium: scene, fish, food, light, and what the overlays show."""

    time: float = 0.0
    tank: TankView = field(default_factory=TankView)
    decorations: list[Decoration] = field(default_factory=list)
    rest_places: list[RestPlace] = field(default_factory=list)
    species: list[SpeciesLook] = field(default_factory=list)
    fish: FishFrame = field(default_factory=FishFrame.empty)
    food: Array = field(default_factory=lambda: np.zeros((0, 3)))
    light: float = 1.0  # 0 = night, 1 = full day
    overlays: OverlayData | None = None
    selected: int | None = None
