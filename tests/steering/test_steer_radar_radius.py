"""Per-fish radar radii change nothing: the same forces, bit for bit, as one full scan."""

from __future__ import annotations

import numpy as np
import pytest

import btstudio.steering.system as system_module
from btstudio.sim import BUILTIN_SPECIES, Tank, World
from btstudio.steering import SteeringSystem, default_profiles


def _mixed_world(n: int = 400, seed: int = 2) -> tuple[World, SteeringSystem]:
    rng = np.random.default_rng(seed)
    tank = Tank(1.6, 0.6, 0.6)
    pos = rng.random((n, 3)) * (tank.size - 0.1) + 0.05
    heading = rng.normal(size=(n, 3))
    heading /= np.linalg.norm(heading, axis=1, keepdims=True)
    w = World.from_arrays(pos, heading * 0.05, BUILTIN_SPECIES["neon_tetra"], tank=tank, seed=seed)
    system = SteeringSystem(default_profiles())
    names = ["school", "roam", "bottom", "seek", "flee", "pause"]
    w.intents.profile[:] = [system.index_of(names[i % len(names)]) for i in range(n)]
    w.intents.seek_target[:] = tank.centre
    w.intents.flee_target[:] = tank.centre
    return w, system


def test_per_fish_radius_gives_the_same_run(monkeypatch: pytest.MonkeyPatch) -> None:
    runs = []
    for threshold in (0, 10**9):  # per-fish radii always / never
        monkeypatch.setattr(system_module, "PER_FISH_RADIUS_FROM", threshold)
        w, system = _mixed_world()
        for _ in range(15):
            system.step(w)
        runs.append(np.concatenate([w.fish.position.ravel(), w.fish.velocity.ravel()]))
    assert np.array_equal(runs[0], runs[1])
