"""The Feed tool: the kind chooser picks flakes or pellets (and the tool), a click drops
that kind where clicked, and a click past the live-food limit is refused with the reason
under the view (nothing dropped, no event recorded)."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtCore import QPoint, Qt
from PySide6.QtTest import QTest

from btstudio.render.camera import project
from btstudio.sim.food import FLAKES, PELLETS
from btstudio.ui.aquarium.panel import AquariumPanel
from btstudio.ui.aquarium.session_source import SessionSource
from btstudio.ui.aquarium.view import FEED_COUNT
from btstudio.yamlio.limits import FOOD_ALIVE_MAX


@pytest.fixture
def panel(qtbot):  # type: ignore[no-untyped-def]
    p = AquariumPanel(SessionSource.from_files(seed=4))
    qtbot.addWidget(p)
    p.view.setFixedSize(800, 450)
    p.show()
    qtbot.waitExposed(p)
    p.view.pause()
    p.view.set_preset("top")
    return p


def _click(view, point: np.ndarray) -> None:  # type: ignore[no-untyped-def]
    px, _ = project(
        np.asarray(point)[None],
        view.camera.view_projection(view.width(), view.height()),
        view.width(),
        view.height(),
    )
    at = QPoint(int(round(px[0, 0])), int(round(px[0, 1])))
    QTest.mouseClick(view, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, at)


def test_the_kind_chooser_picks_the_feed_tool_and_what_it_drops(panel) -> None:  # type: ignore[no-untyped-def]
    view, box = panel.view, panel.feed_kind
    assert [box.itemText(i) for i in range(box.count())] == ["Flakes", "Pellets"]
    assert view.tool == "select" and view.feed_kind == "flakes"
    box.activated.emit(1)
    assert view.tool == "feed" and view.feed_kind == "pellets"
    assert panel.actions_by_name["tool.feed"].isChecked()
    _click(view, np.array([0.35, 0.5, 0.15]))
    view.step_once()
    food = view.source.world.food
    assert food.kind.tolist() == [PELLETS] * FEED_COUNT
    box.activated.emit(0)
    _click(view, np.array([0.8, 0.5, 0.3]))
    view.step_once()
    assert food.kind.tolist() == [PELLETS] * FEED_COUNT + [FLAKES] * FEED_COUNT
    flakes = food.position[food.kind == FLAKES]
    assert np.allclose(flakes[:, 1], view.source.world.tank.size[1] - food.radius[-1])
    assert np.linalg.norm(flakes[:, [0, 2]].mean(axis=0) - [0.8, 0.3]) < 0.03
    assert [e.kind for e in view.source.events] == ["pellets", "flakes"]


def test_a_feed_click_past_the_live_food_limit_is_refused_with_the_reason(panel, qtbot) -> None:  # type: ignore[no-untyped-def]
    view = panel.view
    source = view.source
    assert source.session.drop_food([0.6, 0.3, 0.2], FOOD_ALIVE_MAX - 2) is None
    view.set_tool("feed")
    with qtbot.waitSignal(view.feedRefused, timeout=2000) as refused:
        _click(view, np.array([0.35, 0.5, 0.15]))
    expected = (
        f"food refused: at most {FOOD_ALIVE_MAX} items may be in the water at once "
        f"({FOOD_ALIVE_MAX - 2} now, {FEED_COUNT} more asked)"
    )
    assert refused.args == [expected]
    view.step_once()
    assert source.world.food.alive_count == FOOD_ALIVE_MAX - 2
    assert len(source.events) == 1  # only the test's own drop
    assert panel.status.text() == expected
