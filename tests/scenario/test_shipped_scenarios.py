"""The shipped scenarios pass: CI runs every one on seed 0 (the full 20 seeds each file
names is ``btstudio test`` without ``--seeds``)."""

from __future__ import annotations

from btstudio.scenario.shipped import SCENARIOS_DIR
from btstudio.scenario.suite import run_suite


def test_every_shipped_scenario_holds_on_seed_zero() -> None:
    files = sorted(SCENARIOS_DIR.glob("*.yaml"))
    outcome = run_suite(files, seeds=1, workers=2)
    assert len(outcome.groups) == len(files) >= 8
    assert outcome.ok, "\n".join(outcome.lines())
    assert sum(len(vs) for _, vs, _ in outcome.groups) >= 20
