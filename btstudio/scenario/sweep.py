"""Parameter sweeps: one scenario run over a grid of overridden parameters × its seeds.

Every grid point × seed is a :class:`~btstudio.scenario.run.Job` with overrides, run by
the same executors as ``btstudio test``. The result is a table with one row per run:
the varied values, the seed, each expectation's value and verdict, and every metric of
the whole run (``metric.species``), written as CSV; one PNG plot per expectation
(its value against the first varied parameter, the median over seeds as a line and the
seed spread as a band, one line per combination of the other parameters, the threshold
dashed); and the best setting per expectation (most seeds holding, then the best worst
value).
"""

from __future__ import annotations

import csv
import io
import itertools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

from btstudio.scenario.executors import Progress, run_jobs
from btstudio.scenario.run import Job, JobResult, build_session
from btstudio.scenario.scenario_file import Expectation, Scenario
from btstudio.yamlio import atomic_write_bytes, atomic_write_text

MAX_RUNS = 20_000


@dataclass
class SweepResult:
    """The runs of a sweep in grid order (seed fastest) and the grid itself."""

    scenario: Scenario
    keys: list[str]
    points: list[tuple[float, ...]]
    results: list[JobResult]

    def rows(self) -> list[dict[str, object]]:
        """One CSV row per run."""
        out: list[dict[str, object]] = []
        seeds = len(self.scenario.seeds)
        for i, r in enumerate(self.results):
            point = self.points[i // seeds]
            row: dict[str, object] = dict(zip(self.keys, point, strict=True))
            row["seed"] = r.seed
            row["error"] = r.error or ""
            for k, exp in enumerate(self.scenario.expectations):
                label = expectation_label(exp, k)
                row[label] = "" if r.error or r.values[k] is None else r.values[k]
                row[f"{label}.held"] = "" if r.error else int(r.passed[k])
            row.update(r.extra)
            out.append(row)
        return out

    def csv_text(self) -> str:
        rows = self.rows()
        columns: list[str] = []
        for row in rows:
            columns.extend(c for c in row if c not in columns)
        buffer = io.StringIO()
        writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
        writer.writeheader()
        for row in rows:
            writer.writerow({c: _cell(row.get(c, "")) for c in columns})
        return buffer.getvalue()

    def per_point(self, k: int) -> list[list[float | None]]:
        """Expectation ``k``'s values per grid point (one per seed)."""
        seeds = len(self.scenario.seeds)
        return [
            [None if r.error else r.values[k] for r in self.results[p * seeds : (p + 1) * seeds]]
            for p in range(len(self.points))
        ]

    def best(self, k: int) -> tuple[tuple[float, ...], int, float | None]:
        """(grid point, seeds holding, worst value) of the best setting for expectation k."""
        exp = self.scenario.expectations[k]
        seeds = len(self.scenario.seeds)
        best: tuple[tuple[float, ...], int, float | None] | None = None
        for p, point in enumerate(self.points):
            runs = self.results[p * seeds : (p + 1) * seeds]
            held = sum(1 for r in runs if not r.error and r.passed[k])
            values = [r.values[k] for r in runs if not r.error]
            worst: float | None = values[0] if values else None
            for v in values[1:]:
                worst = exp.worse(worst, v)
            if best is None or held > best[1] or (held == best[1] and _better(exp, worst, best[2])):
                best = (point, held, worst)
        assert best is not None
        return best


def _better(exp: Expectation, a: float | None, b: float | None) -> bool:
    """Whether worst value ``a`` beats ``b`` for this expectation."""
    if a is None:
        return False
    if b is None:
        return True
    if exp.op == "at_least":
        return a > b
    if exp.op == "at_most":
        return a < b
    return abs(a - exp.threshold) < abs(b - exp.threshold)


def _cell(value: object) -> object:
    if isinstance(value, float):
        return "" if math.isnan(value) else repr(value)
    return value


def expectation_label(exp: Expectation, index: int) -> str:
    """A CSV column name for an expectation (its ``name``, else metric and who)."""
    if exp.name:
        return exp.name
    what = f"{exp.metric}[{exp.branch}]" if exp.branch else exp.metric
    return f"e{index + 1}.{what}.{exp.species or 'all'}"


def grid(varies: Sequence[tuple[str, list[float]]]) -> list[tuple[float, ...]]:
    """The cartesian product of the varied values (first key slowest)."""
    return list(itertools.product(*(values for _, values in varies)))


def run_sweep(
    scenario: Scenario,
    varies: Sequence[tuple[str, list[float]]],
    workers: int | None = None,
    scheduler: str | None = None,
    progress: Progress | None = None,
) -> SweepResult:
    """Run the scenario at every grid point on each of its seeds."""
    keys = [k for k, _ in varies]
    if len(set(keys)) != len(keys):
        raise ValueError("each parameter may be varied once")
    points = grid(varies)
    if len(points) * len(scenario.seeds) > MAX_RUNS:
        raise ValueError(
            f"the sweep has {len(points) * len(scenario.seeds)} runs; at most "
            f"{MAX_RUNS} are allowed"
        )
    build_session(scenario, scenario.seeds[0], list(zip(keys, points[0], strict=True)))
    jobs = [
        Job(scenario.source, seed, p, tuple(zip(keys, point, strict=True)))
        for p, point in enumerate(points)
        for seed in scenario.seeds
    ]
    results = run_jobs(jobs, workers=workers, scheduler=scheduler, progress=progress)
    return SweepResult(scenario, keys, points, results)


def plot_png(sweep: SweepResult, k: int) -> bytes:
    """The PNG plot of expectation ``k`` against the first varied parameter."""
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib.figure import Figure

    exp = sweep.scenario.expectations[k]
    fig = Figure(figsize=(6.4, 4.0), dpi=100)
    ax = fig.add_subplot()
    values = sweep.per_point(k)
    others = sorted({p[1:] for p in sweep.points})
    for rest in others:
        xs, med, lo, hi = [], [], [], []
        for point, vals in zip(sweep.points, values, strict=True):
            if point[1:] != rest:
                continue
            finite = sorted(v for v in vals if v is not None)
            if not finite:
                continue
            xs.append(point[0])
            med.append(
                finite[len(finite) // 2]
                if len(finite) % 2
                else 0.5 * (finite[len(finite) // 2 - 1] + finite[len(finite) // 2])
            )
            lo.append(finite[0])
            hi.append(finite[-1])
        label = ", ".join(f"{key}={v:g}" for key, v in zip(sweep.keys[1:], rest, strict=True))
        line = ax.plot(xs, med, marker="o", label=label or "median over seeds")[0]
        ax.fill_between(xs, lo, hi, color=line.get_color(), alpha=0.2)
    ax.axhline(
        exp.threshold,
        color="#c0392b",
        linestyle="--",
        linewidth=1,
        label=f"{exp.op.replace('_', ' ')} {exp.threshold:g}",
    )
    ax.set_xlabel(sweep.keys[0])
    ax.set_ylabel(expectation_label(exp, k))
    ax.set_title(f"{sweep.scenario.name}: {exp.describe()}", fontsize=9)
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png")
    return buffer.getvalue()


def write_outputs(sweep: SweepResult, folder: Path) -> list[Path]:
    """Write ``<scenario>-sweep.csv`` and one PNG per expectation; the paths written."""
    folder.mkdir(parents=True, exist_ok=True)
    written = [folder / f"{sweep.scenario.name}-sweep.csv"]
    atomic_write_text(written[0], sweep.csv_text())
    for k, exp in enumerate(sweep.scenario.expectations):
        path = folder / f"{sweep.scenario.name}-{_file_part(expectation_label(exp, k))}.png"
        atomic_write_bytes(path, plot_png(sweep, k))
        written.append(path)
    return written


def _file_part(label: str) -> str:
    return "".join(c if c.isalnum() or c in "-_." else "_" for c in label)
