"""The compiled steering pass equals the vectorised numpy path (the oracle), step by step.

Each step the kernel world is copied, the numpy path computes the same step on the copy,
and forces, accumulators, wander points, corner turns, the debug record and the random
generator's position must agree; then the kernel world moves on with its own forces, so
the runs cover long trajectories (walls, corners, schools forming and breaking up).
"""

from __future__ import annotations

import copy
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

from btstudio.bench.bench_sim import bench_world
from btstudio.sim import BUILTIN_SPECIES, Tank, World
from btstudio.steering import SteeringProfile, SteeringSystem, default_profiles
from btstudio.steering.numpy_path import numpy_forces
from btstudio.steering.profile import BehaviourEntry

E = BehaviourEntry.of
TOL = {"rtol": 1e-9, "atol": 1e-15}


def every_profile() -> list[SteeringProfile]:
    """The built-in profiles plus dithering / weighted-sum variants and the rest of the
    catalogue (swarming, balance, per-entry bands, mixed accumulators, no corner escape)."""
    base = list(default_profiles().values())
    out = base + [replace(p, name=p.name + "_d", combiner="dithering") for p in base[:4]]
    out += [replace(p, name=p.name + "_w", combiner="weighted_sum") for p in base[4:8]]
    out.append(
        SteeringProfile(
            "swarm",
            (
                E("containment", corner_zone=0.3),
                E("swarming"),
                E("wander", accumulator=1.0, provenance_bias=0.4),
                E("balance"),
            ),
            max_force=1.5,
        )
    )
    out.append(
        SteeringProfile(
            "swarm_d",
            (
                E("swarming", probability=0.5, fov_deg=200.0, same_species=False),
                E("level", probability=0.7, band_low=0.1, band_high=0.3),
                E("wander", accumulator=1.0, probability=0.3),
                E("containment", corner_escape=False, accumulator=1.0),
            ),
            combiner="dithering",
        )
    )
    return out


def random_world(n: int, seed: int, profiles: list[SteeringProfile]) -> World:
    w = bench_world(n, seed)
    rng = np.random.default_rng(seed + 100)
    w.intents.profile[:] = rng.integers(0, len(profiles), n)
    w.intents.seek_target[:] = rng.random((n, 3)) * w.tank.size
    w.intents.seek_target[rng.random(n) < 0.2] = np.nan
    w.intents.flee_target[: n // 2] = rng.random((n // 2, 3)) * w.tank.size
    w.intents.pursue_index[:] = rng.integers(-1, n, n)
    w.intents.evade_index[:] = rng.integers(-1, n, n)
    w.intents.speed_factor[:] = rng.uniform(0.5, 2.0, n)
    w.fish.species[: n // 3] = 1  # a second "species" for same_species filtering
    return w


def check_step(system: SteeringSystem, world: World, debug: bool) -> np.ndarray:
    """One step of both paths from the same state; asserts they agree; the kernel force."""
    twin, twin_system = copy.deepcopy(world), copy.deepcopy(system)
    force, record = system.forces(world, debug)
    expect, expect_record = numpy_forces(twin_system, twin, debug)
    assert_allclose(force, expect, **TOL)
    fa, fb = world.fish, twin.fish
    for name in expect_record.forces if expect_record else ():
        assert record is not None
        assert_allclose(record.forces[name], expect_record.forces[name], **TOL)
        assert_array_equal(record.computed[name], expect_record.computed[name])
    if record is not None and expect_record is not None:
        assert set(record.forces) == set(expect_record.forces)
        assert set(record.radar_radius) == set(expect_record.radar_radius)
        for name in expect_record.radar_radius:
            assert_array_equal(record.neighbour_count[name], expect_record.neighbour_count[name])
            assert_array_equal(record.radar_radius[name], expect_record.radar_radius[name])
        for key in ("feeler_tip", "feeler_penetration", "avoidance_length", "combined"):
            assert_allclose(getattr(record, key), getattr(expect_record, key), **TOL)
        assert_array_equal(record.avoidance_threat, expect_record.avoidance_threat)
        assert_array_equal(record.corner_turn, expect_record.corner_turn)
    for name, acc in fb.steer_acc.items():
        assert_allclose(fa.steer_acc[name], acc, **TOL)
    assert_allclose(fa.wander, fb.wander, **TOL)
    assert_array_equal(fa.corner_turn, fb.corner_turn)
    assert world.rng.bit_generator.state == twin.rng.bit_generator.state
    return force


@pytest.mark.parametrize(("n", "steps"), [(60, 240), (350, 25)])
def test_kernel_equals_numpy_path_over_long_mixed_runs(n: int, steps: int) -> None:
    profiles = every_profile()
    system = SteeringSystem(profiles)
    world = random_world(n, 7, profiles)
    for k in range(steps):
        force = check_step(system, world, debug=k % 5 == 0)
        world.integrate(force)
        world.advance()
    assert np.isfinite(world.fish.position).all()


def test_edges_one_fish_no_neighbours_glass_corners_zero_speed() -> None:
    profiles = every_profile()
    tank = Tank()
    size = tank.size
    r = BUILTIN_SPECIES["neon_tetra"].radius
    corner = [r, 0.5 * size[1], r]
    glass = [0.5 * size[0], 0.5 * size[1], size[2] - r]
    for positions, velocity in [
        ([[0.6, 0.25, 0.2]], [[0.0, 0.0, 0.0]]),  # one fish, at rest
        ([corner, glass], [[-0.05, 0.0, -0.05], [0.0, 0.0, 0.08]]),  # corner and glass
        ([[0.1, 0.1, 0.1], [1.1, 0.4, 0.35]], [[0.0, 0.0, 0.0]] * 2),  # far apart
        ([[0.5, 0.25, 0.2]] * 3, [[0.0, 0.0, 0.0]] * 3),  # coincident, zero speed
    ]:
        for p in range(len(profiles)):
            w = World.from_arrays(positions, velocity, tank=tank, seed=p)
            w.intents.profile[:] = p
            w.intents.seek_target[:] = [0.6, 0.2, 0.2]
            w.intents.pursue_index[:] = len(positions) - 1
            system = SteeringSystem(profiles)
            for k in range(12):
                force = check_step(system, w, debug=k % 2 == 0)
                w.integrate(force)
                w.advance()


def test_no_fish_and_no_obstacles() -> None:
    system = SteeringSystem(every_profile())
    empty = World.from_arrays(np.zeros((0, 3)))
    force, record = system.forces(empty, debug=True)
    assert force.shape == (0, 3) and record is not None and record.n == 0
    w = World.from_arrays([[0.3, 0.2, 0.2], [0.32, 0.2, 0.2]], [[0.05, 0, 0], [0, 0, 0.05]])
    for k in range(20):
        w.integrate(check_step(system, w, debug=k % 3 == 0))
        w.advance()


def test_row_force_and_budget_cut_in_the_debug_record() -> None:
    # a fish pressed into the glass: containment (row 0) spends the whole budget
    system = SteeringSystem(default_profiles())
    size = Tank().size
    w = World.from_arrays(
        [[0.6, 0.25, size[2] - 0.004], [0.6, 0.25, 0.2]], [[0.0, 0.0, 0.1], [0.05, 0.0, 0.0]]
    )
    w.intents.profile[:] = system.index_of("school")
    _, record = system.forces(w, debug=True)
    assert record is not None
    depth = len(default_profiles()["school"].behaviours)
    assert record.row_force.shape == (2, depth)
    # fish 0: row 0 shortened, the rest never computed; all cut
    assert record.row_cut[0].all()
    assert record.row_force[0, 0] > 0 and np.isnan(record.row_force[0, 1:]).all()
    # fish 1 in open water: every row computed, none cut
    assert not record.row_cut[1].any() and np.isfinite(record.row_force[1]).all()
    acc = record.forces["containment"][1] * default_profiles()["school"].behaviours[0].weight
    assert record.row_force[1, 0] == pytest.approx(float(np.linalg.norm(acc)), rel=1e-12)


def test_integration_kernel_equals_the_array_expression() -> None:
    rng = np.random.default_rng(3)
    a, b = bench_world(300, 1), bench_world(300, 1)
    a.fish.velocity[:20] = 0.0  # at rest: keep the heading
    b.fish.velocity[:20] = 0.0
    for w in (a, b):
        w.intents.speed_factor[:] = np.linspace(0.0, 3.0, 300)
    for _ in range(30):
        force = rng.normal(size=(300, 3)) * 2e-4
        force[:10] = 0.0
        a.integrate(force)
        b.integrate_numpy(force)
        for name in ("velocity", "position", "forward", "provenance"):
            assert_allclose(getattr(a.fish, name), getattr(b.fish, name), **TOL)
