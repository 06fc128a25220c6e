"""Shared fixture of the aquarium view tests: a small threaded panel on screen."""

from __future__ import annotations

import pytest

from btstudio.ui.aquarium.panel import AquariumPanel
from btstudio.ui.aquarium.session_source import SessionSource


@pytest.fixture
def threaded_panel(qtbot):  # type: ignore[no-untyped-def]
    """A 480×270 panel of 12 fish (seed 7) whose simulation runs on its own thread."""
    panel = AquariumPanel(SessionSource.from_files(seed=7, fish_count=12), threaded=True)
    qtbot.addWidget(panel)
    panel.view.setFixedSize(480, 270)
    panel.show()
    qtbot.waitExposed(panel)
    return panel
