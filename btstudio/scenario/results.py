"""Folding the per-seed job results of scenarios into one verdict per expectation, the
printed lines of ``btstudio test`` and a JUnit XML report for CI systems."""

from __future__ import annotations

import os
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from dataclasses import dataclass

from btstudio.scenario.run import JobResult
from btstudio.scenario.scenario_file import Expectation, Scenario
from btstudio.yamlio import atomic_write_bytes


@dataclass
class ExpectationVerdict:
    """One expectation over all seeds: the worst seed's value and the failing seeds."""

    scenario: Scenario
    index: int
    expectation: Expectation
    worst: float | None
    worst_seed: int | None
    seeds: int
    failed_seeds: list[int]
    values: dict[int, float | None]
    failure_ticks: dict[int, int | None]
    seconds: float

    @property
    def ok(self) -> bool:
        return not self.failed_seeds

    def line(self) -> str:
        """``PASS feeding: neon_tetra food_eaten >= 3 (by 30 s): worst 12 (seed 4), 20/20``"""
        exp = self.expectation
        worst = "no data" if self.worst is None else f"{self.worst:g}"
        seed = "" if self.worst_seed is None else f" (seed {self.worst_seed})"
        held = self.seeds - len(self.failed_seeds)
        label = f" [{exp.name}]" if exp.name else ""
        return (
            f"{'PASS' if self.ok else 'FAIL'} {self.scenario.name}{label}: {exp.describe()}: "
            f"worst {worst}{seed}, {held}/{self.seeds} seeds"
        )


@dataclass
class ScenarioError:
    """A scenario whose run failed on some seed (not an expectation: the run itself)."""

    scenario: Scenario
    seed: int
    message: str

    def line(self) -> str:
        return f"ERROR {self.scenario.name} (seed {self.seed}): {self.message}"


def verdicts(
    scenario: Scenario, results: Sequence[JobResult]
) -> tuple[list[ExpectationVerdict], list[ScenarioError]]:
    """Fold one scenario's per-seed results (any order) into verdicts and run errors."""
    errors = [ScenarioError(scenario, r.seed, r.error) for r in results if r.error]
    good = sorted((r for r in results if not r.error), key=lambda r: r.seed)
    out: list[ExpectationVerdict] = []
    for i, exp in enumerate(scenario.expectations):
        worst: float | None = None
        worst_seed: int | None = None
        failed: list[int] = []
        values: dict[int, float | None] = {}
        ticks: dict[int, int | None] = {}
        for r in good:
            value = r.values[i]
            values[r.seed] = value
            ticks[r.seed] = r.failure_ticks[i]
            if not r.passed[i]:
                failed.append(r.seed)
            if _is_worse(exp, value, worst, worst_seed is None):
                worst, worst_seed = value, r.seed
        out.append(
            ExpectationVerdict(
                scenario=scenario,
                index=i,
                expectation=exp,
                worst=worst,
                worst_seed=worst_seed,
                seeds=len(good),
                failed_seeds=failed,
                values=values,
                failure_ticks=ticks,
                seconds=sum(r.wall_s for r in good),
            )
        )
    return out, errors


def _is_worse(exp: Expectation, value: float | None, worst: float | None, first: bool) -> bool:
    """Whether ``value`` is a worse outcome than ``worst`` (no data is the worst)."""
    if first or (value is None and worst is not None):
        return True
    if worst is None or value is None:
        return False
    return exp.worse(worst, value) != worst


def junit_xml(
    groups: Sequence[tuple[Scenario, list[ExpectationVerdict], list[ScenarioError]]],
) -> bytes:
    """A JUnit XML document: one ``testsuite`` per scenario, one ``testcase`` per
    expectation (``failure`` lists the failing seeds and values), run errors as
    ``error`` test cases."""
    root = ET.Element("testsuites", name="btstudio scenarios")
    total_tests = total_failures = total_errors = 0
    total_time = 0.0
    for scenario, verdict_list, errors in groups:
        suite_time = max((v.seconds for v in verdict_list), default=0.0)
        failures = sum(not v.ok for v in verdict_list)
        suite = ET.SubElement(
            root,
            "testsuite",
            name=scenario.name,
            tests=str(len(verdict_list) + len(errors)),
            failures=str(failures),
            errors=str(len(errors)),
            skipped="0",
            time=f"{suite_time:.3f}",
            file=os.fspath(scenario.source),
        )
        for v in verdict_list:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=scenario.name,
                name=v.expectation.name or v.expectation.describe(),
                file=os.fspath(scenario.source),
                line=str(v.expectation.line),
                time=f"{v.seconds / max(1, len(verdict_list)):.3f}",
            )
            if not v.ok:
                detail = ", ".join(
                    f"seed {s}: {v.values[s] if v.values[s] is not None else 'no data'}"
                    for s in v.failed_seeds
                )
                failure = ET.SubElement(case, "failure", message=v.line(), type="expectation")
                failure.text = detail
        for e in errors:
            case = ET.SubElement(
                suite,
                "testcase",
                classname=scenario.name,
                name=f"run on seed {e.seed}",
                time="0.000",
            )
            error = ET.SubElement(case, "error", message=e.message, type="run")
            error.text = e.message
        total_tests += len(verdict_list) + len(errors)
        total_failures += failures
        total_errors += len(errors)
        total_time += suite_time
    root.set("tests", str(total_tests))
    root.set("failures", str(total_failures))
    root.set("errors", str(total_errors))
    root.set("time", f"{total_time:.3f}")
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def write_junit(
    path: str, groups: Sequence[tuple[Scenario, list[ExpectationVerdict], list[ScenarioError]]]
) -> None:
    """Write :func:`junit_xml` atomically."""
    atomic_write_bytes(path, junit_xml(groups))
