"""The benchmark harness behind ``btstudio bench``.

Benchmarks live in ``btstudio/bench/bench_<area>.py`` modules and register with the
:func:`benchmark` decorator. Each yields :class:`Record` objects; timings are medians of
repeated runs (:meth:`BenchContext.median_seconds`), baselines run in the same process
right beside what they are compared with, and ``ratio`` is baseline time over ours
(above 1 means we are faster).
"""

from __future__ import annotations

import fnmatch
import importlib
import json
import statistics
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import asdict, dataclass

from btstudio.yamlio import atomic_write_text

AREAS = ("cli", "bt", "sim", "anim", "fish", "doc", "engine", "scenario", "ui")


@dataclass
class Record:
    """One printed figure; ``name`` starts with its area (``bt.``, ``sim.`` ...)."""

    name: str
    value: float
    unit: str
    baseline: str | None = None
    baseline_value: float | None = None
    ratio: float | None = None
    goal: str | None = None


@dataclass
class BenchContext:
    """What a benchmark gets: whether to run the short version, and timing helpers."""

    quick: bool = False

    @property
    def repeats(self) -> int:
        return 3 if self.quick else 7

    def median_seconds(
        self, fn: Callable[[], object], repeats: int | None = None, number: int = 1
    ) -> float:
        """Median wall time of one call of ``fn`` over ``repeats`` runs of ``number`` calls."""
        fn()  # warm-up: imports, caches, JIT-like numpy dispatch
        samples = []
        for _ in range(repeats or self.repeats):
            start = time.perf_counter()
            for _ in range(number):
                fn()
            samples.append((time.perf_counter() - start) / number)
        return statistics.median(samples)


BenchFn = Callable[[BenchContext], Iterable[Record]]
_BENCHMARKS: dict[str, BenchFn] = {}


def benchmark(name: str) -> Callable[[BenchFn], BenchFn]:
    """Register a benchmark function under ``name`` (e.g. ``"bt.tick"``)."""

    def register(fn: BenchFn) -> BenchFn:
        _BENCHMARKS[name] = fn
        return fn

    return register


def discover() -> dict[str, BenchFn]:
    """Import every area's benchmark module that exists and return all benchmarks."""
    for area in AREAS:
        module = f"btstudio.bench.bench_{area}"
        try:
            importlib.import_module(module)
        except ModuleNotFoundError as exc:
            if exc.name != module:
                raise
    return dict(_BENCHMARKS)


def _matches(pattern: str | None, name: str) -> bool:
    if not pattern:
        return True
    return pattern in name or fnmatch.fnmatch(name, pattern)


def format_row(record: Record) -> str:
    ratio = f"{record.ratio:8.2f}x" if record.ratio is not None else " " * 9
    base = ""
    if record.baseline is not None and record.baseline_value is not None:
        base = f"  vs {record.baseline} {record.baseline_value:,.4g}"
    goal = f"  goal: {record.goal}" if record.goal else ""
    return f"{record.name:<44} {record.value:>14,.4g} {record.unit:<14} {ratio}{base}{goal}"


def run_suite(only: str | None = None, quick: bool = False, json_path: str | None = None) -> int:
    """Run the selected benchmarks, print a table, optionally write JSON; exit code."""
    context = BenchContext(quick=quick)
    records: list[Record] = []
    selected = {n: fn for n, fn in discover().items() if _matches(only, n)}
    if not selected:
        sys.stderr.write(f"btstudio bench: no benchmark matches {only!r}\n")
        return 1
    print(f"{'benchmark':<44} {'value':>14} {'unit':<14} {'ratio':>9}")
    failed = []
    for name, fn in selected.items():
        try:
            for record in fn(context):
                records.append(record)
                print(format_row(record), flush=True)
        except Exception as exc:  # noqa: BLE001 - one broken benchmark must not hide the rest
            failed.append(name)
            sys.stderr.write(f"btstudio bench: {name} failed: {type(exc).__name__}: {exc}\n")
    if json_path:
        atomic_write_text(json_path, json.dumps([asdict(r) for r in records], indent=2) + "\n")
    return 1 if failed else 0
