"""Food pellets: dropped at a point, they sink, settle on the bottom and can be eaten.

Pellets live in growing arrays; a pellet's index never changes (eaten or decayed pellets
are only marked dead), so a fish can keep a pellet index as its target. Sinking follows a
simple drag model toward ``sink_speed`` with a little seeded sideways drift; pellets slide
off obstacle spheres and come to rest at the bottom (y = pellet radius), where they decay
after ``decay_s`` seconds. Each pellet holds ``nutrition`` units that :meth:`eat` removes.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.decoration import Obstacles
from btstudio.sim.tank import Tank
from btstudio.sim.vecmath import BoolArray, FloatArray, IntArray, einsum


class FoodPellets:
    """All food pellets of a world (see the module docstring)."""

    def __init__(
        self,
        radius: float = 0.002,
        sink_speed: float = 0.03,
        drift: float = 0.004,
        nutrition: float = 1.0,
        decay_s: float = 600.0,
    ) -> None:
        self.radius = radius
        self.sink_speed = sink_speed
        self.drift = drift
        self.default_nutrition = nutrition
        self.decay_s = decay_s
        self.position: FloatArray = np.zeros((0, 3))
        self.velocity: FloatArray = np.zeros((0, 3))
        self.nutrition: FloatArray = np.zeros(0)
        self.alive: BoolArray = np.zeros(0, dtype=bool)
        self.settled: BoolArray = np.zeros(0, dtype=bool)
        self.settled_time: FloatArray = np.zeros(0)

    def __len__(self) -> int:
        return int(self.alive.shape[0])

    @property
    def alive_count(self) -> int:
        return int(self.alive.sum())

    def alive_indices(self) -> IntArray:
        return np.flatnonzero(self.alive)

    def drop(
        self,
        point: FloatArray | list[float],
        count: int,
        rng: np.random.Generator,
        tank: Tank,
        spread: float = 0.01,
    ) -> IntArray:
        """Drop ``count`` pellets around ``point`` (clamped into the water); their indices."""
        if count <= 0:
            return np.zeros(0, dtype=np.int64)
        centre = np.asarray(point, dtype=float).reshape(3)
        pos = centre + rng.normal(0.0, spread, size=(count, 3))
        pos = tank.clamp_inside(pos, self.radius)
        start = len(self)
        self.position = np.vstack([self.position, pos])
        self.velocity = np.vstack([self.velocity, np.zeros((count, 3))])
        self.nutrition = np.concatenate([self.nutrition, np.full(count, self.default_nutrition)])
        self.alive = np.concatenate([self.alive, np.ones(count, dtype=bool)])
        self.settled = np.concatenate([self.settled, np.zeros(count, dtype=bool)])
        self.settled_time = np.concatenate([self.settled_time, np.zeros(count)])
        return np.arange(start, start + count, dtype=np.int64)

    def eat(self, index: int, amount: float = np.inf) -> float:
        """Remove up to ``amount`` nutrition from pellet ``index``; return what was eaten.

        A pellet that is dead (or out of range) yields 0; an emptied pellet dies.
        """
        if not 0 <= index < len(self) or not self.alive[index]:
            return 0.0
        eaten = float(min(amount, self.nutrition[index]))
        self.nutrition[index] -= eaten
        if self.nutrition[index] <= 1e-12:
            self.alive[index] = False
        return eaten

    def step(self, dt: float, tank: Tank, obstacles: Obstacles, rng: np.random.Generator) -> None:
        """Sink, drift, slide off obstacles, settle on the bottom, decay."""
        moving = np.flatnonzero(self.alive & ~self.settled)
        if moving.size:
            v = self.velocity[moving]
            target = np.zeros_like(v)
            target[:, 1] = -self.sink_speed
            v += (target - v) * min(1.0, dt / 0.5)
            v[:, [0, 2]] += rng.normal(0.0, self.drift, size=(moving.size, 2)) * dt
            p = self.position[moving] + v * dt
            if len(obstacles):
                diff = p[:, None, :] - obstacles.centres[None, :, :]
                dist = np.sqrt(einsum("ijk,ijk->ij", diff, diff))
                depth = obstacles.radii[None, :] + self.radius - dist
                hit = np.argmax(depth, axis=1)
                rows = np.flatnonzero(depth[np.arange(len(p)), hit] > 0)
                if rows.size:
                    d = diff[rows, hit[rows]]
                    n = d / np.maximum(dist[rows, hit[rows]], 1e-9)[:, None]
                    p[rows] += n * depth[rows, hit[rows]][:, None]
                    vn = einsum("ij,ij->i", v[rows], n)
                    v[rows] -= n * np.minimum(vn, 0.0)[:, None]
            p = tank.clamp_inside(p, self.radius)
            landed = p[:, 1] <= self.radius + 1e-9
            v[landed] = 0.0
            self.position[moving] = p
            self.velocity[moving] = v
            self.settled[moving[landed]] = True
        lying = self.alive & self.settled
        self.settled_time[lying] += dt
        self.alive &= ~(lying & (self.settled_time > self.decay_s))
