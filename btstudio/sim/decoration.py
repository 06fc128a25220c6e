"""Decoration and rest places: obstacles made of spheres, tagged by kind and id.

Every obstacle is a set of spheres. A rock is usually one to three large spheres, a root
a chain of small ones, a plant clump a column of spheres from the bottom up. The
simulation only sees the flat sphere arrays of :class:`Obstacles` (``centres``,
``radii``, and ``owner``: the index of the decoration each sphere belongs to); the
renderer reads :attr:`Decoration.kind` and :attr:`Decoration.id` to pick meshes.

Rest places are points with a radius where fish of a species like to rest; the fish
layer chooses them by :attr:`RestPlace.kind`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np

from btstudio.sim.vecmath import FloatArray, IntArray, einsum

DECORATION_KINDS = ("rock", "root", "plant", "ornament")
REST_KINDS = ("bottom", "plants", "crevice", "shade", "surface", "stone")


@dataclass(frozen=True)
class Sphere:
    """One sphere of an obstacle: centre ``(x, y, z)`` in metres and radius."""

    centre: tuple[float, float, float]
    radius: float


@dataclass(frozen=True)
class Decoration:
    """A decoration object (rock, root, plant clump, ornament) made of spheres."""

    id: str
    kind: str
    spheres: tuple[Sphere, ...]


@dataclass(frozen=True)
class RestPlace:
    """A place to rest: ``kind`` is one of :data:`REST_KINDS`."""

    id: str
    kind: str
    position: tuple[float, float, float]
    radius: float = 0.05


@dataclass
class Obstacles:
    """All obstacle spheres as flat arrays, built once from the decorations."""

    centres: FloatArray = field(default_factory=lambda: np.zeros((0, 3)))
    radii: FloatArray = field(default_factory=lambda: np.zeros(0))
    owner: IntArray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    decorations: tuple[Decoration, ...] = ()

    @classmethod
    def from_decorations(cls, decorations: Sequence[Decoration]) -> Obstacles:
        centres: list[tuple[float, float, float]] = []
        radii: list[float] = []
        owner: list[int] = []
        for index, deco in enumerate(decorations):
            for sphere in deco.spheres:
                centres.append(sphere.centre)
                radii.append(sphere.radius)
                owner.append(index)
        return cls(
            np.array(centres, dtype=float).reshape(-1, 3),
            np.array(radii, dtype=float),
            np.array(owner, dtype=np.int64),
            tuple(decorations),
        )

    def __len__(self) -> int:
        return int(self.radii.shape[0])

    @property
    def max_radius(self) -> float:
        return float(self.radii.max()) if len(self) else 0.0

    def penetration(self, positions: FloatArray, radii: FloatArray) -> FloatArray:
        """Deepest overlap (m) of each fish's body with any sphere; 0 when clear.

        Dense over fish x spheres; meant for checks and tests, not the per-step path
        (the radar finds candidate spheres with a spatial index).
        """
        if not len(self) or not len(positions):
            return np.zeros(len(positions))
        diff = positions[:, None, :] - self.centres[None, :, :]
        dist = np.sqrt(einsum("ijk,ijk->ij", diff, diff))
        overlap = self.radii[None, :] + radii[:, None] - dist
        return np.maximum(overlap.max(axis=1), 0.0)
