"""btstudio's pytest plugin: fixtures for a team's own behaviour checks.

Registered through the ``pytest11`` entry point, so installing btstudio makes these
fixtures available in any test suite (nothing heavy is imported until a fixture is used):

``scenario_run``
    ``scenario_run(source, seeds=None)`` runs a scenario file (a path) or an inline
    scenario (a dict in the ``scenario/1`` format; relative paths resolve from ``base``,
    default the current folder) and returns a :class:`ScenarioCheck`: ``ok``, ``lines``,
    ``value(i)`` (worst seed's value of expectation ``i``) and ``verdicts``.
``session``
    ``session(aquarium=None, species=None, tree=None, seed=0, animate=False)`` builds an
    :class:`btstudio.engine.session.Session` on the given files (defaults: the shipped
    ones).
``studio``
    the real studio main window (needs pytest-qt's ``qtbot``); on Qt's ``offscreen``
    platform, where ``QOpenGLWidget`` has no context, the aquarium renders through the
    headless EGL renderer into an image.

A ten-line example (also a test of this plugin)::

    def test_tetras_eat(scenario_run):
        check = scenario_run({
            "btstudio": "scenario/1", "name": "tetras eat", "seconds": 10, "seeds": 2,
            "fish": {"neon_tetra": 6, "kuhli_loach": 0, "ram_cichlid": 0},
            "needs": {"neon_tetra": {"hunger": 0.9}},
            "events": [{"time": 1, "type": "drop_food", "point": [0.6, 0.48, 0.2],
                        "count": 20}],
            "expect": [{"species": "neon_tetra", "metric": "food_eaten", "at_least": 1}],
        })
        assert check.ok, "\\n".join(check.lines)
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import pytest

if TYPE_CHECKING:
    from btstudio.engine.session import Session
    from btstudio.scenario.results import ExpectationVerdict


@dataclass
class ScenarioCheck:
    """The outcome of one scenario over its seeds, as the ``scenario_run`` fixture gives."""

    verdicts: list[ExpectationVerdict]
    errors: list[str]

    @property
    def ok(self) -> bool:
        return not self.errors and all(v.ok for v in self.verdicts)

    @property
    def lines(self) -> list[str]:
        return [v.line() for v in self.verdicts] + self.errors

    def value(self, index: int) -> float | None:
        """The worst seed's value of expectation ``index``."""
        return self.verdicts[index].worst


def run_scenario_source(
    source: str | os.PathLike[str] | Mapping[str, Any],
    seeds: int | None = None,
    base: str | os.PathLike[str] | None = None,
) -> ScenarioCheck:
    """Run a scenario file or inline dict in this process (what ``scenario_run`` calls)."""
    import dataclasses

    import yaml

    from btstudio.scenario.results import verdicts
    from btstudio.scenario.run import run_scenario
    from btstudio.scenario.scenario_file import load_scenario, parse_scenario
    from btstudio.yamlio import LoadError, loads_located

    if isinstance(source, Mapping):
        text = yaml.safe_dump(dict(source), sort_keys=False)
        located = loads_located(text, "<inline scenario>")
        folder = Path(base) if base is not None else Path.cwd()
        scenario, problems = parse_scenario(located, folder / "inline.yaml")
        if problems or scenario is None:
            raise LoadError(problems or [located.problem((), "invalid scenario")])
    else:
        scenario = load_scenario(source)
    if seeds is not None:
        scenario = dataclasses.replace(scenario, seeds=tuple(range(seeds)))
    results = [run_scenario(scenario, seed)[0] for seed in scenario.seeds]
    found, errors = verdicts(scenario, results)
    return ScenarioCheck(found, [e.line() for e in errors])


@pytest.fixture
def scenario_run() -> Callable[..., ScenarioCheck]:
    """Run a scenario (file or inline dict) over its seeds: ``scenario_run(source)``."""
    return run_scenario_source


@pytest.fixture
def session() -> Callable[..., Session]:
    """Build an engine session: ``session(aquarium=None, species=None, tree=None, seed=0)``."""

    def make(
        aquarium: str | Path | None = None,
        species: str | Path | None = None,
        tree: str | Path | None = None,
        seed: int = 0,
        animate: bool = False,
    ) -> Session:
        from btstudio.engine.session import Session

        return Session.from_files(
            aquarium, species_dir=species, tree_path=tree, seed=seed, animate=animate
        )

    return make


@pytest.fixture
def studio(request: pytest.FixtureRequest) -> Iterator[Any]:
    """The studio's main window, shown, under pytest-qt (closed after the test)."""
    from btstudio.ui.app import build_window

    qtbot = request.getfixturevalue("qtbot")
    window = build_window()
    qtbot.addWidget(window)
    window.show()
    qtbot.waitExposed(window)
    yield window
    window.close()
