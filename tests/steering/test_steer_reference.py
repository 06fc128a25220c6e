"""The OO baseline of the benchmark computes the same step as the vectorised system."""

from __future__ import annotations

import numpy as np

from btstudio.sim import BUILTIN_SPECIES, Decoration, Sphere, Tank, World
from btstudio.steering import SteeringProfile, SteeringSystem, default_profiles
from btstudio.steering.profile import BehaviourEntry
from btstudio.steering.reference_oo import OOSimulation


def test_reference_and_vectorised_steps_agree() -> None:
    rng = np.random.default_rng(8)
    n = 12
    pos = np.column_stack(
        [rng.uniform(0.4, 0.8, n), rng.uniform(0.2, 0.4, n), rng.uniform(0.15, 0.3, n)]
    )
    heading = rng.normal(size=(n, 3))
    heading /= np.linalg.norm(heading, axis=1, keepdims=True)
    rock = Decoration("r", "rock", (Sphere((0.6, 0.28, 0.22), 0.03),))
    tetra = BUILTIN_SPECIES["neon_tetra"]
    school = default_profiles()["school"]
    # no wander jitter (the two use different random streams); everything else as shipped
    rows = tuple(
        BehaviourEntry.of("wander", weight=e.weight, accumulator=e.accumulator, rate=0.0)
        if e.type == "wander"
        else e
        for e in school.behaviours
    )
    profile = SteeringProfile("school", rows)

    def fresh() -> World:
        w = World.from_arrays(pos, heading * 0.1, tetra, tank=Tank(), decorations=[rock])
        w.fish.wander[:] = heading
        return w

    vec = fresh()
    system = SteeringSystem([profile])
    ref = OOSimulation(fresh(), profile)
    for _ in range(20):
        system.step(vec)
        ref.step()
    assert np.allclose(vec.fish.position, np.array(ref.positions()), atol=1e-12)
