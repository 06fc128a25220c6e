"""Where scenario jobs run: this process, a local process pool, or a Dask cluster.

Every executor calls the same :func:`safe_run_job` on the same picklable :class:`Job`s
and the results are put back in job order, so the outcome is bit for bit the same
whatever runs it. The local pool forks where that is safe and cheap (no Qt loaded: the
workers inherit the imported modules) and spawns otherwise; a Dask cluster is reached
through ``distributed.Client(address)`` — its workers must see the same scenario,
aquarium, species and tree files (a shared folder).
Dask is optional (``pip install btstudio[distributed]``).
"""

from __future__ import annotations

import multiprocessing
import os
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed

from btstudio.scenario.run import Job, JobResult, run_job
from btstudio.yamlio import LoadError

Progress = Callable[[int, int], None]


def safe_run_job(job: Job) -> JobResult:
    """:func:`run_job`, with a failure of the run itself turned into a result."""
    try:
        return run_job(job)
    except LoadError as exc:
        message = "; ".join(exc.lines())
    except Exception as exc:  # noqa: BLE001 - one broken job must not end the others
        message = f"{type(exc).__name__}: {exc}"
    return JobResult(job.scenario, "", job.seed, [], [], [], 0, 0, 0.0, error=message)


def start_method() -> str:
    """``fork`` where it is safe and cheap (Linux, no Qt loaded: the workers inherit the
    imported modules and compiled kernels), else ``spawn`` (beside Qt's threads)."""
    if sys.platform.startswith("linux") and "PySide6" not in sys.modules:
        return "fork"
    return "spawn"


def default_workers() -> int:
    """The machine's cores (at least 1)."""
    return max(1, os.cpu_count() or 1)


def run_jobs(
    jobs: Sequence[Job],
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Progress | None = None,
) -> list[JobResult]:
    """Run ``jobs``; ``scheduler`` (``tcp://host:port``) sends them to Dask, otherwise
    ``workers`` local processes (1: in this process). Results come in job order."""
    if scheduler:
        return _run_dask(jobs, scheduler, progress)
    count = default_workers() if workers is None else workers
    if count <= 1 or len(jobs) <= 1:
        results = []
        for i, job in enumerate(jobs):
            results.append(safe_run_job(job))
            if progress:
                progress(i + 1, len(jobs))
        return results
    return _run_pool(jobs, count, progress)


def _run_pool(jobs: Sequence[Job], workers: int, progress: Progress | None) -> list[JobResult]:
    out: dict[int, JobResult] = {}
    context = multiprocessing.get_context(start_method())
    with ProcessPoolExecutor(max_workers=min(workers, len(jobs)), mp_context=context) as pool:
        futures = {pool.submit(safe_run_job, job): i for i, job in enumerate(jobs)}
        for future in as_completed(futures):
            out[futures[future]] = future.result()
            if progress:
                progress(len(out), len(jobs))
    return [out[i] for i in range(len(jobs))]


def _run_dask(jobs: Sequence[Job], address: str, progress: Progress | None) -> list[JobResult]:
    try:
        from distributed import Client
        from distributed import as_completed as dask_completed
    except ImportError as exc:
        raise RuntimeError(
            "--scheduler needs Dask distributed: pip install 'btstudio[distributed]'"
        ) from exc
    with Client(address, timeout="10s") as client:
        futures = client.map(safe_run_job, list(jobs), pure=False)
        index = {f.key: i for i, f in enumerate(futures)}
        out: dict[int, JobResult] = {}
        for future in dask_completed(futures):
            out[index[future.key]] = future.result()
            if progress:
                progress(len(out), len(jobs))
    return [out[i] for i in range(len(jobs))]
