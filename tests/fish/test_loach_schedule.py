"""The kuhli loach is strictly night-active (the thesis' example, 2.2.1): by day it hides
in a crevice, at night it is out on the bottom."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scenarios import build_session, of_species

from btstudio.fish.species import load_species_dir

ROOT = Path(__file__).resolve().parents[2]
REST_BRANCH = {"go_to_rest_place", "rest_levelled"}


def test_the_shipped_loach_is_active_only_at_night() -> None:
    loach = load_species_dir(ROOT / "species")["kuhli_loach"]
    assert [loach.is_active_hour(h) for h in (20.0, 23.0, 0.0, 3.0, 6.5)] == [True] * 5
    assert [loach.is_active_hour(h) for h in (7.5, 10.0, 12.0, 16.0, 18.5)] == [False] * 5


def _run(hour: float, seconds: float):
    s = build_session([("kuhli_loach", 4)], hour=hour, seed=4, dt=0.1)
    s.fish_world.needs.fatigue[:] = 0.1
    s.fish_world.needs.hunger[:] = 0.1
    seen: set[str | None] = set()
    for _ in range(int(seconds / s.world.dt)):
        s.step()
        seen.update(s.actions())
    return s, seen


def test_by_day_loaches_hide_in_a_crevice() -> None:
    s, _ = _run(hour=11.0, seconds=40.0)
    loaches = of_species(s, "kuhli_loach")
    actions = s.actions()
    assert all(actions[i] == "rest_levelled" for i in loaches)
    kinds = {s.world.rest_places[p].kind for p in s.fish_world.rest_place[loaches]}
    assert kinds == {"crevice"}
    assert np.all(s.world.fish.speed[loaches] < 0.02)


def test_at_night_loaches_are_out_and_never_rest() -> None:
    s, seen = _run(hour=23.0, seconds=30.0)
    assert not seen & REST_BRANCH
    loaches = of_species(s, "kuhli_loach")
    assert np.all(s.world.fish.position[loaches, 1] < 0.3 * s.world.tank.height)
