"""Steering intents: what each fish wants this step, written by behaviour-tree leaves.

The fish layer's actions write here; steering reads it. One row per fish:

* ``profile`` - index of the steering profile the fish swims under (into the
  steering system's profile list; see ``btstudio.steering.system``);
* ``seek_target`` / ``flee_target`` - points in the tank frame, NaN rows = no target;
* ``pursue_index`` / ``evade_index`` - index of a target fish, -1 = none;
* ``speed_factor`` - multiplier on the fish's max speed (1 = normal, <1 dawdle, >1 dash);
  drag follows it, so terminal speed under max force is ``max_speed * speed_factor``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from btstudio.sim.vecmath import BoolArray, FloatArray, IntArray


@dataclass
class Intents:
    """Per-fish intent arrays (see the module docstring)."""

    profile: IntArray
    seek_target: FloatArray
    flee_target: FloatArray
    pursue_index: IntArray
    evade_index: IntArray
    speed_factor: FloatArray

    @classmethod
    def empty(cls, n: int, profile: IntArray | None = None) -> Intents:
        return cls(
            profile=np.zeros(n, dtype=np.int64) if profile is None else np.asarray(profile),
            seek_target=np.full((n, 3), np.nan),
            flee_target=np.full((n, 3), np.nan),
            pursue_index=np.full(n, -1, dtype=np.int64),
            evade_index=np.full(n, -1, dtype=np.int64),
            speed_factor=np.ones(n),
        )

    def has_seek(self) -> BoolArray:
        return ~np.isnan(self.seek_target[:, 0])

    def has_flee(self) -> BoolArray:
        return ~np.isnan(self.flee_target[:, 0])

    def copy(self) -> Intents:
        return Intents(**{k: np.array(v, copy=True) for k, v in vars(self).items()})
