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


def test_the_studio_fixture_shows_the_aquarium_offscreen(
    pytester: pytest.Pytester, monkeypatch: pytest.MonkeyPatch
) -> None:
    """On Qt's offscreen platform (no X server, no GL context for a QOpenGLWidget) the
    studio's aquarium renders through headless EGL into an image widget."""
    pytester.makepyfile(
        test_team_studio="""
import numpy as np
from PySide6.QtGui import QGuiApplication

def test_studio_offscreen(studio, qtbot):
    assert QGuiApplication.platformName() == "offscreen"
    view = studio.aquarium_panel.view
    assert type(view).__name__ == "ImageAquariumView"
    qtbot.waitUntil(lambda: view.paints >= 3, timeout=20000)
    image = view.image.convertToFormat(view.image.Format.Format_RGB888)
    w, h = image.width(), image.height()
    rgb = np.frombuffer(image.constBits(), np.uint8, h * image.bytesPerLine())
    rgb = rgb.reshape(h, image.bytesPerLine())[:, : 3 * w].reshape(h, w, 3)
    assert w > 100 and h > 100
    assert len(np.unique(rgb.reshape(-1, 3), axis=0)) > 50  # tank, sand, fish: not uniform
    assert rgb.std() > 10
    shown = view.grab().toImage()  # the widget paints the rendered image
    assert shown.pixelColor(w // 2, h // 2) == view.image.pixelColor(w // 2, h // 2)
    tab = studio.tab()  # the tree canvas, with the default tree's nodes
    assert tab is not None and tab.view.isVisible() and len(tab.view.scene().items()) > 5
    studio.grab().save("studio_offscreen.png")
"""
    )
    monkeypatch.setenv("QT_QPA_PLATFORM", "offscreen")
    result = pytester.runpytest_subprocess("-q", "-p", "no:cacheprovider", "-p", "no:xvfb")
    result.assert_outcomes(passed=1)
    assert (pytester.path / "studio_offscreen.png").stat().st_size > 10_000
