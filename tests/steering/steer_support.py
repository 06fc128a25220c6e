"""Shared helpers for steering tests: hand-built worlds and contexts."""

from __future__ import annotations

import numpy as np

from btstudio.sim import Decoration, SpeciesPhysics, Sphere, Tank, World
from btstudio.sim.radar import Radar
from btstudio.steering.context import SteerContext
from btstudio.steering.debug import StepDebug
from btstudio.steering.profile import BehaviourEntry

FISH = SpeciesPhysics(
    "test_fish",
    body_length=0.04,
    radius=0.007,
    mass=0.001,
    max_speed=0.2,
    max_force=0.002,
    band_low=0.4,
    band_high=0.8,
)
MF = FISH.max_force
VMAX = FISH.max_speed


def world(positions, velocities=None, spheres=(), tank=None, seed=0) -> World:
    decos = [
        Decoration(f"s{i}", "rock", (Sphere(tuple(c), r),)) for i, (c, r) in enumerate(spheres)
    ]
    return World.from_arrays(
        positions, velocities, FISH, tank=tank or Tank(), decorations=decos, seed=seed
    )


def context(w: World, radius: float = 0.0, debug: bool = True, reach: float = 1.0) -> SteerContext:
    radar = Radar(max_neighbours=8)
    scan = radar.neighbours(w.fish.position, radius) if radius > 0 else None
    if len(w.obstacles):
        obstacle_index, _ = radar.obstacles_near(w.fish.position, w.obstacles, reach)
    else:
        obstacle_index = np.zeros((w.fish.n, 0), dtype=np.int64)
    return SteerContext.build(w, scan, obstacle_index, StepDebug.empty(w.fish.n) if debug else None)


def run(fn, w: World, entry: BehaviourEntry, radius: float = 0.0) -> np.ndarray:
    ctx = context(w, radius)
    return fn(ctx, np.arange(w.fish.n), entry)
