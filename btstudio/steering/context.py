"""What a steering behaviour sees in one step: the world's arrays plus the radar scan.

Built once per step by :class:`~btstudio.steering.system.SteeringSystem`. Behaviours
receive the context, the indices ``idx`` of the fish they run for and their profile
entry, and return one force row per index. ``idx`` is always sorted ascending (groups
come from a stable sort, subsets keep order), so ``len(idx) == n`` means every fish.
The neighbour geometry (offsets, distances, view cosines, neighbour headings) is
computed once per step for all fish and shared by every flocking behaviour.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from btstudio.sim.radar import NeighbourScan, padded
from btstudio.sim.vecmath import FloatArray, IntArray, einsum
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug


@dataclass
class SteerContext:
    """Per-step view of the world for the behaviours."""

    world: World
    position: FloatArray
    velocity: FloatArray
    forward: FloatArray
    speed: FloatArray
    max_speed: FloatArray  # effective: species max speed x speed factor
    max_force: FloatArray
    radius: FloatArray
    scan: NeighbourScan | None
    obstacle_index: IntArray  # (n, k) candidate spheres, sentinel = len(obstacles)
    debug: StepDebug | None = None
    _pos_pad: FloatArray | None = None
    _fwd_pad: FloatArray | None = None
    _geometry: tuple[IntArray, FloatArray, FloatArray, FloatArray] | None = None
    _nb_forward: FloatArray | None = None
    _nb_kin: np.ndarray | None = None

    @classmethod
    def build(
        cls,
        world: World,
        scan: NeighbourScan | None,
        obstacle_index: IntArray,
        debug: StepDebug | None,
    ) -> SteerContext:
        f = world.fish
        speed = np.sqrt(einsum("ij,ij->i", f.velocity, f.velocity))
        return cls(
            world,
            f.position,
            f.velocity,
            f.forward,
            speed,
            world.max_speed_now(),
            f.max_force,
            f.radius,
            scan,
            obstacle_index,
            debug,
        )

    @property
    def n(self) -> int:
        return int(self.position.shape[0])

    def padded_position(self) -> FloatArray:
        if self._pos_pad is None:
            self._pos_pad = padded(self.position, 0.0)
        return self._pos_pad

    def padded_forward(self) -> FloatArray:
        if self._fwd_pad is None:
            self._fwd_pad = padded(self.forward, 0.0)
        return self._fwd_pad

    def rows(self, values: np.ndarray, idx: IntArray) -> np.ndarray:
        """``values[idx]``, without a copy when ``idx`` is every fish."""
        return values if len(idx) == self.n else values[idx]

    def neighbour_geometry(
        self, idx: IntArray
    ) -> tuple[IntArray, FloatArray, FloatArray, FloatArray]:
        """``(index, offset, distance, cos_view)`` of the radar neighbours of fish ``idx``.

        ``offset[i, j] = p_k - p_i``; ``cos_view`` is the cosine between fish i's heading
        and that offset (0 for missing neighbours, whose distance is ``inf``).
        """
        if self.scan is None:
            m = len(idx)
            return (
                np.zeros((m, 0), dtype=np.int64),
                np.zeros((m, 0, 3)),
                np.zeros((m, 0)),
                np.zeros((m, 0)),
            )
        if self._geometry is None:
            nb = self.scan.index
            dist = self.scan.distance
            offset = np.take(self.padded_position(), nb, axis=0) - self.position[:, None, :]
            f = self.forward
            ahead = (
                offset[..., 0] * f[:, 0, None]
                + offset[..., 1] * f[:, 1, None]
                + offset[..., 2] * f[:, 2, None]
            )
            cos_view = ahead / np.maximum(dist, 1e-12)
            self._geometry = (nb, offset, dist, cos_view)
        nb, offset, dist, cos_view = self._geometry
        if len(idx) == self.n:
            return nb, offset, dist, cos_view
        return nb[idx], offset[idx], dist[idx], cos_view[idx]

    def neighbour_forward(self, idx: IntArray) -> FloatArray:
        """Headings of the radar neighbours of fish ``idx``, shape ``(m, k, 3)``."""
        if self._nb_forward is None:
            nb, _, _, _ = self.neighbour_geometry(np.arange(self.n))
            self._nb_forward = np.take(self.padded_forward(), nb, axis=0)
        return self._nb_forward if len(idx) == self.n else self._nb_forward[idx]

    def neighbour_same_species(self, idx: IntArray) -> np.ndarray:
        """True where a radar neighbour of fish ``idx`` is of the fish's own species."""
        if self._nb_kin is None:
            nb, _, _, _ = self.neighbour_geometry(np.arange(self.n))
            species = self.world.fish.species
            padded_species = np.concatenate([species, [-1]])
            self._nb_kin = np.take(padded_species, nb) == species[:, None]
        return self._nb_kin if len(idx) == self.n else self._nb_kin[idx]
