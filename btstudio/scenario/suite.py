"""Running a set of scenario files over their seeds and folding the outcome (what
``btstudio test``, the studio's Scenarios tab and the pytest plugin share)."""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from btstudio.scenario.executors import Progress, run_jobs
from btstudio.scenario.results import ExpectationVerdict, ScenarioError, verdicts
from btstudio.scenario.run import Job, JobResult
from btstudio.scenario.scenario_file import Scenario, load_scenario


@dataclass
class SuiteOutcome:
    """Per scenario: its verdicts and run errors; plus the recordings written."""

    groups: list[tuple[Scenario, list[ExpectationVerdict], list[ScenarioError]]]
    results: list[JobResult]
    recordings: dict[tuple[str, int], Path] = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return all(all(v.ok for v in vs) and not errs for _, vs, errs in self.groups)

    def lines(self) -> list[str]:
        out: list[str] = []
        for _, vs, errs in self.groups:
            out.extend(v.line() for v in vs)
            out.extend(e.line() for e in errs)
        failed = sum(not v.ok for _, vs, _ in self.groups for v in vs)
        total = sum(len(vs) for _, vs, _ in self.groups)
        errors = sum(len(errs) for _, _, errs in self.groups)
        runs = len(self.results)
        out.append(
            f"{total - failed} passed, {failed} failed ({len(self.groups)} scenarios, "
            f"{runs} runs{f', {errors} run errors' if errors else ''})"
        )
        for path in self.recordings.values():
            out.append(f"recording of a failing run: {path}")
        return out


def load_all(files: Sequence[str | Path], seeds: int | None = None) -> list[Scenario]:
    """Load every scenario (raises LoadError at the first broken file, all its problems);
    ``seeds`` replaces each scenario's seeds by 0..seeds-1."""
    scenarios = [load_scenario(f) for f in files]
    if seeds is not None:
        scenarios = [dataclasses.replace(s, seeds=tuple(range(seeds))) for s in scenarios]
    return scenarios


def run_suite(
    files: Sequence[str | Path],
    seeds: int | None = None,
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Progress | None = None,
    record_failures: str | Path | None = None,
) -> SuiteOutcome:
    """Run every scenario × seed and fold the results."""
    scenarios = load_all(files, seeds)
    jobs: list[Job] = []
    for k, sc in enumerate(scenarios):
        jobs.extend(Job(sc.source, seed, k) for seed in sc.seeds)
    results = run_jobs(jobs, workers=workers, scheduler=scheduler, progress=progress)
    groups = []
    for k, sc in enumerate(scenarios):
        mine = [r for j, r in zip(jobs, results, strict=True) if j.index == k]
        vs, errs = verdicts(sc, mine)
        groups.append((sc, vs, errs))
    outcome = SuiteOutcome(groups, results)
    if record_failures is not None:
        from btstudio.scenario.failure_recordings import record_failures as record

        outcome.recordings = record(groups, Path(record_failures))
    return outcome
