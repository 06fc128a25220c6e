"""Simulation benchmarks: one full step per fish, and the radar's two index methods.

``sim.step.N`` times one full step (radar + every behaviour of the tetra's default
``school`` profile + running-sum combiner + integration, all compiled kernels) for N
fish, in microseconds per fish-step, against
:class:`btstudio.steering.reference_oo.OOSimulation` - the same behaviours written per
fish in plain object-oriented Python with an all-pairs radar - run in the same process
on a copy of the same world. The tank grows with N so the stocking density stays that
of a well-stocked tank (100 small fish per 1.2 x 0.5 x 0.45 m tank), with decoration
spheres in proportion; the baseline is only run up to 500 fish (it is O(N^2): at 5,000
fish one of its steps takes tens of seconds).

``sim.radar.N`` times the neighbour scan alone with ``cKDTree`` (value) against the
uniform grid (baseline), which is how the default method was chosen.

``sim.neighbours.N.K`` times the same full step with every flocking behaviour's
``max_neighbours`` set to K, against K = 12 in the same run (ratio > 1: cheaper than
12): the measured cost behind the catalogue's default (``steering.catalogue``).
"""

from __future__ import annotations

import time
from collections.abc import Iterator
from dataclasses import replace
from functools import partial

import numpy as np

from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.sim import BUILTIN_SPECIES, Decoration, Sphere, Tank, World
from btstudio.sim.radar import grid_neighbours, kdtree_neighbours
from btstudio.steering import SteeringSystem, default_profiles
from btstudio.steering.catalogue import BEHAVIOURS
from btstudio.steering.profile import SteeringProfile
from btstudio.steering.reference_oo import OOSimulation

DENSITY = 100 / (1.2 * 0.5 * 0.45)  # fish per cubic metre
SPHERES_PER_M3 = 20 / (1.2 * 0.5 * 0.45)


def bench_world(n: int, seed: int = 0) -> World:
    """``n`` tetras in a tank scaled to the benchmark density, with scattered rocks."""
    scale = (n / (DENSITY * 1.2 * 0.5 * 0.45)) ** (1 / 3)
    tank = Tank(1.2 * scale, 0.5 * scale, 0.45 * scale)
    rng = np.random.default_rng(seed)
    m = max(1, int(round(SPHERES_PER_M3 * tank.volume)))
    centres = rng.random((m, 3)) * tank.size
    centres[:, 1] *= 0.3  # decoration sits low
    radii = rng.uniform(0.02, 0.06, m)
    decos = [
        Decoration(f"rock{i}", "rock", (Sphere(tuple(c), float(r)),))
        for i, (c, r) in enumerate(zip(centres.tolist(), radii.tolist(), strict=True))
    ]
    species = BUILTIN_SPECIES["neon_tetra"]
    pos = rng.random((n, 3)) * (tank.size - 0.04) + 0.02
    heading = rng.normal(size=(n, 3))
    heading[:, 1] *= 0.2
    heading /= np.linalg.norm(heading, axis=1, keepdims=True)
    world = World.from_arrays(
        pos, heading * species.max_speed * 0.5, species, tank=tank, decorations=decos, seed=seed
    )
    world.fish.wander[:] = heading
    return world


def _capped(k: int) -> dict[str, SteeringProfile]:
    """The built-in profiles with every flocking row's ``max_neighbours`` set to ``k``."""
    out = {}
    for name, p in default_profiles().items():
        rows = tuple(
            replace(e, params={**e.params, "max_neighbours": k})
            if BEHAVIOURS[e.type].uses_neighbours
            else e
            for e in p.behaviours
        )
        out[name] = replace(p, behaviours=rows)
    return out


def _ours(n: int, steps: int, cap: int | None = None) -> tuple[World, SteeringSystem]:
    world = bench_world(n)
    system = SteeringSystem(default_profiles() if cap is None else _capped(cap))
    world.intents.profile[:] = system.index_of("school")
    for _ in range(steps):  # settle: accumulators and schools form
        system.step(world)
    return world, system


def _run_steps(system: SteeringSystem, world: World, steps: int) -> None:
    for _ in range(steps):
        system.step(world)


@benchmark("sim.step")
def bench_step(ctx: BenchContext) -> Iterator[Record]:
    sizes = (50, 500, 5000) if ctx.quick else (50, 500, 5000, 20000)
    for n in sizes:
        world, system = _ours(n, 3)
        steps = max(1, min(20, 20000 // n))
        ours = ctx.median_seconds(partial(_run_steps, system, world, steps))
        ours_us = ours / (steps * n) * 1e6
        base_us = None
        if n <= 500:
            reference = OOSimulation(bench_world(n), default_profiles()["school"])
            reps = 3 if n > 50 else 10
            reference.step()
            samples = []
            for _ in range(3 if ctx.quick else 5):
                start = time.perf_counter()
                for _ in range(reps):
                    reference.step()
                samples.append((time.perf_counter() - start) / reps)
            base_us = float(np.median(samples)) / n * 1e6
        goal = {500: ">= 50x baseline", 5000: "<= 4 us/fish-step"}.get(n)
        yield Record(
            name=f"sim.step.{n}",
            value=ours_us,
            unit="us/fish-step",
            baseline="per-fish OO, all-pairs radar" if base_us else None,
            baseline_value=base_us,
            ratio=(base_us / ours_us) if base_us else None,
            goal=goal,
        )
        if n == 5000:  # the same steps in CPU time: what a busy machine distorts least
            cpu = []
            for _ in range(ctx.repeats):
                start = time.process_time()
                _run_steps(system, world, steps)
                cpu.append((time.process_time() - start) / (steps * n) * 1e6)
            yield Record(f"sim.step.{n}.cpu", float(np.median(cpu)), "us/fish-step")


@benchmark("sim.radar")
def bench_radar(ctx: BenchContext) -> Iterator[Record]:
    for n in (500, 5000) if ctx.quick else (500, 5000, 20000):
        pos = bench_world(n).fish.position
        kd = ctx.median_seconds(partial(kdtree_neighbours, pos, 0.25, 12))
        grid = ctx.median_seconds(partial(grid_neighbours, pos, 0.25, 12))
        yield Record(
            f"sim.radar.{n}",
            kd / n * 1e6,
            "us/fish",
            baseline="uniform grid",
            baseline_value=grid / n * 1e6,
            ratio=grid / kd,
        )


@benchmark("sim.neighbours")
def bench_neighbour_cap(ctx: BenchContext) -> Iterator[Record]:
    caps = (4, 8, 16, 24) if ctx.quick else (4, 6, 8, 16, 24, 32)
    for n in (500, 5000):
        steps = max(1, min(20, 20000 // n))
        times = {}
        for k in (12, *caps):
            world, system = _ours(n, 3, k)
            times[k] = ctx.median_seconds(partial(_run_steps, system, world, steps))
        base = times[12] / (steps * n) * 1e6
        yield Record(f"sim.neighbours.{n}.12", base, "us/fish-step")
        for k in caps:
            us = times[k] / (steps * n) * 1e6
            yield Record(
                f"sim.neighbours.{n}.{k}",
                us,
                "us/fish-step",
                baseline="max_neighbours 12",
                baseline_value=base,
                ratio=base / us,
            )
