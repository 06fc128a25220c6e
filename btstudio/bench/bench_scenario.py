"""Scenario runs (``btstudio test``): local pool vs one worker, Dask vs the local pool, and
the overhead each executor adds per job.

The workload is the shipped *tap and flight* scenario (12 tetras, 20 s) on 4 seeds
(2 in ``--quick``). The one-worker baseline runs the same jobs in this process; the pool
uses 2 spawned processes; Dask a ``LocalCluster`` of 2 single-threaded worker processes
on 127.0.0.1 (skipped when ``distributed`` is not installed). The per-job overhead is
measured on a 0.1 s scenario, where the simulation itself costs almost nothing.
"""

from __future__ import annotations

import dataclasses
import logging
import statistics
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path

from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.scenario.executors import run_jobs
from btstudio.scenario.run import Job
from btstudio.scenario.shipped import SCENARIOS_DIR

WORKLOAD = SCENARIOS_DIR / "tap_flight.yaml"
TINY = """btstudio: scenario/1
name: tiny
fish: {neon_tetra: 2, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 0, dwarf_gourami: 0}
seconds: 0.1
expect:
  - {all: true, metric: count, equals: 2}
"""


def _median(fn: Callable[[], object], repeats: int) -> float:
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


@benchmark("scenario.executors")
def bench_executors(ctx: BenchContext) -> Iterator[Record]:
    seeds = 2 if ctx.quick else 4
    repeats = 1 if ctx.quick else 3
    jobs = [Job(str(WORKLOAD), seed) for seed in range(seeds)]
    run_jobs(jobs[:1], workers=1)  # compile / cache warm-up
    one = _median(lambda: run_jobs(jobs, workers=1), repeats)
    two = _median(lambda: run_jobs(jobs, workers=2), repeats)
    yield Record(
        f"scenario.pool2.{seeds}_jobs",
        two,
        "s",
        baseline="1 worker (in process)",
        baseline_value=one,
        ratio=one / two,
        goal=">= 1.8x",
    )
    with tempfile.TemporaryDirectory() as folder:
        tiny = Path(folder) / "tiny.yaml"
        tiny.write_text(TINY, encoding="utf-8")
        tiny_jobs = [dataclasses.replace(Job(str(tiny), 0), seed=s) for s in range(8)]
        run_jobs(tiny_jobs[:1], workers=1)
        serial_tiny = _median(lambda: run_jobs(tiny_jobs, workers=1), repeats)
        pool_tiny = _median(lambda: run_jobs(tiny_jobs, workers=2), repeats)
        yield Record(
            "scenario.overhead_per_job.pool2",
            (pool_tiny - serial_tiny / 2) / len(tiny_jobs) * 1e3,
            "ms",
            goal="said (start-up of 2 spawned workers spread over 8 jobs)",
        )
        try:
            import distributed
        except ImportError:
            return
        logging.getLogger("distributed").setLevel(logging.ERROR)  # nanny chatter at close
        with distributed.LocalCluster(
            n_workers=2,
            threads_per_worker=1,
            processes=True,
            protocol="tcp",
            host="127.0.0.1",
            dashboard_address=None,
        ) as cluster:
            address = cluster.scheduler_address
            run_jobs(jobs[:2], scheduler=address)  # workers import and compile once
            dask = _median(lambda: run_jobs(jobs, scheduler=address), repeats)
            dask_tiny = _median(lambda: run_jobs(tiny_jobs, scheduler=address), repeats)
        yield Record(
            f"scenario.dask2.{seeds}_jobs",
            dask,
            "s",
            baseline="local pool, 2 workers",
            baseline_value=two,
            ratio=two / dask,
            goal="within 15 % of the local pool (ratio >= 0.87)",
        )
        yield Record(
            "scenario.overhead_per_job.dask2",
            (dask_tiny - serial_tiny / 2) / len(tiny_jobs) * 1e3,
            "ms",
            goal="said (warm workers on loopback)",
        )
