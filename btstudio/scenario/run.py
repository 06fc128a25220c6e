"""One job = one scenario run on one seed: build the engine session, step it, sample it,
and read every expectation. A pure function of (scenario file, seed): the same job gives
the same result in this process, a local worker pool or a Dask cluster.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from btstudio.doc.tree_file import load_tree
from btstudio.engine.loading import load_trees
from btstudio.engine.node_types import make_registry
from btstudio.engine.session import Session
from btstudio.fish.species import load_species_dir
from btstudio.project_files import TREES_DIR
from btstudio.scenario.evaluate import evaluate, whole_run_metrics, windows
from btstudio.scenario.overrides import apply_species, apply_steering
from btstudio.scenario.probe import Probe, ProbeSeries
from btstudio.scenario.scenario_file import Scenario, load_scenario


@dataclass(frozen=True)
class Job:
    """A scenario file and the seed to run it on (picklable, for any executor)."""

    scenario: str
    seed: int
    index: int = 0
    overrides: tuple[tuple[str, float], ...] = ()


@dataclass
class JobResult:
    """Per expectation of the scenario: its value on this seed and whether it held.

    ``failure_ticks[i]`` is the tick at which expectation ``i``'s worst window ends
    (where a recording of a failed run should open); ``None`` where it held.
    """

    scenario: str
    name: str
    seed: int
    values: list[float | None]
    passed: list[bool]
    failure_ticks: list[int | None]
    ticks: int
    fish: int
    wall_s: float
    error: str | None = None
    extra: dict[str, float] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.error is None and all(self.passed)


def build_session(
    scenario: Scenario, seed: int, overrides: Sequence[tuple[str, float]] = ()
) -> Session:
    """The engine session a scenario runs on ``seed`` (no animation: metrics only), with
    the sweep's parameter ``overrides`` applied (:mod:`btstudio.scenario.overrides`)."""
    registry = make_registry()
    species = apply_species(load_species_dir(scenario.species_dir), overrides)
    trees = load_trees(TREES_DIR, registry)
    tree_for: dict[str, str] = {}
    for name, path in scenario.tree_files.items():
        data = load_tree(path, registry)
        trees[data.name] = data
        tree_for[name] = data.name
    session = Session(
        scenario.aquarium,
        species,
        trees,
        registry=registry,
        seed=seed,
        tree_for=tree_for or None,
        events=scenario.events,
        animate=False,
    )
    changed = apply_steering(session.steering.profiles, overrides)
    if changed:
        session.steering.set_profiles(changed)
    return session


def run_scenario(
    scenario: Scenario, seed: int, overrides: Sequence[tuple[str, float]] = ()
) -> tuple[JobResult, ProbeSeries]:
    """Run ``scenario`` on ``seed``; the result and the sampled series."""
    start = time.perf_counter()
    session = build_session(scenario, seed, overrides)
    probe = Probe(session)
    ticks = int(round(scenario.seconds / session.world.dt))
    for _ in range(ticks):
        session.step()
        probe.sample()
    series = probe.series()
    values: list[float | None] = []
    passed: list[bool] = []
    failure_ticks: list[int | None] = []
    for exp in scenario.expectations:
        value = evaluate(exp, series)
        ok = exp.holds(value)
        values.append(value)
        passed.append(ok)
        spans = windows(exp, series)
        failure_ticks.append(None if ok else (max(b for _, b in spans) if spans else ticks))
    result = JobResult(
        scenario=scenario.source,
        name=scenario.name,
        seed=seed,
        values=values,
        passed=passed,
        failure_ticks=failure_ticks,
        ticks=ticks,
        fish=session.world.fish.n,
        wall_s=round(time.perf_counter() - start, 4),
    )
    return result, series


def run_job(job: Job) -> JobResult:
    """Load the job's scenario and run it (what every executor calls)."""
    scenario = load_scenario(Path(job.scenario))
    result, series = run_scenario(scenario, job.seed, job.overrides)
    if job.overrides:
        result.extra = whole_run_metrics(series)
    return result
