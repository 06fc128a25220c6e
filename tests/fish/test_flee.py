"""Taps on the glass: every fish in reach flees on the next tick, faster for harder taps;
stress rises and decays again."""

from __future__ import annotations

import numpy as np
from scenarios import build_session, place

POPULATION = [
    ("neon_tetra", 10),
    ("kuhli_loach", 3),
    ("bristlenose_pleco", 2),
    ("ram_cichlid", 2),
    ("dwarf_gourami", 2),
]
TAP = (0.6, 0.25, 0.45)  # on the front glass


def _in_reach(session, strength: float) -> np.ndarray:
    reach = session.fish_world.traits["panic.reach"] * strength
    d = np.linalg.norm(session.world.fish.position - np.array(TAP), axis=1)
    return d < reach


def test_tap_makes_every_fish_in_reach_flee_next_tick_whatever_it_did() -> None:
    s = build_session(POPULATION, seed=3)
    for _ in range(60):
        s.step()
    before = s.actions()
    near = _in_reach(s, 1.5)
    assert near.sum() >= 5
    assert len({before[i] for i in np.flatnonzero(near)}) >= 2  # they were doing different things
    s.tap_glass(TAP, strength=1.5)
    s.step()
    after = s.actions()
    assert all(after[i] == "flee_threat" for i in np.flatnonzero(near))
    far = np.linalg.norm(s.world.fish.position - np.array(TAP), axis=1) > 1.0
    assert not any(after[i] == "flee_threat" for i in np.flatnonzero(far))
    assert s.stats.counts(0)["flee_events"] >= 1


def _flight_speed(strength: float) -> float:
    s = build_session(POPULATION, seed=5)
    for _ in range(40):
        s.step()
    near = np.arange(4)  # tetras, put 12 cm from the tap point
    place(s, near, [[0.55, 0.25, 0.33], [0.6, 0.27, 0.33], [0.65, 0.25, 0.33], [0.6, 0.22, 0.33]])
    s.tap_glass(TAP, strength=strength)
    speeds = []
    for _ in range(20):
        s.step()
        speeds.append(s.world.fish.speed[near] / s.world.fish.max_speed[near])
    return float(np.mean(speeds))


def test_a_stronger_tap_gives_a_faster_flight() -> None:
    weak, strong = _flight_speed(0.7), _flight_speed(2.0)
    assert strong > 1.3 * weak


def test_stress_rises_with_the_tap_and_decays_later() -> None:
    s = build_session(POPULATION, seed=2)
    for _ in range(20):
        s.step()
    near = _in_reach(s, 0.8)  # well inside the reach (at its edge the threat is faint)
    calm = s.fish_world.needs.stress[near].copy()
    s.tap_glass(TAP, strength=1.0)
    for _ in range(30):  # 1.5 s
        s.step()
    peak = s.fish_world.needs.stress[near].copy()
    assert np.all(peak > calm + 0.3)
    s.world.dt = 0.1  # the decay needs no fine steps
    for _ in range(300):  # 30 s more
        s.step()
    later = s.fish_world.needs.stress[near]
    assert np.all(later < 0.5 * peak)
