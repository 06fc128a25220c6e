"""Reading an expectation's metric over its window(s) of one sampled run.

A window ``(start, end]`` in seconds covers the steps whose end time lies in it: rows
``a = round(start / dt)`` (the state before) to ``b = round(end / dt)`` of the probe's
cumulative series, so a count is ``series[b] - series[a]`` and a mean is the ratio of
two such differences. A window after an event starts at the tick the event was applied
(``UserEvent.tick``). A window that runs past the end of the run is cut at the end.
"""

from __future__ import annotations

import math

import numpy as np

from btstudio.scenario.metrics import METRICS
from btstudio.scenario.probe import ProbeSeries
from btstudio.scenario.scenario_file import Expectation


def windows(exp: Expectation, probe: ProbeSeries) -> list[tuple[int, int]]:
    """The ``(a, b)`` row pairs the expectation reads (none: no matching event yet)."""
    last = probe.ticks
    w = exp.window
    if w.after_event is not None:
        span = int(round((w.within or 0.0) / probe.dt))
        return [
            (min(t, last), min(t + span, last)) for t in probe.event_ticks.get(w.after_event, [])
        ]
    a = min(int(round(w.start / probe.dt)), last)
    b = last if w.end is None else min(int(round(w.end / probe.dt)), last)
    return [(a, b)]


def value_in(exp: Expectation, probe: ProbeSeries, a: int, b: int) -> float | None:
    """The metric over rows ``(a, b]``; ``None`` when the window holds no data."""
    spec = METRICS[exp.metric]
    col = probe.column(exp.species)
    if spec.kind == "constant":
        return float(probe.counts[col])
    if b <= a:
        return None
    if exp.metric in ("share_in_branch", "seconds_in_branch"):
        series = probe.branches.get(exp.branch or "")
        inside = 0.0 if series is None else float(series[b, col] - series[a, col])
        if spec.kind == "fish_seconds":
            return inside * probe.dt
        total = float(probe.branch_total[b, col] - probe.branch_total[a, col])
        return inside / total if total > 0 else None
    if spec.kind == "delta":
        series = probe.series[exp.metric]
        return float(series[b, col] - series[a, col])
    if spec.kind == "max_run":
        streak = probe.series["corner_streak"][a + 1 : b + 1, col]
        inside = np.minimum(streak, np.arange(1, b - a + 1))
        return float(inside.max()) * probe.dt if inside.size else 0.0
    num_key, den_key = (
        (f"{exp.metric}.sum", "needs.n")
        if exp.metric in ("hunger", "stress", "fatigue")
        else (f"{exp.metric}.sum", f"{exp.metric}.n")
    )
    num = probe.series[num_key]
    den = probe.series[den_key]
    count = float(den[b, col] - den[a, col])
    return float(num[b, col] - num[a, col]) / count if count > 0 else None


def evaluate(exp: Expectation, probe: ProbeSeries) -> float | None:
    """The expectation's value on this run: the worst over its windows."""
    values = [value_in(exp, probe, a, b) for a, b in windows(exp, probe)]
    if not values:
        return None
    worst = values[0]
    for v in values[1:]:
        worst = exp.worse(worst, v)
    if worst is not None and not math.isfinite(worst):
        return None
    return None if worst is None else round(worst, 9)


def whole_run_metrics(probe: ProbeSeries) -> dict[str, float]:
    """Every metric over the whole run for every species and all fish, keyed
    ``metric.species`` (``metric[branch].species`` for the branch metrics) — the
    columns of a sweep's CSV."""
    out: dict[str, float] = {}
    whos: list[str | None] = [*probe.species, None]
    for name, spec in METRICS.items():
        branches = sorted(probe.branches) if spec.needs_branch else [None]
        for who in whos:
            if spec.all_fish_only and who is not None:
                continue
            for branch in branches:
                exp = Expectation(name, who, "at_least", 0.0, branch=branch)
                value = evaluate(exp, probe)
                label = f"{name}[{branch}]" if branch else name
                out[f"{label}.{who or 'all'}"] = math.nan if value is None else value
    return out
