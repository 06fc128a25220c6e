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
    water_level: float = 1.0  # surface height as a fraction of the tank height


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
class FishGroup:
    """Fish of one species sharing a spine layout (joint count)."""

    species: int  # index into FrameInput.species
    fish: Array  # (n,) global fish indices
    joints: Array  # (n, J, 3), snout first
    frames: tuple[Array, Array, Array] | None = None  # per-segment forward/side/up (n, J-1, 3)
    fin_angles: Array | None = None  # (n, 4): pectoral L, pectoral R, dorsal, caudal (rad)


@dataclass
class FishFrame:
    """The pose of every fish this frame, grouped by species (joint counts may differ)."""

    groups: list[FishGroup] = field(default_factory=list)

    @property
    def count(self) -> int:
        return int(sum(len(g.fish) for g in self.groups))

    @property
    def species(self) -> Array:
        """Species index per global fish index (F,)."""
        out = np.zeros(self.count, int)
        for g in self.groups:
            out[g.fish] = g.species
        return out

    def heads(self) -> Array:
        """Snout position per fish (F, 3)."""
        out = np.zeros((self.count, 3))
        for g in self.groups:
            out[g.fish] = g.joints[:, 0]
        return out

    def joints_of(self, index: int) -> Array:
        """Joints (J, 3) of fish ``index``."""
        for g in self.groups:
            hit = np.nonzero(g.fish == index)[0]
            if len(hit):
                return g.joints[int(hit[0])]
        raise IndexError(index)

    @classmethod
    def single_group(
        cls, joints: Array, species: Array, fin_angles: Array | None = None
    ) -> FishFrame:
        """Group fish given as one (F, J, 3) array by species (for tools and tests)."""
        species = np.asarray(species, int)
        groups = []
        for s in np.unique(species):
            idx = np.nonzero(species == s)[0]
            groups.append(
                FishGroup(
                    int(s),
                    idx,
                    np.asarray(joints)[idx],
                    None,
                    None if fin_angles is None else np.asarray(fin_angles)[idx],
                )
            )
        return cls(groups)


@dataclass
class FrameInput:
    """One frame of the aquarium: scene, fish, food, light, and what the overlays show."""

    time: float = 0.0
    tank: TankView = field(default_factory=TankView)
    decorations: list[Decoration] = field(default_factory=list)
    rest_places: list[RestPlace] = field(default_factory=list)
    species: list[SpeciesLook] = field(default_factory=list)
    fish: FishFrame = field(default_factory=FishFrame)
    food: Array = field(default_factory=lambda: np.zeros((0, 3)))
    food_kind: Array = field(default_factory=lambda: np.zeros(0, dtype=np.int64))  # 0 flake
    light: float = 1.0  # 0 = night, 1 = full day
    overlays: OverlayData | None = None
    selected: int | None = None
    taps: Array = field(default_factory=lambda: np.zeros((0, 4)))  # recent taps: x, y, z, age s
