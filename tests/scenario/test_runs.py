"""Scenario runs: probe values equal the engine's own counters, and every executor —
this process, a local pool, a Dask cluster on loopback — gives the same results."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scenario_helpers import ONLY_TETRAS, write_scenario

from btstudio.scenario.executors import run_jobs
from btstudio.scenario.probe import Probe
from btstudio.scenario.run import Job, build_session, run_scenario
from btstudio.scenario.scenario_file import load_scenario

BODY = f"""fish: {ONLY_TETRAS}
needs: {{neon_tetra: {{hunger: 0.9}}}}
seconds: 3
seeds: 3
events:
  - {{time: 0.5, type: drop_food, point: [0.6, 0.45, 0.22], count: 10}}
  - {{time: 1.5, type: tap, point: [0.6, 0.3, 0.45], strength: 2}}
expect:
  - {{species: neon_tetra, metric: flee_events, at_least: 1, after_event: tap, within: 1}}
  - {{species: neon_tetra, metric: share_in_branch, branch: flee, at_most: 0, to: 1.5}}
  - {{species: neon_tetra, metric: hunger, at_least: 0.85, to: 0.5}}
  - {{all: true, metric: outside_tank, equals: 0}}
"""


def test_the_probe_agrees_with_the_engine_and_start_needs_apply(tmp_path: Path) -> None:
    scenario = load_scenario(write_scenario(tmp_path, BODY))
    session = build_session(scenario, 1)
    assert np.all(session.fish_world.needs.hunger == 0.9)
    probe = Probe(session)
    for _ in range(90):
        session.step()
        probe.sample()
    series = probe.series()
    assert series.ticks == 90 and series.event_ticks["tap"] == [session.events[1].tick]
    flights = int(session.fish_world.counters["flee_events"].sum())
    assert series.series["flee_events"][-1, 0] == flights > 0
    branches = session.stats.branches(0)
    total = series.branch_total[-1, 0]
    for name, share in branches.items():
        assert series.branches[name][-1, 0] / total == pytest.approx(share, abs=1e-6)
    result, _ = run_scenario(scenario, 1)
    assert result.ok, result
    assert result.values[0] is not None and result.values[0] >= 1
    assert result.values[1] == 0 and result.values[2] >= 0.85


def test_the_same_jobs_give_the_same_results_in_process_and_in_a_pool(tmp_path: Path) -> None:
    path = write_scenario(tmp_path, BODY)
    jobs = [Job(str(path), seed) for seed in (0, 1, 2)]
    serial = run_jobs(jobs, workers=1)
    pooled = run_jobs(jobs, workers=2)
    assert [r.values for r in serial] == [r.values for r in pooled]
    assert [r.seed for r in pooled] == [0, 1, 2]
    assert all(r.error is None and len(r.values) == 4 for r in serial)


def test_a_dask_cluster_on_loopback_gives_the_same_results(tmp_path: Path) -> None:
    distributed = pytest.importorskip("distributed")
    path = write_scenario(tmp_path, BODY)
    jobs = [Job(str(path), seed) for seed in (0, 2)]
    serial = run_jobs(jobs, workers=1)
    with distributed.LocalCluster(
        n_workers=1,
        threads_per_worker=1,
        processes=False,
        protocol="tcp",
        host="127.0.0.1",
        dashboard_address=None,
    ) as cluster:
        address = cluster.scheduler_address
        assert address.startswith("tcp://127.0.0.1:")
        remote = run_jobs(jobs, scheduler=address)
    assert [r.values for r in remote] == [r.values for r in serial]
    assert [r.passed for r in remote] == [r.passed for r in serial]


def test_a_run_that_breaks_becomes_an_error_result_not_a_crash(tmp_path: Path) -> None:
    path = write_scenario(tmp_path, BODY)
    broken = Job(str(tmp_path / "gone.yaml"), 0)
    good, bad = run_jobs([Job(str(path), 0), broken], workers=1)
    assert good.error is None
    assert bad.error is not None and "gone.yaml" in bad.error and not bad.ok
