"""Rivals: the stronger chases the weaker off; tired or weak fish avoid the fight
(two unpaired rams claiming one spot; territories: test_territory.py)."""

from __future__ import annotations

import numpy as np
from scenarios import build_session, of_species, place


def _duel(strong_fatigue: float, seed: int = 3) -> tuple[dict, dict, set, set]:
    s = build_session([("ram_cichlid", 2)], seed=seed)
    rams = of_species(s, "ram_cichlid")
    s.fish_world.partner[rams] = -1  # not a pair: both claim the spot where they meet
    s.fish_world.home[rams] = [0.55, 0.02, 0.21]
    s.fish_world.strength[rams] = [2.0, 0.6]
    s.fish_world.needs.hunger[rams] = 0.1
    s.fish_world.needs.fatigue[rams] = [strong_fatigue, 0.1]
    seen: list[set] = [set(), set()]
    for _ in range(400):  # 20 s, the rivals kept meeting
        if np.linalg.norm(np.diff(s.world.fish.position[rams], axis=0)) > 0.15:
            place(s, rams, [[0.5, 0.15, 0.2], [0.6, 0.15, 0.22]])
        s.step()
        for k, r in enumerate(rams):
            seen[k].add(s.actions()[r])
    c = s.fish_world.counters
    strong = {k: int(v[rams[0]]) for k, v in c.items()}
    weak = {k: int(v[rams[1]]) for k, v in c.items()}
    return strong, weak, seen[0], seen[1]


def test_the_stronger_rival_chases_the_weaker() -> None:
    strong, weak, strong_did, weak_did = _duel(0.1)
    assert strong["chases"] + strong["feints"] >= 2
    assert weak["chases"] + weak["feints"] == 0
    assert "avoid_fight" in weak_did
    assert strong_did & {"chase", "feint"}


def test_a_tired_fish_avoids_the_fight_even_when_stronger() -> None:
    strong, weak, strong_did, _ = _duel(0.65)
    assert strong["chases"] + strong["feints"] == 0
    assert "avoid_fight" in strong_did
