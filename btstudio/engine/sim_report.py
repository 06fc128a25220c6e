"""``btstudio sim`` with behaviour trees: run a session headless and build its report.

Every run reports the run metrics (:mod:`btstudio.engine.run_metrics`: ``aquarium, seed,
seconds, ticks, dt, fish, wall_s, ticks_per_s, us_per_fish_tick, nan_count,
outside_tank, obstacle_penetrations, max_corner_stuck_s`` and per species ``count,
polarization, nnd_body_lengths, depth_band_share``); a session with trees (not
``steering_only``) adds per species:

* ``branches`` - share of the species' fish-ticks in each top-level branch of its tree's
  root (``flee``, ``feed``, ``rest``, ``fight``, ``wander`` for the default tree);
* ``branch_seconds`` - the same as simulated seconds per fish (the mean over the
  species' fish; they sum to the run's seconds);
* ``food_eaten``, ``flee_events``, ``chases`` (and ``feints``) - counts over its fish;

plus ``trees`` (species -> tree name), ``events`` (user events applied),
``leaf_errors`` (leaf exceptions isolated as ERROR) and ``state_hash`` (SHA-256 of the
world's state at the end, :mod:`btstudio.engine.state_hash`). Same seed, same events: same
report except the three timing fields.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from btstudio.engine.run_metrics import timed_run
from btstudio.engine.session import Session
from btstudio.engine.state_hash import state_hash


def run_session_report(
    session: Session,
    seconds: float,
    nnd_every: int = 10,
    step: Callable[[], object] | None = None,
) -> dict[str, Any]:
    """Step ``session`` for ``seconds`` (through ``step``, default ``session.step``: a
    recorder or a replayer) and return the metrics report."""
    world = session.world
    run = step or session.step
    report = timed_run(world, run, seconds, session.aquarium.name, session.seed, nnd_every)
    if session.steering_only:  # without trees the world is the whole evolving state
        report["state_hash"] = state_hash(world)
        return report
    species = report["species"]
    for k, sp in enumerate(world.species):
        entry = species[sp.name]
        entry["branches"] = session.stats.branches(k)
        entry["branch_seconds"] = session.stats.branch_seconds(k)
        entry.update(session.stats.counts(k))
    report["trees"] = {
        sp.name: t for sp, t in zip(session.species, session.tree_of_species, strict=True)
    }
    report["events"] = len(session.events)
    report["leaf_errors"] = len(session.errors)
    report["state_hash"] = state_hash(session)
    return report
