"""The session step's phases, the steering-only option, and the time-of-day control."""

from __future__ import annotations

import numpy as np
import pytest
from scenarios import SPECIES, build_session

from btstudio.engine.session import Session
from btstudio.fish.species import species_physics
from btstudio.sim.world import World
from btstudio.steering.defaults import assign_default_profiles, default_profiles
from btstudio.steering.system import SteeringSystem

POP = [("neon_tetra", 6), ("kuhli_loach", 3)]


def _state(s: Session) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    return s.world.fish.position.copy(), s.world.fish.velocity.copy(), s.fish_world.needs.hunger


def test_driving_the_phases_by_hand_is_the_plain_step() -> None:
    plain, phased = build_session(POP, seed=3), build_session(POP, seed=3)
    for _ in range(12):
        plain.step()
        step = phased.start_step()
        ticked = []
        while (slot := step.next_tree) is not None:
            ticked.append(slot.name)
            step.tree_ticked(slot.tick(phased.world.dt))
        step.finish()
        assert ticked == list(phased.trees)
    for a, b in zip(_state(plain), _state(phased), strict=True):
        np.testing.assert_array_equal(a, b)
    assert plain.stats.branch_ticks == phased.stats.branch_ticks


def test_a_step_finishes_only_once_every_tree_ticked() -> None:
    s = build_session(POP, seed=1)
    step = s.start_step()
    with pytest.raises(RuntimeError, match="tree 'community_fish' has not ticked"):
        step.finish()
    step.tree_ticked(step.next_tree.tick(s.world.dt))  # type: ignore[union-attr]
    with pytest.raises(RuntimeError, match="every tree of this step has ticked"):
        step.tree_ticked(step.next_tree)  # type: ignore[arg-type]
    step.finish()
    with pytest.raises(RuntimeError, match="finished already"):
        step.finish()
    assert s.tick == 1


def test_steering_only_is_the_plain_steering_run() -> None:
    s = build_session(POP, seed=5, steering_only=True)
    assert s.trees == {} and s.steering_only
    physics = {name: species_physics(sp) for name, sp in SPECIES.items()}
    world = World.from_aquarium(s.aquarium, 5, None, physics)
    system = SteeringSystem(default_profiles())
    assign_default_profiles(world, system)
    for _ in range(40):
        s.step()
        system.step(world)
    np.testing.assert_array_equal(s.world.fish.position, world.fish.position)
    np.testing.assert_array_equal(s.world.fish.velocity, world.fish.velocity)
    assert s.world.rng.integers(1 << 30) == world.rng.integers(1 << 30)


def test_set_time_of_day_moves_the_clock_not_the_time() -> None:
    s = build_session(POP, seed=0, hour=12.0)
    s.run(2.0)
    t = s.time
    s.set_time_of_day(23.5)
    assert s.time == t and s.world.clock.hour == pytest.approx(23.5)
    assert s.world.clock.light < 0.2
    s.set_time_of_day(12.0)
    assert s.world.clock.light == pytest.approx(1.0)
