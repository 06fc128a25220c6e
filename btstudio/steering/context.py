"""What a steering behaviour sees in one step: the world's arrays plus the radar scan.

Built once per step by :class:`~btstudio.steering.system.SteeringSystem`. Behaviours
receive the context, the indices ``idx`` of the fish they run for and their profile
entry, and return one force row per index. Padded copies (one extra row) let them
gather neighbour rows with the radar's sentinel index.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from btstudio.sim.radar import NeighbourScan, padded
from btstudio.sim.vecmath import FloatArray, IntArray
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

    @classmethod
    def build(cls, world: World, scan: NeighbourScan | None, obstacle_index: IntArray,
              debug: StepDebug | None) -> SteerContext:
        f = world.fish
        speed = np.sqrt(np.einsum("ij,ij->i", f.velocity, f.velocity))
        return cls(world, f.position, f.velocity, f.forward, speed, world.max_speed_now(),
                   f.max_force, f.radius, scan, obstacle_index, debug)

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
