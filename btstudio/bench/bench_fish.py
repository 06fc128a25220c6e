"""Fish benchmarks: the full default-aquarium step (trees + steering + animation).

``fish.step.N`` times one :meth:`btstudio.engine.session.Session.step` of the community
aquarium with N fish (the species mix of the file; the tank, its decoration and rest
places scaled so the stocking density stays that of the file), in microseconds per
fish-step. The baseline is the thesis's *first-generation* trees (§6.4): every fish owns
its own copy of the tree and is ticked on its own (one runner per fish), with the same
steering and animation — run in the same process on an identical session. It is only
run up to 500 fish (at 5,000 fish one baseline step takes seconds).

``fish.steps_per_s.50`` is the thesis's design load (50 fish) in steps per second, and
``fish.trees.N`` the tree ticks alone (shared population tree vs per-fish trees).
"""

from __future__ import annotations

import dataclasses
import statistics
import time
from collections.abc import Callable, Iterator

from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.bt import Tree, TreeRunner
from btstudio.engine.loading import DEFAULT_AQUARIUM, load_session_inputs
from btstudio.engine.session import Session
from btstudio.engine.tree_slot import TreeSlot
from btstudio.sim.aquarium import Aquarium
from btstudio.sim.decoration import Decoration, RestPlace, Sphere


def scaled_aquarium(aquarium: Aquarium, fish: int) -> Aquarium:
    """The aquarium with its tank and layout scaled so ``fish`` keep the file's density."""
    s = (fish / max(aquarium.fish_count, 1)) ** (1.0 / 3.0)
    tank = dataclasses.replace(
        aquarium.tank,
        width=aquarium.tank.width * s,
        height=aquarium.tank.height * s,
        depth=aquarium.tank.depth * s,
    )
    decos = tuple(
        Decoration(
            d.id,
            d.kind,
            tuple(Sphere(tuple(c * s for c in sp.centre), sp.radius * s) for sp in d.spheres),
        )
        for d in aquarium.decorations
    )
    places = tuple(
        RestPlace(p.id, p.kind, tuple(c * s for c in p.position), p.radius * s)
        for p in aquarium.rest_places
    )
    return dataclasses.replace(aquarium, tank=tank, decorations=decos, rest_places=places)


def bench_session(fish: int, seed: int = 0, settle: int = 5) -> Session:
    aquarium, species, trees, _ = load_session_inputs(DEFAULT_AQUARIUM)
    session = Session(
        scaled_aquarium(aquarium, fish), species, trees, seed=seed, fish_count=fish, animate=True
    )
    session.fish_world.prepare_navigation()
    for _ in range(settle):
        session.step()
    return session


class PerFishTrees:
    """First-generation trees for one slot: a runner (own tree copy) per fish."""

    def __init__(self, slot: TreeSlot) -> None:
        self.runners = []
        root = slot.runtime_data().root  # SubTrees resolved, as the shared tree runs it
        for agent, fish in enumerate(slot.fish.tolist()):
            tree = Tree.build(root, slot.registry)
            view = slot.world.tree_view(slot.fish[agent : agent + 1], slot.profile_ids)
            self.runners.append(TreeRunner(tree, 1, seed=slot.seed, world=view, uids=[fish]))
        self.summary = slot.runner.last_summary

    def tick(self, dt: float) -> object:
        for runner in self.runners:
            runner.tick(dt)
        return self.summary


def first_generation(session: Session) -> Session:
    """Swap the session's shared trees for per-fish trees (statistics keep the last tick)."""
    for slot in session.trees.values():
        per_fish = PerFishTrees(slot)
        slot.tick = per_fish.tick  # type: ignore[method-assign]
    return session


class ThesisPipeline:
    """The thesis design's per-fish costs, run side by side as the baseline: per-fish
    trees (first generation), per-fish object-oriented steering with an all-pairs radar
    (:mod:`btstudio.steering.reference_oo`, under one profile for every fish) and the
    per-fish animation loop (the anim bench's ``ScalarLocomotion``). It models the cost of
    a step, not the same motion: the OO steering moves its own copy of the fish."""

    def __init__(self, session: Session) -> None:
        from btstudio.bench.bench_anim import ScalarLocomotion, make_pair
        from btstudio.steering.defaults import default_profiles
        from btstudio.steering.reference_oo import OOSimulation

        self.session = first_generation(session)
        self.steering = OOSimulation(session.world, default_profiles()["school"])
        reference, _ = make_pair(session.world.fish.n, reference=True)
        self.animation = ScalarLocomotion(reference)

    def step(self) -> None:
        s = self.session
        s.fish_world.begin_step()
        for slot in s.trees.values():
            slot.tick(s.world.dt)
        self.steering.step()
        f = s.world.fish
        self.animation.update(f.position, f.velocity, f.forward, s.world.dt)


def _us_per_fish(ctx: BenchContext, session: Session, steps: int) -> float:
    def run() -> None:
        for _ in range(steps):
            session.step()

    return ctx.median_seconds(run) / (steps * session.world.fish.n) * 1e6


def _cpu_us_per_fish(session: Session, steps: int, repeats: int) -> float:
    """Median CPU time of a step per fish (what a busy machine distorts least)."""
    samples = []
    for _ in range(repeats):
        start = time.process_time()
        for _ in range(steps):
            session.step()
        samples.append((time.process_time() - start) / (steps * session.world.fish.n) * 1e6)
    return statistics.median(samples)


GOALS = {500: "<= 20 us/fish-step", 5000: "<= 8 us/fish-step"}  # issue 10


@benchmark("fish.step")
def bench_step(ctx: BenchContext) -> Iterator[Record]:
    """``fish.step.N``; at 5,000 fish also ``.cpu``, the same step's CPU time."""
    sizes = (50, 500) if ctx.quick else (50, 500, 5000)
    for n in sizes:
        steps = 20 if n <= 50 else (4 if n <= 500 else 1)
        session = bench_session(n)
        ours = _us_per_fish(ctx, session, steps)
        record = Record(f"fish.step.{n}", ours, "us/fish-step", goal=GOALS.get(n))
        if n == 5000:
            yield record
            yield Record(
                f"fish.step.{n}.cpu", _cpu_us_per_fish(session, 1, ctx.repeats), "us/fish-step"
            )
            continue  # no baseline: one per-fish-trees step takes seconds here
        base = _us_per_fish(ctx, first_generation(bench_session(n)), steps)
        record.baseline, record.baseline_value = "per-fish trees (1st gen)", base
        record.ratio = base / ours
        yield record
        if n == 50:
            thesis = ThesisPipeline(bench_session(n))
            thesis_us = ctx.median_seconds(thesis.step) / n * 1e6
            yield Record(
                "fish.step.50.vs_thesis_design",
                ours,
                "us/fish-step",
                "thesis-design pipeline (per-fish trees, OO steering, per-fish animation)",
                thesis_us,
                thesis_us / ours,
                goal=">= 50x",
            )
            steps_per_s = 1e6 / (ours * n)
            yield Record(
                "fish.steps_per_s.50",
                steps_per_s,
                "steps/s",
                "per-fish trees (1st gen)",
                record.baseline_value and 1e6 / (record.baseline_value * n),
                record.ratio,
                goal=">> 1,000 steps/s",
            )


class PartClock:
    """Times the stages of real steps: the session's stage methods are wrapped on the
    instances (and unwrapped by :meth:`close`), each wrapper adding its wall time to
    its part. What no stage covers is the step's own shell."""

    def __init__(self, session: Session) -> None:
        self.spent: dict[str, float] = {}
        self._patched: list[tuple[object, str]] = []
        fw, world = session.fish_world, session.world
        stages: list[tuple[object, str, str]] = [
            (fw, "begin_step", "trees"),
            *((slot, "tick", "trees") for slot in session.trees.values()),
            (session, "_tree_ticked", "booking"),
            (session.steering, "forces", "steering"),
            (world, "integrate", "physics"),
            (world, "advance", "physics"),
            (fw, "end_step", "needs"),
            (session, "_animate", "animation"),
        ]
        for obj, attr, part in stages:
            self.spent.setdefault(part, 0.0)
            setattr(obj, attr, self._timed(getattr(obj, attr), part))
            self._patched.append((obj, attr))

    def _timed(self, fn: Callable[..., object], part: str) -> Callable[..., object]:
        spent = self.spent

        def run(*args: object, **kwargs: object) -> object:
            start = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent[part] += time.perf_counter() - start

        return run

    def reset(self) -> None:
        for part in self.spent:
            self.spent[part] = 0.0

    def close(self) -> None:
        for obj, attr in self._patched:
            delattr(obj, attr)  # the class's method again


@benchmark("fish.parts")
def bench_parts(ctx: BenchContext) -> Iterator[Record]:
    """Where a 50-fish step goes: the whole step and each of its stages, timed inside
    real steps (:class:`PartClock`; medians over the repeats).

    ``trees`` includes the step's perception refresh (``begin_step``: threats, and the
    spatial indices the leaves' first questions rebuild), ``booking`` what the session
    does after each tree's tick (leaf errors, log records, branch statistics),
    ``steering`` the forces (radar lists, obstacle candidates, the compiled pass),
    ``physics`` integration plus food and clock, ``needs`` the needs update and
    ``animation`` the locomotion. ``rest`` is the step minus its parts: the step's own
    shell (user events, the phases' bookkeeping, the timers themselves).
    """
    session = bench_session(50)
    clock = PartClock(session)
    steps = 5
    samples: dict[str, list[float]] = {name: [] for name in ("step", *clock.spent, "rest")}
    try:
        for _ in range(3):  # warm-up
            session.step()
        for _ in range(ctx.repeats * 3):
            clock.reset()
            start = time.perf_counter()
            for _ in range(steps):
                session.step()
            step = (time.perf_counter() - start) / steps
            samples["step"].append(step)
            for part, spent in clock.spent.items():
                samples[part].append(spent / steps)
            samples["rest"].append(step - sum(clock.spent.values()) / steps)
    finally:
        clock.close()
    for name, values in samples.items():
        yield Record(f"fish.parts.50.{name}", statistics.median(values) * 1e3, "ms/step")


@benchmark("fish.trees")
def bench_trees(ctx: BenchContext) -> Iterator[Record]:
    """The tree ticks alone, shared population tree vs per-fish copies."""
    for n in (50, 500) if ctx.quick else (50, 500, 2000):
        session = bench_session(n, settle=3)
        session.fish_world.begin_step()
        slots = list(session.trees.values())
        dt = session.world.dt

        per_fish = [PerFishTrees(slot) for slot in slots]

        def shared(slots: list[TreeSlot] = slots, dt: float = dt) -> None:
            for slot in slots:
                slot.tick(dt)

        def separate(per_fish: list[PerFishTrees] = per_fish, dt: float = dt) -> None:
            for trees in per_fish:
                trees.tick(dt)

        ours = ctx.median_seconds(shared) / n * 1e6
        base = ctx.median_seconds(separate, repeats=3 if n > 500 else None) / n * 1e6
        yield Record(
            f"fish.trees.{n}", ours, "us/fish-tick", "per-fish trees (1st gen)", base, base / ours
        )


__all__ = ["bench_session", "first_generation", "scaled_aquarium"]
