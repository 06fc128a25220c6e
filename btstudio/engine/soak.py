"""Soak runs: long headless runs that must stay physical (issue 15).

``make soak`` runs :data:`SOAK_RUNS` (an hour of the default aquarium at 50 fish, ten
minutes at 500) and prints each run's figures; the test suite runs a five-minute version
(``tests/engine/test_soak.py``). A run passes when :func:`soak_problems` finds nothing:
no NaN, no fish outside the tank, no obstacle penetration and no fish in a corner zone
longer than :data:`MAX_CORNER_S` at a time. ``last_line_projections`` says how often the
integrator's last line (:func:`~btstudio.sim.motion_kernels.project_out`) had to put a
fish back outside decoration or glass that steering let it touch: it keeps the first
three figures at 0 whatever steering does, so it is printed next to them.
"""

from __future__ import annotations

import sys
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, TextIO

if TYPE_CHECKING:
    from btstudio.engine.session import Session

MAX_CORNER_S = 3.0  # the longest a fish may stay in a corner zone


@dataclass(frozen=True)
class SoakRun:
    """One long run: ``seconds`` of simulated time of the default aquarium at ``fish``."""

    name: str
    seconds: float
    fish: int
    seed: int | None = None


SOAK_RUNS = (SoakRun("1 h at 50 fish", 3600.0, 50), SoakRun("10 min at 500 fish", 600.0, 500))

FIGURES = (
    "nan_count",
    "outside_tank",
    "obstacle_penetrations",
    "max_corner_stuck_s",
    "last_line_projections",
    "ticks",
    "wall_s",
)


def soak_session(run: SoakRun) -> Session:
    """The session of ``run``: the default aquarium at ``run.fish`` fish, behaviour trees,
    no animation."""
    from btstudio.engine.loading import load_session_inputs
    from btstudio.engine.session import Session

    aquarium, species, trees, _ = load_session_inputs()
    return Session(aquarium, species, trees, seed=run.seed, fish_count=run.fish, animate=False)


def soak_report(run: SoakRun) -> dict[str, Any]:
    """The ``btstudio sim`` report of ``run``."""
    from btstudio.engine.sim_report import run_session_report

    return run_session_report(soak_session(run), run.seconds)


def soak_problems(report: dict[str, Any]) -> list[str]:
    """What in ``report`` breaks the soak criteria (empty: the run stayed physical)."""
    out = [
        f"{key} = {report[key]} (must be 0)"
        for key in ("nan_count", "outside_tank", "obstacle_penetrations")
        if report[key] != 0
    ]
    if report["max_corner_stuck_s"] > MAX_CORNER_S:
        out.append(
            f"max_corner_stuck_s = {report['max_corner_stuck_s']} (must be <= {MAX_CORNER_S:g})"
        )
    return out


def main(stream: TextIO = sys.stdout) -> int:
    """Run every soak run, print its figures and problems; 1 if any run failed."""
    failed = False
    for run in SOAK_RUNS:
        print(f"{run.name}: {run.seconds:g} s simulated ...", file=stream, flush=True)
        report = soak_report(run)
        for key in FIGURES:
            print(f"  {key}: {report[key]}", file=stream)
        problems = soak_problems(report)
        for line in problems:
            print(f"  FAIL {line}", file=stream)
        print("  ok" if not problems else "  FAILED", file=stream, flush=True)
        failed = failed or bool(problems)
    return 1 if failed else 0


if __name__ == "__main__":
    raise SystemExit(main())
