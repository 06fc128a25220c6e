"""``btstudio sim`` with behaviour trees: run a session headless and build its report.

The report keeps every field of the steering-only run (:mod:`btstudio.steering.headless`:
``seed, seconds, ticks, dt, fish, wall_s, ticks_per_s, us_per_fish_tick, nan_count,
outside_tank, obstacle_penetrations, max_corner_stuck_s`` and per species ``count,
polarization, nnd_body_lengths, depth_band_share``) and adds per species:

* ``branches`` - share of the species' fish-ticks in each top-level branch of its tree's
  root (``flee``, ``feed``, ``rest``, ``fight``, ``wander`` for the default tree);
* ``food_eaten``, ``flee_events``, ``chases`` (and ``feints``) - counts over its fish;

plus ``trees`` (species -> tree name), ``events`` (user events applied) and
``leaf_errors`` (leaf exceptions isolated as ERROR). Same seed, same events: same
report except the three timing fields.
"""

from __future__ import annotations

import time
from typing import Any

from btstudio.engine.session import Session
from btstudio.steering.headless import Metrics


def run_session_report(session: Session, seconds: float, nnd_every: int = 10) -> dict[str, Any]:
    """Step ``session`` for ``seconds`` and return the metrics report."""
    world = session.world
    ticks = int(round(seconds / world.dt))
    metrics = Metrics(world, max(1, nnd_every))
    step_time = 0.0
    start = time.perf_counter()
    for _ in range(ticks):
        t0 = time.perf_counter()
        session.step()
        step_time += time.perf_counter() - t0
        metrics.sample()
    wall = time.perf_counter() - start
    n = world.fish.n
    species = metrics.species_report()
    for k, sp in enumerate(world.species):
        entry = species[sp.name]
        entry["branches"] = session.stats.branches(k)
        entry.update(session.stats.counts(k))
    return {
        "aquarium": session.aquarium.name,
        "seed": session.seed,
        "seconds": seconds,
        "ticks": ticks,
        "dt": world.dt,
        "fish": n,
        "wall_s": round(wall, 4),
        "ticks_per_s": round(ticks / step_time, 2) if step_time > 0 else None,
        "us_per_fish_tick": round(step_time / (ticks * n) * 1e6, 3) if ticks and n else None,
        "nan_count": metrics.nan,
        "outside_tank": metrics.outside,
        "obstacle_penetrations": metrics.penetrations,
        "max_corner_stuck_s": round(metrics.longest * world.dt, 4),
        "species": species,
        "trees": {sp.name: t for sp, t in zip(session.species, session.tree_of_species,
                                              strict=True)},
        "events": len(session.events),
        "leaf_errors": len(session.errors),
    }
