"""Whole runs: schooling, avoidance over a long run, determinism, profiles per fish, debug."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from btstudio.sim import BUILTIN_SPECIES, Tank, World
from btstudio.sim.aquarium_file import load_aquarium
from btstudio.steering import SteeringProfile, SteeringSystem, default_profiles
from btstudio.steering.defaults import assign_default_profiles

ROOT = Path(__file__).resolve().parents[2]
COMMUNITY = ROOT / "resources" / "aquariums" / "community.yaml"
TETRA = BUILTIN_SPECIES["neon_tetra"]


def _school(seed: int = 3, n: int = 30) -> World:
    rng = np.random.default_rng(seed)
    pos = np.column_stack(
        [rng.uniform(0.1, 1.1, n), rng.uniform(0.22, 0.43, n), rng.uniform(0.05, 0.4, n)]
    )
    heading = rng.normal(size=(n, 3))
    heading[:, 1] = 0.0
    heading /= np.linalg.norm(heading, axis=1, keepdims=True)
    w = World.from_arrays(pos, heading * 0.05, TETRA, tank=Tank(), seed=seed)
    w.fish.wander[:] = rng.normal(size=(n, 3))
    return w


def _polarization(w: World) -> float:
    v = w.fish.velocity
    u = v / np.linalg.norm(v, axis=1, keepdims=True)
    return float(np.linalg.norm(u.sum(axis=0)) / len(u))


def _run_polarization(profile: SteeringProfile, seconds: float = 60.0) -> np.ndarray:
    w = _school()
    system = SteeringSystem([profile])
    out = []
    for _ in range(int(seconds / w.dt)):
        system.step(w)
        out.append(_polarization(w))
    return np.array(out)


def test_school_polarizes_within_sixty_seconds() -> None:
    pol = _run_polarization(default_profiles()["school"])
    second = int(1 / (1 / 30))
    smoothed = np.convolve(pol, np.ones(second) / second, mode="valid")
    assert smoothed.max() >= 0.8
    assert pol[-300:].mean() >= 0.8  # and stays a school


def test_without_flocking_polarization_stays_low() -> None:
    school = default_profiles()["school"]
    lone = SteeringProfile(
        "lone", tuple(e for e in school.behaviours if e.type not in ("cohesion", "alignment"))
    )
    pol = _run_polarization(lone)
    assert pol[300:].mean() <= 0.4


def _community(seed: int | None = None) -> tuple[World, SteeringSystem]:
    w = World.from_aquarium(load_aquarium(COMMUNITY), seed=seed)
    system = SteeringSystem(default_profiles())
    assign_default_profiles(w, system)
    return w, system


def test_fish_never_enter_obstacles_in_the_decorated_tank() -> None:
    w, system = _community()
    for _ in range(int(60 / w.dt)):
        system.step(w)
        assert w.obstacles.penetration(w.fish.position, w.fish.radius).max() == 0.0
        assert not w.tank.body_outside(w.fish.position, w.fish.radius).any()
    assert np.isfinite(w.fish.position).all()


def test_same_seed_identical_arrays_different_seed_not() -> None:
    def run(seed: int) -> World:
        w, system = _community(seed)
        w.drop_food([0.6, 0.45, 0.2], 4)
        for _ in range(150):
            system.step(w)
        return w

    a, b, c = run(11), run(11), run(12)
    for name in ("position", "velocity", "forward", "provenance", "wander", "corner_turn"):
        assert np.array_equal(getattr(a.fish, name), getattr(b.fish, name)), name
    for key in a.fish.steer_acc:
        assert np.array_equal(a.fish.steer_acc[key], b.fish.steer_acc[key])
    assert np.array_equal(a.food.position, b.food.position)
    assert not np.array_equal(a.fish.position, c.fish.position)


def test_different_profiles_for_different_fish_in_one_step() -> None:
    w, system = _community()
    w.intents.profile[:] = system.index_of("school")
    target = np.array([0.6, 0.3, 0.2])
    seekers = np.arange(0, w.fish.n, 3)
    w.intents.profile[seekers] = system.index_of("seek")
    w.intents.seek_target[seekers] = target
    start = np.linalg.norm(w.fish.position[seekers] - target, axis=1)
    record = None
    for _ in range(60):
        record = system.step(w, debug=True)
    end = np.linalg.norm(w.fish.position[seekers] - target, axis=1)
    assert (end < start).mean() > 0.9
    assert record is not None
    assert record.computed["seek"][seekers].all()
    assert not record.computed["seek"][np.setdiff1d(np.arange(w.fish.n), seekers)].any()
    assert set(record.profile[seekers]) == {system.index_of("seek")}


def test_debug_record_holds_overlay_data_and_fast_path_holds_none() -> None:
    w, system = _community()
    assert system.step(w) is None
    record = system.step(w, debug=True)
    assert record is not None
    n = w.fish.n
    assert record.combined.shape == (n, 3)
    assert np.isfinite(record.feeler_tip).all() and (record.feeler_penetration >= 0).all()
    assert np.isfinite(record.avoidance_length).all()
    assert {"separation", "cohesion", "alignment"} <= set(record.radar_radius)
    assert np.nanmax(record.radar_fov_deg["separation"]) == 300.0
    assert set(record.forces) >= {"containment", "obstacle_avoidance", "wander"}
    # the combined force never exceeds any fish's max force
    assert (np.linalg.norm(record.combined, axis=1) <= w.fish.max_force * (1 + 1e-9)).all()


def test_set_profiles_keeps_indices_for_hot_reload() -> None:
    system = SteeringSystem(default_profiles())
    before = system.index_of("flee")
    school = default_profiles()["school"]
    edited = SteeringProfile("school", school.behaviours[:3], combiner="weighted_sum")
    extra = SteeringProfile("zzz", school.behaviours[:1])
    system.set_profiles({"school": edited, "zzz": extra})
    assert system.index_of("flee") == before
    assert system.profiles[system.index_of("school")].combiner == "weighted_sum"
    assert system.index_of("zzz") == len(system.profiles) - 1
    with pytest.raises(KeyError, match="unknown steering profile 'nope'"):
        system.index_of("nope")
