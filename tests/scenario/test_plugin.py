"""The pytest plugin a team uses in its own repository: the documented example runs as
written (taken from the plugin's docstring, so the docs cannot drift), offscreen."""

from __future__ import annotations

import re

import pytest

import btstudio.testing

pytest_plugins = ["pytester"]


def _documented_example() -> str:
    doc = btstudio.testing.__doc__ or ""
    block = doc.split("A ten-line example (also a test of this plugin)::")[1]
    lines = []
    for line in block.splitlines()[1:]:
        if line and not line.startswith("    "):
            break
        lines.append(line[4:])
    return "\n".join(lines).strip() + "\n"


def test_the_documented_example_passes_offscreen(
    pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch
) -> None:
    code = _documented_example()
    assert code.startswith("def test_tetras_eat(scenario_run):")
    assert len(code.strip().splitlines()) <= 11
    pytester.makepyfile(test_team=code)
    pytester.makepyfile(
        test_team_fails="""
def test_a_wrong_expectation_fails(scenario_run):
    check = scenario_run({"btstudio": "scenario/1", "name": "x", "seconds": 1, "seeds": 1,
                          "fish": {"neon_tetra": 2, "kuhli_loach": 0},
                          "expect": [{"all": True, "metric": "count", "equals": 99}]})
    assert not check.ok
    assert check.value(0) == 11.0  # 2 tetras, 2 plecos, 4 rams, 3 gouramis
    assert check.lines[0].startswith("FAIL x: all fish count == 99")

def test_session_fixture(session):
    s = session(seed=3)
    s.step()
    assert s.tick == 1 and s.world.fish.n == 35
"""
    )
    monkeypatch.setenv("QT_QPA_PLATFORM", "offscreen")
    result = pytester.runpytest_subprocess("-q", "-p", "no:cacheprovider", "-p", "no:xvfb")
    result.assert_outcomes(passed=3)
    assert re.search(r"3 passed", result.stdout.str())
