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

    def accumulator_block(self, names: tuple[str, ...]) -> tuple[FloatArray, list[int]]:
        """The accumulators of ``names`` as one ``(len(names), n, 3)`` array, and the
        rows of the names ``steer_acc`` does not hold yet.

        The ``steer_acc`` arrays of those names are rows of the block (views), so both
        are the same data; the block is found again through them (no extra attribute,
        so snapshots and state hashes see exactly ``steer_acc``). The rows of missing
        names are stale or zero: a caller treats them as zero (a new accumulator) and
        gives them out with :meth:`adopt_accumulators` once computed. Arrays put into
        ``steer_acc`` from outside (a restored snapshot, a copy) are taken over by a
        rebuild.
        """
        acc = self.steer_acc
        block: FloatArray | None = None
        missing: list[int] = []
        for s, name in enumerate(names):
            value = acc.get(name)
            if value is None:
                missing.append(s)
            elif block is None:
                block = value.base if isinstance(value.base, np.ndarray) else None
                if block is None or block.shape != (len(names), self.n, 3):
                    block = None
                    break
            elif value.base is not block:
                block = None
                break
        if block is None:
            block = np.zeros((len(names), self.n, 3))
            missing = []
            for s, name in enumerate(names):
                if name in acc:
                    block[s] = acc[name]
                    acc[name] = block[s]  # same key: the dict keeps its order
                else:
                    missing.append(s)
        return block, missing

    def adopt_accumulators(self, block: FloatArray, names: tuple[str, ...], new: list[str]) -> None:
        """Give the names ``new`` (of the block's ``names``) their ``steer_acc`` rows, in
        the order given (the order a dict of accumulators created on first use has)."""
        for name in new:
            if name not in self.steer_acc:
                self.steer_acc[name] = block[names.index(name)]

    def copy(self) -> FishState:
        """A deep copy (for snapshots and determinism checks)."""
        fields: dict[str, Any] = {
            k: np.array(v, copy=True) for k, v in vars(self).items() if k != "steer_acc"
        }
        out = FishState(**fields)
        out.steer_acc = {k: v.copy() for k, v in self.steer_acc.items()}
        return out
