"""Schools and bands: a lost school member waits to be picked up; tetras school with
polarization >= 0.8 while wandering; the loach keeps to its band >= 95 % of the time."""

from __future__ import annotations

import numpy as np
from scenarios import build_session, of_species, place


def test_a_school_member_that_lost_its_neighbours_stops_and_waits_until_picked_up() -> None:
    s = build_session([("neon_tetra", 8)], seed=4)
    school = [[0.25 + 0.03 * (i % 4), 0.3 + 0.03 * (i // 4), 0.2] for i in range(7)]
    place(s, range(7), school, velocity=[0.04, 0.0, 0.0])
    place(s, [7], [[0.95, 0.3, 0.25]], velocity=[0.05, 0.0, 0.0])
    speeds, actions = [], []
    for _ in range(60):  # 3 s
        s.step()
        actions.append(s.actions()[7])
        speeds.append(s.world.fish.speed[7])
    assert actions[-1] == "wait_for_school"
    assert speeds[-1] < 0.1 * s.world.fish.max_speed[7]
    # the school comes by: the waiting fish is picked up and swims with it again
    place(s, range(7), [[0.9 + 0.03 * (i % 4), 0.3 + 0.03 * (i // 4), 0.2] for i in range(7)])
    for _ in range(3):
        s.step()
    assert s.actions()[7] != "wait_for_school"
    assert s.actions()[7] in ("swim_in_school", "school_pause")


def _polarization(v: np.ndarray) -> float:
    unit = v / np.maximum(np.linalg.norm(v, axis=1, keepdims=True), 1e-12)
    return float(np.linalg.norm(unit.mean(axis=0)))


def test_tetras_school_with_high_polarization_while_wandering() -> None:
    s = build_session([("neon_tetra", 20)], seed=11, decorations=(), rest_places=())
    s.fish_world.needs.hunger[:] = 0.1
    values = []
    for step in range(1200):  # 60 s
        s.step()
        if step >= 800:
            values.append(_polarization(s.world.fish.velocity))
    assert np.mean(values) >= 0.8


def test_the_loach_spends_at_least_95_percent_of_the_time_in_its_depth_band() -> None:
    s = build_session([("kuhli_loach", 6), ("neon_tetra", 6)], seed=5)
    loach = of_species(s, "kuhli_loach")
    s.fish_world.needs.hunger[:] = 0.1
    s.fish_world.needs.fatigue[:] = 0.1
    low, high = s.species[s.world.fish.species[loach[0]]].depth_band
    inside = []
    for _ in range(1200):  # 60 s
        s.step()
        y = s.world.fish.position[loach, 1] / s.world.tank.height
        inside.append((y >= low) & (y <= high))
    assert np.mean(inside) >= 0.95
