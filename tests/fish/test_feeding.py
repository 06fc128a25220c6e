"""Feeding: hungry fish reach and eat dropped food, sated ones ignore far food, a very
hungry schooling fish leaves its school, and a hungry chaser drops the chase for food."""

from __future__ import annotations

import numpy as np
from scenarios import build_session, of_species, place


def test_hungry_fish_reach_dropped_food_and_eat_it() -> None:
    s = build_session([("dwarf_gourami", 3), ("ram_cichlid", 2)], seed=1)
    s.fish_world.needs.hunger[:] = 0.95
    place(
        s,
        range(5),
        [[0.4, 0.3, 0.2], [0.5, 0.35, 0.25], [0.7, 0.3, 0.2], [0.6, 0.15, 0.3], [0.8, 0.2, 0.2]],
    )
    s.drop_food([0.6, 0.4, 0.22], count=6)
    eaten_before = s.world.food.alive_count
    for _ in range(600):  # 30 s
        s.step()
    eaten = sum(s.stats.counts(i)["food_eaten"] for i in range(len(s.species)))
    assert eaten_before == 6
    assert eaten >= 5
    assert s.world.food.alive_count == 6 - eaten
    ate = s.fish_world.counters["food_eaten"] > 0
    assert ate.sum() >= 2
    rate = s.fish_world.traits["needs.hunger_rate"][ate]
    never_fed = np.minimum(1.0, 0.95 + 30.0 * rate)  # hunger rises all the while
    assert np.all(s.fish_world.needs.hunger[ate] < never_fed - 0.15)
    assert max(s.stats.branches(i).get("feed", 0) for i in range(2)) > 0.01


def test_a_sated_fish_ignores_food_beyond_its_shrunken_interest_radius() -> None:
    results = {}
    for hunger in (0.21, 0.95):
        s = build_session([("dwarf_gourami", 1)], seed=4)
        s.fish_world.needs.hunger[0] = hunger
        place(s, [0], [[0.3, 0.35, 0.2]], velocity=[0.0, 0.0, 0.0])
        s.drop_food([0.6, 0.35, 0.2], count=1)
        radius = s.fish_world.interest_radius(np.array([0]))[0]
        visited = set()
        for _ in range(300):
            s.step()
            visited.add(s.actions()[0])
        results[hunger] = (radius, visited, s.stats.counts(0)["food_eaten"])
    sated_radius, sated_actions, sated_eaten = results[0.21]
    hungry_radius, hungry_actions, hungry_eaten = results[0.95]
    assert sated_radius < 0.1 < 0.3 < hungry_radius
    assert "swim_to_food" not in sated_actions and sated_eaten == 0
    assert "swim_to_food" in hungry_actions and hungry_eaten == 1


def test_a_very_hungry_schooling_fish_leaves_its_school_for_food() -> None:
    s = build_session([("neon_tetra", 10)], seed=2)
    school = np.array([[0.25 + 0.03 * (i % 5), 0.3 + 0.02 * (i // 5), 0.2] for i in range(10)])
    place(s, range(10), school, velocity=[0.05, 0.0, 0.0])
    s.fish_world.needs.hunger[:] = 0.4  # hungry, but not enough to leave the school
    s.fish_world.needs.hunger[0] = 0.97
    s.drop_food([0.75, 0.35, 0.2], count=1)  # ~0.4 m away: beyond the school's reach
    for _ in range(400):
        s.step()
    eaten = s.fish_world.counters["food_eaten"]
    assert eaten[0] == 1
    assert eaten[1:].sum() == 0


def test_a_hungry_fish_chasing_a_rival_drops_the_chase_when_food_appears() -> None:
    s = build_session([("ram_cichlid", 2)], seed=6)
    rams = of_species(s, "ram_cichlid")
    s.fish_world.partner[rams] = -1  # rivals, not a pair, on one spot
    s.fish_world.home[rams] = [0.54, 0.02, 0.2]
    s.fish_world.strength[rams] = [2.0, 0.5]
    s.fish_world.needs.hunger[rams] = 0.9
    s.fish_world.needs.fatigue[rams] = 0.1
    place(s, rams, [[0.5, 0.15, 0.2], [0.58, 0.15, 0.2]])
    attacking = False
    for _ in range(400):
        s.step()
        if s.actions()[rams[0]] in ("display", "chase", "feint"):  # the fight's steps
            attacking = True
            break
    assert attacking
    pos = s.world.fish.position[rams[0]]
    s.drop_food(pos + np.array([0.0, 0.12, 0.0]), count=1)
    s.step()
    assert s.actions()[rams[0]] == "swim_to_food"
