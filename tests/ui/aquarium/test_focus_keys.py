"""F follows the selected fish while the aquarium has focus; F on the canvas fits the tree."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import Qt
from PySide6.QtTest import QTest

from btstudio.ui.aquarium.panel import AquariumPanel
from btstudio.ui.aquarium.session_source import SessionSource


def test_f_follows_the_fish_in_the_aquarium_and_fits_the_tree_on_the_canvas(
    window, qtbot, monkeypatch
) -> None:  # type: ignore[no-untyped-def]
    panel = AquariumPanel(SessionSource.from_files(seed=4))
    window.place_aquarium(panel)
    qtbot.waitUntil(lambda: panel.view.renderer is not None, timeout=10000)
    view = panel.view
    view.pause()
    fits: list[str] = []
    original = window.on_view
    monkeypatch.setattr(window, "on_view", lambda name, *a: fits.append(name) or original(name, *a))
    window.activateWindow()
    qtbot.waitUntil(window.isActiveWindow, timeout=5000)
    view.select(3)
    start = view.camera.target.copy()
    view.setFocus()
    qtbot.waitUntil(view.hasFocus, timeout=2000)
    QTest.keyClick(view, Qt.Key.Key_F)
    assert view.following and fits == []
    fish = view.source.frame().fish.joints_of(3)[0]
    qtbot.waitUntil(lambda: np.linalg.norm(view.camera.target - fish) < 0.1, timeout=5000)
    assert np.linalg.norm(view.camera.target - start) > 0.01  # the camera moved to the fish

    canvas = window.tab().view
    canvas.setFocus()
    qtbot.waitUntil(canvas.hasFocus, timeout=2000)
    QTest.keyClick(canvas, Qt.Key.Key_F)
    assert fits == ["fit"]
    assert view.following  # the canvas's F left the aquarium's follow alone
