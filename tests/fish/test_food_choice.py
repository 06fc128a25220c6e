"""Which fish eats what: food in the default aquarium is noticed within 5 s and eaten
within a minute whenever it is dropped; loaches take pellets on the ground, tetras
flakes; the first fish to arrive eats, a bolder species pushes in."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from scenarios import build_session, of_species, place

from btstudio.engine.loading import load_session_inputs
from btstudio.engine.session import Session
from btstudio.fish.food_choice import PUSH_MARGIN
from btstudio.sim.food import FLAKES, PELLETS


def _default_aquarium(seed: int) -> Session:
    aquarium, species, trees, _ = load_session_inputs()
    return Session(replace(aquarium, seed=seed), species, trees, animate=False)


def _run_until(s: Session, t: float) -> None:
    while s.time < t - 1e-9:
        s.step()


def _watch(s: Session, ids: np.ndarray, seconds: float) -> tuple[float | None, float | None]:
    """Seconds until a fish first targets one of ``ids``, and until all are eaten."""
    fw, start = s.fish_world, s.time
    noticed = gone = None
    while s.time - start < seconds and gone is None:
        s.step()
        if noticed is None and np.isin(fw.food_target, ids).any():
            noticed = s.time - start
        if (s.world.food.index_of(ids) < 0).all():
            gone = s.time - start
    return noticed, gone


@pytest.mark.parametrize("seed", [1, 5])
def test_food_dropped_at_any_time_is_noticed_within_5_s_and_eaten_within_a_minute(
    seed: int,
) -> None:
    s = _default_aquarium(seed)
    rng = np.random.default_rng(seed)
    drops = [(0.5, "pellets"), (float(rng.uniform(20.0, 40.0)), "flakes")]
    for when, kind in drops:
        _run_until(s, when)
        point = [rng.uniform(0.1, 1.1), 0.5, rng.uniform(0.05, 0.4)]
        eaten_before = int(s.fish_world.counters["food_eaten"].sum())
        assert s.drop_food(point, 5, kind) is None
        ids = np.arange(s.world.food.next_ident - 5, s.world.food.next_ident)
        noticed, gone = _watch(s, ids, 60.0)
        assert noticed is not None and noticed <= 5.0, (kind, when, noticed)
        assert gone is not None and gone <= 60.0, (kind, when, gone)
        assert int(s.fish_world.counters["food_eaten"].sum()) - eaten_before == 5


def test_a_sated_fish_ignores_food_a_hungry_one_crosses_the_tank_for() -> None:
    radius = {}
    for hunger in (0.15, 0.4, 0.9):
        s = build_session([("dwarf_gourami", 1)], seed=4)
        s.fish_world.needs.hunger[0] = hunger
        radius[hunger] = float(s.fish_world.interest_radius(np.array([0]))[0])
    assert radius[0.15] == 0.0  # sated: below min_hunger
    assert 0.25 < radius[0.4] < radius[0.9]  # already half-hungry: a good part of the tank
    assert radius[0.9] > 0.7


def test_a_loach_takes_the_pellet_on_the_ground_and_a_tetra_the_flake() -> None:
    s = build_session([("kuhli_loach", 1), ("neon_tetra", 1)], seed=3)
    loach, tetra = of_species(s, "kuhli_loach")[0], of_species(s, "neon_tetra")[0]
    s.fish_world.needs.hunger[[loach, tetra]] = [0.0, 0.0]  # both sated while it sinks
    s.drop_food([0.6, 0.2, 0.2], 1, "pellets")
    for _ in range(200):  # 10 s: the pellet sinks to the ground
        s.step()
    assert s.world.food.settled[0] and s.world.food.alive[0]
    s.drop_food([0.6, 0.5, 0.2], 1, "flakes")
    s.fish_world.needs.hunger[:] = 0.9
    # both fish half-way between the pellet on the ground and the flake on the surface
    place(s, [loach, tetra], [[0.55, 0.25, 0.2], [0.65, 0.25, 0.2]], velocity=[0.0, 0.0, 0.0])
    s.step()
    pellet, flake = s.world.food.ident[0], s.world.food.ident[1]
    assert s.fish_world.food_target[loach] == pellet
    assert s.fish_world.food_target[tetra] == flake
    for _ in range(300):
        s.step()
    assert s.fish_world.counters["food_eaten"][[loach, tetra]].tolist() == [1, 1]
    assert s.world.food.alive_count == 0


def test_a_loach_ignores_a_sinking_pellet_until_it_lies_on_the_ground() -> None:
    s = build_session([("kuhli_loach", 1)], seed=2)
    s.fish_world.needs.hunger[:] = 0.9
    place(s, [0], [[0.6, 0.02, 0.2]], velocity=[0.0, 0.0, 0.0])
    s.drop_food([0.6, 0.45, 0.2], 1)
    seen_at = None
    for _ in range(400):
        s.step()
        if s.fish_world.food_target[0] >= 0 and seen_at is None:
            seen_at = float(s.world.food.position[0, 1])
    assert seen_at is not None and seen_at <= 0.08 * s.world.tank.size[1] + 1e-9
    assert s.fish_world.counters["food_eaten"][0] == 1


def _holders(s: Session, steps: int) -> list[int]:
    seen: list[int] = []
    for _ in range(steps):
        s.step()
        if len(s.world.food) and s.world.food.alive[0]:
            h = int(s.world.food.holder[0])
            if h >= 0 and (not seen or seen[-1] != h):
                seen.append(h)
    return seen


def test_the_first_fish_to_arrive_eats_and_its_mates_do_not_push_it_off() -> None:
    s = build_session([("neon_tetra", 3)], seed=5)
    s.fish_world.needs.hunger[:] = 0.9
    s.drop_food([0.6, 0.3, 0.2], 1)
    at = s.world.food.position[0]
    place(
        s,
        [0, 1, 2],
        [at + [0.01, 0.0, 0.0], at + [-0.06, 0.0, 0.0], at + [0.0, 0.0, 0.08]],
        velocity=[0.0, 0.0, 0.0],
    )
    holders = _holders(s, 100)
    assert holders == [0]  # the nearest arrived first and kept it
    assert s.fish_world.counters["food_eaten"].tolist() == [1, 0, 0]


def test_a_bolder_species_pushes_in_a_shyer_one_does_not() -> None:
    s = build_session([("neon_tetra", 1), ("dwarf_gourami", 1)], seed=5)
    tetra, gourami = of_species(s, "neon_tetra")[0], of_species(s, "dwarf_gourami")[0]
    bold = s.fish_world.traits["feeding.boldness"]
    assert bold[gourami] > bold[tetra] + PUSH_MARGIN
    s.fish_world.needs.hunger[:] = 0.9
    s.drop_food([0.6, 0.35, 0.2], 1)
    at = s.world.food.position[0]
    place(s, [tetra, gourami], [at + [0.01, 0, 0], at + [-0.07, 0, 0]], velocity=[0.0, 0.0, 0.0])
    assert _holders(s, 100) == [tetra, gourami]  # the tetra arrived first, pushed off
    assert s.fish_world.counters["food_eaten"][[tetra, gourami]].tolist() == [0, 1]
    # the other way round: the gourami arrives first and the tetra does not push in
    s = build_session([("neon_tetra", 1), ("dwarf_gourami", 1)], seed=5)
    s.fish_world.needs.hunger[:] = 0.9
    s.drop_food([0.6, 0.35, 0.2], 1)
    at = s.world.food.position[0]
    place(s, [gourami, tetra], [at + [0.01, 0, 0], at + [-0.07, 0, 0]], velocity=[0.0, 0.0, 0.0])
    assert _holders(s, 100) == [gourami]
    assert s.fish_world.counters["food_eaten"][[tetra, gourami]].tolist() == [0, 1]


def test_eating_takes_the_kinds_time_and_a_flake_is_half_a_pellet() -> None:
    for kind, index in (("pellets", PELLETS), ("flakes", FLAKES)):
        s = build_session([("dwarf_gourami", 1)], seed=1)
        s.fish_world.needs.hunger[0] = 0.9
        s.drop_food([0.6, 0.45, 0.2], 1, kind)
        place(s, [0], [s.world.food.position[0] + [0.005, 0, 0]], velocity=[0.0, 0.0, 0.0])
        held = 0
        for _ in range(200):
            h0 = s.fish_world.needs.hunger[0]
            s.step()
            if s.world.food.alive_count and s.world.food.holder[0] == 0:
                held += 1
            if not s.world.food.alive_count:
                break
        assert s.world.food.kind[0] == index
        eat_s = 1.0 if kind == "pellets" else 0.4
        assert held == pytest.approx(eat_s / s.world.dt, abs=1)
        satiation = s.fish_world.traits["needs.pellet_satiation"][0]
        nutrition = 1.0 if kind == "pellets" else 0.5
        rate = s.fish_world.traits["needs.hunger_rate"][0]
        assert s.fish_world.needs.hunger[0] == pytest.approx(
            h0 - satiation * nutrition + rate * s.world.dt
        )
