"""The vectorised numpy steering pass, kept as the compiled kernels' test oracle.

This is how :meth:`SteeringSystem.forces` computed the forces before the compiled
kernels (:mod:`btstudio.steering.kernels`): fish grouped by profile and behaviour, each
group evaluated with array expressions (:mod:`btstudio.steering.behaviours`,
:mod:`btstudio.steering.combiners`). The kernels must agree with it bit for bit
(``tests/steering/test_steer_kernels.py``); it draws the same random numbers in the
same order, so both can run side by side on copies of a world.
"""

from __future__ import annotations

import numpy as np

from btstudio.sim.vecmath import FloatArray
from btstudio.sim.world import World
from btstudio.steering.combiners import combine_profiles
from btstudio.steering.context import SteerContext
from btstudio.steering.debug import StepDebug
from btstudio.steering.system import SteeringSystem


def numpy_forces(
    system: SteeringSystem, world: World, debug: bool = False
) -> tuple[FloatArray, StepDebug | None]:
    """:meth:`SteeringSystem.forces` computed by the vectorised numpy path."""
    n = world.fish.n
    record = StepDebug.empty(n) if debug else None
    out = np.zeros((n, 3))
    if n == 0:
        return out, record
    profile_of = system.profile_indices(world)
    used = np.unique(profile_of).tolist()
    radius = system.neighbour_radius(used)
    # every fish within the radius, nearest first: the behaviours filter, then cap
    scan = system.radar.neighbours(world.fish.position, radius, n - 1) if radius > 0 else None
    obstacle_index = system.obstacle_candidates(world, used)
    ctx = SteerContext.build(world, scan, obstacle_index, record)
    out[:] = combine_profiles(ctx, np.arange(n), profile_of, system.profiles)
    if record is not None:
        record.combined = out.copy()
        record.profile = profile_of.copy()
        record.corner_turn = world.fish.corner_turn.copy()
    return out, record


def numpy_step(system: SteeringSystem, world: World, debug: bool = False) -> StepDebug | None:
    """:meth:`SteeringSystem.step` with the numpy forces and the former integration."""
    force, record = numpy_forces(system, world, debug)
    world.integrate_numpy(force)
    world.advance()
    return record
