"""The steering system keeps each fish's profile, the profiles in use and the neighbour
filters from step to step; a changed profile intent (a new array or a write into the
old one) or new profile tables make them again, so the forces are those of a fresh
system."""

from __future__ import annotations

import numpy as np
from steer_support import world

from btstudio.sim import World
from btstudio.steering.defaults import default_profiles
from btstudio.steering.system import SteeringSystem


def _school(seed: int) -> World:
    rng = np.random.default_rng(seed)
    return world(rng.uniform(0.2, 0.5, (30, 3)), rng.normal(0.0, 0.05, (30, 3)), seed=seed)


def _forces_fresh(w: World, system: SteeringSystem) -> np.ndarray:
    """The forces of a new system with the same profiles, on a copy of the world's fish
    and generator (nothing cached)."""
    fresh = SteeringSystem(system.profiles)
    fish, state = w.fish.copy(), w.rng.bit_generator.state
    out = fresh.forces(w)[0]
    w.fish, w.rng.bit_generator.state = fish, state
    return out


def test_forces_follow_every_change_of_profile_intent() -> None:
    w = _school(7)
    system = SteeringSystem(default_profiles())
    names = system.names()
    w.intents.profile[:] = system.index_of("school")
    system.forces(w)
    changes = [
        lambda: w.intents.profile.__setitem__(slice(0, 10), system.index_of(names[-1])),
        lambda: setattr(w.intents, "profile", np.full(30, system.index_of(names[1]))),
        lambda: w.intents.profile.__setitem__(5, 999),  # out of range: profile 0
    ]
    for change in changes:
        change()
        expected = _forces_fresh(w, system)
        got = system.forces(w)[0]
        np.testing.assert_array_equal(got, expected)
        profile_of, used, _ = system._profiles_of(w, system.tables())
        np.testing.assert_array_equal(profile_of, system.profile_indices(w))
        assert used == sorted(set(system.profile_indices(w).tolist()))
