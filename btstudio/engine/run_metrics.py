"""The metrics report of a headless run (what ``btstudio sim`` prints), sampled per step.

The report is about the whole simulation (trees, steering, physics), so it lives with the
engine that runs it. Per tick :class:`Metrics` counts, over all fish:

* ``nan_count`` - fish-ticks with a non-finite position or velocity;
* ``outside_tank`` - fish-ticks with the body sphere poking through glass, bottom or surface;
* ``obstacle_penetrations`` - fish-ticks with the body sphere inside an obstacle sphere;
* ``max_corner_stuck_s`` - the longest time any fish stayed continuously in a corner
  zone (body within half a body length of an x wall and a z wall at once,
  :meth:`~btstudio.sim.tank.Tank.in_corner`);
* ``last_line_projections`` - fish-ticks in which the integrator's last line had to stop
  a fish at decoration or glass (:func:`~btstudio.sim.motion_kernels.project_out`; it
  keeps the three counts above at 0, so this says how often steering let a fish touch);

and per species: ``count``; ``polarization`` - the mean over ticks of ``|sum v_hat| / N``
over the species' fish; ``nnd_body_lengths`` - the mean nearest-neighbour distance
within the species in body lengths (sampled every ``nnd_every`` ticks);
``depth_band_share`` - the share of fish-ticks inside the species' depth band.

``wall_s`` is the wall time of the whole loop; ``ticks_per_s`` and
``us_per_fish_tick`` time the simulation steps alone (without the metrics). Everything
except these three is a pure function of the inputs: same seed, same report.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from btstudio.sim.decoration import Obstacles
from btstudio.sim.radar import Radar, padded
from btstudio.sim.tank import Tank
from btstudio.sim.world import World


class Metrics:
    """Running counters of the report (see the module docstring)."""

    def __init__(self, world: World, nnd_every: int) -> None:
        self.world = world
        n_species = len(world.species)
        self.nnd_every = nnd_every
        self.nan = 0
        self.outside = 0
        self.penetrations = 0
        self.streak = np.zeros(world.fish.n, dtype=np.int64)
        self.longest = 0
        self.pol_sum = np.zeros(n_species)
        self.pol_n = np.zeros(n_species)
        self.nnd_sum = np.zeros(n_species)
        self.nnd_n = np.zeros(n_species)
        self.band_in = np.zeros(n_species)
        self.band_n = np.zeros(n_species)
        self.ticks = 0
        self.radar = Radar()
        self._padded: tuple[Obstacles, np.ndarray, np.ndarray, np.ndarray] | None = None
        self._tank: tuple[Tank, np.ndarray, np.ndarray, float] | None = None
        self._all_finite = np.ones(0, dtype=bool)

    def sample(self) -> None:
        """Count this tick (one compiled pass, :mod:`btstudio.engine.metrics_kernels`;
        the nearest-neighbour distances every ``nnd_every`` ticks, all pairs in a kernel
        for small species, through a kd-tree for large ones)."""
        from btstudio.engine.metrics_kernels import sample_counts

        w = self.world
        f = w.fish
        n = f.n
        self.ticks += 1
        if n == 0:
            return
        size, centre, height = self._tank_arrays(w.tank)
        position, velocity = f.position, f.velocity
        if np.isfinite(position.sum() + velocity.sum()):  # a finite sum: every value is
            if self._all_finite.shape[0] != n:
                self._all_finite = np.ones(n, dtype=bool)
            finite, bad, pos = self._all_finite, 0, position
        else:
            finite = np.asarray(
                np.isfinite(position).all(axis=1) & np.isfinite(velocity).all(axis=1), dtype=bool
            )
            bad = int(n - np.count_nonzero(finite))
            pos = np.where(finite[:, None], position, centre) if bad else position
        self.nan += bad
        pos = np.ascontiguousarray(pos, dtype=np.float64)
        cand, centres, radii = self._candidates(pos, float(f.radius.max()))
        outside, penetrations, longest = sample_counts(
            pos,
            finite,
            np.ascontiguousarray(velocity, dtype=float),
            f.radius,
            f.body_length,
            f.band_low,
            f.band_high,
            f.species,
            size,
            centre,
            height,
            cand,
            centres,
            radii,
            self.streak,
            self.band_in,
            self.band_n,
            self.pol_sum,
            self.pol_n,
        )
        self.outside += outside
        self.penetrations += penetrations
        self.longest = max(self.longest, longest)
        if (self.ticks - 1) % self.nnd_every:
            return
        for k in range(len(w.species)):
            mask = (f.species == k) & finite
            if np.count_nonzero(mask) > 1:
                nearest = _nearest_distances(pos[mask])
                self.nnd_sum[k] += float(nearest.mean()) / w.species[k].body_length
                self.nnd_n[k] += 1

    def _candidates(
        self, pos: np.ndarray, reach: float
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Each fish's candidate obstacle spheres (the radar's, sentinel-padded) and the
        padded centre / radius tables they index."""
        from btstudio.sim.radar_kernels import nearest_spheres

        obstacles = self.world.obstacles
        m = len(obstacles)
        if not m:
            return np.zeros((len(pos), 0), dtype=np.int64), np.zeros((1, 3)), np.zeros(1)
        if self._padded is None or self._padded[0] is not obstacles:
            self._padded = (
                obstacles,
                np.ascontiguousarray(padded(obstacles.centres, 1e9), dtype=float),
                np.ascontiguousarray(padded(obstacles.radii, 0.0), dtype=float),
                np.ascontiguousarray(obstacles.centres, dtype=np.float64).reshape(m, 3),
            )
        # Radar.spheres_near's search, without its per-call array checks
        k = min(self.radar.max_obstacles, m)
        cand, _ = nearest_spheres(pos, self._padded[3], float(reach + obstacles.max_radius), k)
        return np.ascontiguousarray(cand, dtype=np.int64), self._padded[1], self._padded[2]

    def _tank_arrays(self, tank: Tank) -> tuple[np.ndarray, np.ndarray, float]:
        """The tank's size, centre and height (a frozen tank: made once per tank)."""
        if self._tank is None or self._tank[0] is not tank:
            self._tank = (tank, tank.size, tank.centre, float(tank.height))
        return self._tank[1], self._tank[2], self._tank[3]

    def species_report(self) -> dict[str, Any]:
        w = self.world
        out: dict[str, Any] = {}
        for k, s in enumerate(w.species):
            count = int((w.fish.species == k).sum())
            out[s.name] = {
                "count": count,
                "polarization": _mean(self.pol_sum[k], self.pol_n[k]),
                "nnd_body_lengths": _mean(self.nnd_sum[k], self.nnd_n[k]),
                "depth_band_share": _mean(self.band_in[k], self.band_n[k]),
            }
        return out


def _nearest_distances(points: np.ndarray) -> np.ndarray:
    """Each point's distance to its nearest other point: all pairs in one compiled call
    for a small group, a kd-tree for a large one (the same values either way)."""
    from btstudio.fish.kernels import nearest_others
    from btstudio.fish.perception import BRUTE_FORCE_MAX

    if len(points) <= BRUTE_FORCE_MAX:
        dist, _ = nearest_others(np.ascontiguousarray(points, dtype=float), 1)
        return dist[:, 0]
    dist, _ = cKDTree(points).query(points, k=2)
    return dist[:, 1]


def _mean(total: float, count: float) -> float | None:
    return round(float(total / count), 6) if count else None


def timed_run(
    world: World,
    step: Callable[[], object],
    seconds: float,
    aquarium: str | None,
    seed: int | None,
    nnd_every: int = 10,
) -> dict[str, Any]:
    """Call ``step`` for ``seconds`` of ``world`` time, sampling metrics; the report fields
    every headless run has (``btstudio sim`` with and without trees adds to them)."""
    ticks = int(round(seconds / world.dt))
    metrics = Metrics(world, max(1, nnd_every))
    projected = world.projections
    step_time = 0.0
    start = time.perf_counter()
    for _ in range(ticks):
        t0 = time.perf_counter()
        step()
        step_time += time.perf_counter() - t0
        metrics.sample()
    wall = time.perf_counter() - start
    n = world.fish.n
    return {
        "aquarium": aquarium,
        "seed": seed,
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
        "last_line_projections": world.projections - projected,
        "species": metrics.species_report(),
    }
