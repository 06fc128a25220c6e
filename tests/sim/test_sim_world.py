"""World physics (drag, heading, provenance), clock and day/night, food pellets."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from btstudio.sim import BUILTIN_SPECIES, Clock, Decoration, Sphere, Tank, World

TETRA = BUILTIN_SPECIES["neon_tetra"]


def _one(velocity=(0.0, 0.0, 0.0)) -> World:
    return World.from_arrays([[0.6, 0.25, 0.2]], [velocity], TETRA)


def _long_run() -> World:
    """A fish 10 s from the far glass at top speed: the integrator's last line (no body
    through the glass) never acts, so the figures are the drag law's alone."""
    return World.from_arrays([[0.1, 0.25, 0.2]], None, TETRA, tank=Tank(width=2.0))


def test_drag_gives_terminal_speed_max_speed_without_a_clamp() -> None:
    w = _long_run()
    push = np.array([[TETRA.max_force, 0.0, 0.0]])
    speeds = []
    for _ in range(300):  # 10 s
        w.integrate(push)
        speeds.append(w.fish.velocity[0, 0])
    speeds_a = np.array(speeds)
    assert (np.diff(speeds_a[:60]) > 0).all()  # eases into top speed, no abrupt stop
    assert (np.diff(speeds_a) >= 0).all()
    assert speeds_a.max() <= TETRA.max_speed * (1 + 1e-12)
    assert_allclose(speeds_a[-1], TETRA.max_speed, rtol=1e-6)
    # implicit drag: one step from rest = (F dt / m) / (1 + k dt / m)
    k = TETRA.max_force / TETRA.max_speed
    dt, m = w.dt, TETRA.mass
    assert_allclose(speeds_a[0], (TETRA.max_force * dt / m) / (1 + k * dt / m))


def test_speed_factor_scales_terminal_speed() -> None:
    w = _long_run()
    w.intents.speed_factor[0] = 0.5
    for _ in range(300):
        w.integrate(np.array([[TETRA.max_force, 0.0, 0.0]]))
    assert_allclose(w.fish.velocity[0, 0], 0.5 * TETRA.max_speed, rtol=1e-6)


def test_coasting_fish_slows_and_keeps_heading() -> None:
    w = _one((0.0, 0.0, -0.1))
    for _ in range(200):
        w.integrate(np.zeros((1, 3)))
    assert np.linalg.norm(w.fish.velocity[0]) < 1e-5
    assert_allclose(w.fish.forward[0], [0.0, 0.0, -1.0])


def test_provenance_is_the_moving_average_of_displacements() -> None:
    w = _one((0.1, 0.0, 0.0))
    prov0 = w.fish.provenance[0].copy()
    w.integrate(np.zeros((1, 3)))
    disp = w.fish.velocity[0] * w.dt
    a = w.provenance_a
    assert_allclose(a, w.dt / 3.0)
    assert_allclose(w.fish.provenance[0], a * disp + (1 - a) * prov0)


def test_clock_day_night_cycle() -> None:
    c = Clock(day_length=240.0, start_hour=6.0)  # 10 s per hour
    assert c.hour == 6.0 and c.light == pytest.approx(c.night_light)
    for _ in range(60):
        c.advance(1.0)
    assert c.hour == pytest.approx(12.0) and c.is_day and c.light == 1.0
    for _ in range(90):
        c.advance(1.0)
    assert c.hour == pytest.approx(21.0) and not c.is_day
    assert c.light == pytest.approx(c.night_light)
    c2 = Clock(day_length=240.0, start_hour=7.0)  # exactly sunrise: half-way up the ramp
    assert c2.light == pytest.approx(c2.night_light + (1 - c2.night_light) * 0.5)


def test_food_sinks_settles_on_the_bottom_and_is_eaten() -> None:
    w = World.from_arrays(np.zeros((0, 3)), None, TETRA)
    ids = w.drop_food([0.6, 0.49, 0.2], count=3)
    assert ids.tolist() == [0, 1, 2]
    y0 = w.food.position[:, 1].copy()
    for _ in range(30):
        w.advance()
    assert (w.food.position[:, 1] < y0).all()
    assert (w.food.velocity[:, 1] < 0).all() and not w.food.settled.any()
    for _ in range(1200):  # 40 s: 0.5 m at 3 cm/s
        w.advance()
    assert w.food.settled.all()
    assert_allclose(w.food.position[:, 1], w.food.radius)
    assert w.food.eat(1, 0.4) == pytest.approx(0.4)
    assert w.food.alive[1]
    assert w.food.eat(1) == pytest.approx(0.6)
    assert not w.food.alive[1] and w.food.eat(1) == 0.0
    assert w.food.alive_indices().tolist() == [0, 2]


def test_food_slides_off_obstacles_and_decays() -> None:
    rock = Decoration("rock", "rock", (Sphere((0.6, 0.1, 0.2), 0.08),))
    w = World.from_arrays(np.zeros((0, 3)), None, TETRA, decorations=[rock], seed=2)
    w.food.lifetime_s = 45.0
    w.drop_food([0.6, 0.45, 0.2], count=4)
    for _ in range(1500):
        w.advance()
        d = np.linalg.norm(w.food.position - [0.6, 0.1, 0.2], axis=1)
        alive = w.food.alive
        assert (d[alive] >= 0.08 + w.food.radius[alive] - 1e-9).all()
    assert not w.food.alive.any()  # settled, then rotted 45 s after the drop


def test_same_seed_same_spawn_different_seed_different() -> None:
    from btstudio.sim import Aquarium, PopulationEntry

    a = Aquarium(tank=Tank(), population=(PopulationEntry("neon_tetra", 10),))
    p1 = World.from_aquarium(a, seed=1).fish.position
    p2 = World.from_aquarium(a, seed=1).fish.position
    p3 = World.from_aquarium(a, seed=2).fish.position
    assert np.array_equal(p1, p2) and not np.array_equal(p1, p3)
