"""The needs model: exact rates over a step, the schedule drives fatigue, eating and taps."""

from __future__ import annotations

import numpy as np
from scenarios import SPECIES

from btstudio.fish.needs import Needs
from btstudio.fish.threat import Threats
from btstudio.fish.traits import Traits


def _traits() -> Traits:
    return Traits([SPECIES["neon_tetra"], SPECIES["bristlenose_pleco"]], np.array([0, 1]))


def test_one_step_of_hunger_stress_and_fatigue() -> None:
    t = _traits()
    needs = Needs(2)
    needs.hunger[:] = [0.5, 0.5]
    needs.stress[:] = [0.2, 0.0]
    needs.fatigue[:] = [0.3, 0.3]
    needs.resting[:] = [False, True]
    active = t.active_hours(12.0)  # tetra active by day, the pleco not
    assert active.tolist() == [True, False]
    needs.step(1.0, t, active, threat=np.array([0.0, 0.5]), speed_fraction=np.array([0.5, 0.0]))
    tetra, pleco = SPECIES["neon_tetra"].needs, SPECIES["bristlenose_pleco"].needs
    assert np.allclose(needs.hunger, [0.5 + tetra["hunger_rate"], 0.5 + pleco["hunger_rate"]])
    assert np.isclose(needs.stress[0], 0.2 * np.exp(-tetra["stress_decay"]))
    assert np.isclose(needs.stress[1], pleco["stress_gain"] * 0.5 * np.exp(-pleco["stress_decay"]))
    assert np.isclose(needs.fatigue[0], 0.3 + tetra["fatigue_rate"] * (0.5 + 0.5))
    assert np.isclose(needs.fatigue[1], 0.3 - pleco["recovery_rate"])  # resting recovers


def test_outside_its_hours_an_awake_fish_gets_sleepy_and_eating_lowers_hunger() -> None:
    t = _traits()
    needs = Needs(2)
    needs.fatigue[:] = 0.0
    needs.hunger[:] = 0.9
    for _ in range(10):
        needs.step(1.0, t, t.active_hours(1.0), np.zeros(2), np.zeros(2))  # 1 a.m.
    assert needs.fatigue[0] > 0.4 > 10 * SPECIES["bristlenose_pleco"].needs["fatigue_rate"]
    assert needs.fatigue[1] < 0.02  # the nocturnal pleco is active at night
    before = needs.hunger.copy()
    needs.eat(np.array([0, 0]), t)  # two pellets
    assert np.isclose(
        needs.hunger[0], max(0.0, before[0] - 2 * SPECIES["neon_tetra"].needs["pellet_satiation"])
    )
    assert needs.hunger[1] == before[1]


def test_a_tap_is_felt_within_its_reach_and_fades() -> None:
    threats = Threats(3, memory=1.5)
    pos = np.array([[0.0, 0.0, 0.0], [0.3, 0.0, 0.0], [0.9, 0.0, 0.0]])
    threats.tap(0.0, (0.0, 0.0, 0.0), 1.0)
    threats.perceive(0.0, pos, reach=np.full(3, 0.5))
    assert np.allclose(threats.level, [1.0, 0.6 + 0.4 * (1 - 0.3 / 0.5), 0.0])
    threats.perceive(1.5, pos, reach=np.full(3, 0.5))
    assert np.isclose(threats.level[0], np.exp(-1.0))
    assert np.allclose(threats.source[:2], 0.0)
