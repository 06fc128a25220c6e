"""Day and night: the nocturnal pleco rests by day and roams by night, the others the
other way round; resting fish are levelled and a resting school is aligned."""

from __future__ import annotations

import numpy as np
from scenarios import build_session, of_species

REST_BRANCH = {"go_to_rest_place", "rest_levelled"}


def _run(hour: float, seconds: float = 40.0):
    s = build_session([("neon_tetra", 8), ("bristlenose_pleco", 2)], hour=hour, seed=8, dt=0.1)
    s.fish_world.needs.fatigue[:] = 0.1
    for _ in range(int(seconds / s.world.dt)):
        s.step()
    return s


def _at_rest_place(s, fish: np.ndarray) -> np.ndarray:
    fw = s.fish_world
    place = fw.rest_place[fish]
    d = np.linalg.norm(
        s.world.fish.position[fish] - fw.rest_place_position(np.maximum(place, 0)), axis=1
    )
    return (place >= 0) & (d < fw.rest_place_radius(np.maximum(place, 0)) + 0.03)


def test_by_day_the_nocturnal_species_rests_at_its_rest_place_and_the_others_are_active() -> None:
    s = _run(hour=12.0)
    actions = s.actions()
    plecos, tetras = of_species(s, "bristlenose_pleco"), of_species(s, "neon_tetra")
    assert all(actions[i] == "rest_levelled" for i in plecos)
    assert np.all(_at_rest_place(s, plecos))
    kinds = {s.world.rest_places[p].kind for p in s.fish_world.rest_place[plecos]}
    assert kinds == {"crevice"}
    assert not any(actions[i] in REST_BRANCH for i in tetras)


def test_by_night_the_others_rest_aligned_and_level_and_the_nocturnal_one_is_active() -> None:
    s = _run(hour=1.0, seconds=50.0)
    actions = s.actions()
    plecos, tetras = of_species(s, "bristlenose_pleco"), of_species(s, "neon_tetra")
    assert not any(actions[i] in REST_BRANCH for i in plecos)
    assert all(actions[i] == "rest_levelled" for i in tetras)
    assert np.all(_at_rest_place(s, tetras))
    assert {s.world.rest_places[p].kind for p in s.fish_world.rest_place[tetras]} == {"plants"}
    forward = s.world.fish.forward[tetras]
    assert np.all(np.abs(forward[:, 1]) < np.sin(np.radians(10)))  # levelled: pitch < 10 deg
    polarization = np.linalg.norm(forward.mean(axis=0))
    assert polarization > 0.9  # aligned with each other
    assert np.all(s.fish_world.needs.resting[tetras])
