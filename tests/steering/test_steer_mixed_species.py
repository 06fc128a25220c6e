"""Issue 16: flocking keeps the designer's radii - other fish close by never hide mates.

The radar filters each behaviour's candidates by species and field of view before its
``max_neighbours`` cap, so a crowd of another species right beside a fish does not
drop its cohesion toward school mates farther away.
"""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose

from btstudio.sim import BUILTIN_SPECIES, Tank, World
from btstudio.sim.radar import Radar
from btstudio.steering import SteeringProfile, SteeringSystem
from btstudio.steering.profile import BehaviourEntry

TETRA, LOACH = BUILTIN_SPECIES["neon_tetra"], BUILTIN_SPECIES["kuhli_loach"]


def _cohesion(with_strangers: bool, method: str) -> np.ndarray:
    rng = np.random.default_rng(5)
    me = np.array([[0.6, 0.25, 0.22]])
    away = rng.normal(size=(5, 3))
    away[:, 0] = np.abs(away[:, 0]) + 1.0  # the school is ahead, to one side
    mates = me + rng.uniform(0.10, 0.15, (5, 1)) * away / np.linalg.norm(away, axis=1)[:, None]
    crowd = rng.normal(size=(12, 3))
    strangers = me + 0.03 * crowd / np.linalg.norm(crowd, axis=1)[:, None]
    pos = np.concatenate([me, mates, strangers] if with_strangers else [me, mates])
    species = [0] * 6 + ([1] * 12 if with_strangers else [])
    w = World.from_arrays(pos, None, [TETRA, LOACH], species, tank=Tank())
    profile = SteeringProfile("c", (BehaviourEntry.of("cohesion", radius=0.2, fov_deg=360.0),))
    system = SteeringSystem([profile])
    system.radar = Radar(method=method)
    _, record = system.forces(w, debug=True)
    assert record is not None
    assert record.neighbour_count["cohesion"][0] == 5
    return record.forces["cohesion"][0]


def test_twelve_strangers_three_cm_away_keep_cohesion_toward_five_mates() -> None:
    for method in ("kdtree", "grid"):
        alone = _cohesion(False, method)
        crowded = _cohesion(True, method)
        assert alone[0] > 0.02 * TETRA.max_force  # toward the mates
        assert_allclose(crowded, alone, rtol=1e-12, atol=0.0)
