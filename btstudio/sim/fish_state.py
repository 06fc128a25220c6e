"""Fish state as a structure of arrays: one row per fish, read by every layer.

All vectors are in the tank frame of :mod:`btstudio.sim.tank` (metres, y up, front glass
at z = depth). ``forward`` is the unit heading (the fish faces its velocity; it keeps its
last heading when it stops). ``provenance`` is the position provenance vector
``prov_k = a * D + (1 - a) * prov_(k-1)`` of the latest displacements ``D``: it points
the way the fish has been going lately (thesis 5.5.2.1). ``wander`` is the point on the
unit wander sphere of each fish. ``corner_turn`` is the corner-escape decision
(+1 turn left / counter-clockwise seen from above, -1 right, 0 none), kept until the turn
is done. Per-behaviour force accumulators live in ``steer_acc[behaviour_slot]``; the
compiled steering pass sees them as one ``(slots, n, 3)`` block
(:meth:`FishState.accumulator_block`) whose rows *are* the ``steer_acc`` arrays.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from btstudio.sim.species_params import SpeciesPhysics
from btstudio.sim.vecmath import FloatArray, IntArray, einsum


@dataclass
class FishState:
    """Per-fish arrays; ``n`` fish, indices are stable for the life of a world."""

    position: FloatArray
    velocity: FloatArray
    forward: FloatArray
    mass: FloatArray
    max_speed: FloatArray
    max_force: FloatArray
    radius: FloatArray
    body_length: FloatArray
    species: IntArray  # index into World.species
    band_low: FloatArray  # comfort band, fraction of tank height
    band_high: FloatArray
    provenance: FloatArray
    wander: FloatArray
    corner_turn: IntArray
    steer_acc: dict[str, FloatArray] = field(default_factory=dict)
    _block: FloatArray | None = field(default=None, init=False, repr=False, compare=False)
    _block_names: tuple[str, ...] = field(default=(), init=False, repr=False, compare=False)

    @property
    def n(self) -> int:
        return int(self.position.shape[0])

    @property
    def speed(self) -> FloatArray:
        return np.sqrt(einsum("ij,ij->i", self.velocity, self.velocity))

    @classmethod
    def create(
        cls,
        species_index: IntArray,
        species: list[SpeciesPhysics],
        position: FloatArray,
        velocity: FloatArray,
        wander: FloatArray,
    ) -> FishState:
        """Fish of the given species (by index into ``species``) at ``position``."""
        idx = np.asarray(species_index, dtype=np.int64)

        def col(name: str) -> FloatArray:
            table = np.array([getattr(s, name) for s in species], dtype=float)
            return table[idx] if len(species) else np.zeros(len(idx))

        speed = np.sqrt(einsum("ij,ij->i", velocity, velocity))
        forward = np.where(
            speed[:, None] > 1e-9, velocity / np.maximum(speed, 1e-9)[:, None], [1.0, 0.0, 0.0]
        )
        n = len(idx)
        return cls(
            position=np.array(position, dtype=float),
            velocity=np.array(velocity, dtype=float),
            forward=forward,
            mass=col("mass"),
            max_speed=col("max_speed"),
            max_force=col("max_force"),
            radius=col("radius"),
            body_length=col("body_length"),
            species=idx,
            band_low=col("band_low"),
            band_high=col("band_high"),
            provenance=forward * 1e-3,
            wander=np.array(wander, dtype=float),
            corner_turn=np.zeros(n, dtype=np.int64),
        )

    def accumulator(self, slot: str) -> FloatArray:
        """The force accumulator array of behaviour ``slot`` (created as zeros)."""
        acc = self.steer_acc.get(slot)
        if acc is None:
            acc = np.zeros((self.n, 3))
            self.steer_acc[slot] = acc
        return acc

    def accumulator_block(self, names: tuple[str, ...]) -> FloatArray:
        """The accumulators of ``names`` as one ``(len(names), n, 3)`` array.

        Built once (from the existing arrays, zeros for missing ones); afterwards
        ``steer_acc[name]`` is the block's row, so both views stay the same data. A
        ``steer_acc`` entry replaced from outside is picked up by a rebuild.
        """
        block = self._block
        if block is not None and self._block_names == names:
            acc = self.steer_acc
            if all(acc.get(k) is not None and acc[k].base is block for k in names):
                return block
        block = np.zeros((len(names), self.n, 3))
        for s, name in enumerate(names):
            old = self.steer_acc.get(name)
            if old is not None:
                block[s] = old
            self.steer_acc[name] = block[s]
        self._block, self._block_names = block, names
        return block

    def copy(self) -> FishState:
        """A deep copy (for snapshots and determinism checks)."""
        fields: dict[str, Any] = {
            k: np.array(v, copy=True)
            for k, v in vars(self).items()
            if k not in ("steer_acc", "_block", "_block_names")
        }
        out = FishState(**fields)
        out.steer_acc = {k: v.copy() for k, v in self.steer_acc.items()}
        return out
