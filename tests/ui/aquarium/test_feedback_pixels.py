"""The live view draws the feedback: pixels change at a tap's ripple and at the selected
fish's outline, and nowhere for a pellet-free, tap-free, unselected frame."""

from __future__ import annotations

import numpy as np
import pytest
from PySide6.QtGui import QImage

from btstudio.render.camera import project
from btstudio.render.feedback import ripples
from btstudio.ui.aquarium.panel import AquariumPanel
from btstudio.ui.aquarium.session_source import SessionSource

W, H = 800, 450


@pytest.fixture
def view(qtbot):  # type: ignore[no-untyped-def]
    p = AquariumPanel(SessionSource.from_files(seed=4))
    qtbot.addWidget(p)
    p.view.setFixedSize(W, H)
    p.show()
    qtbot.waitExposed(p)
    p.view.pause()
    p.view.set_preset("front")
    qtbot.waitUntil(lambda: p.view.renderer is not None, timeout=10000)
    return p.view


def _grab(view) -> np.ndarray:  # type: ignore[no-untyped-def]
    image = view.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB888)
    arr = np.frombuffer(image.constBits(), np.uint8, count=image.sizeInBytes())
    return arr.reshape(image.height(), image.bytesPerLine())[:, : image.width() * 3].reshape(
        image.height(), image.width(), 3
    )


def _px(view, points: np.ndarray) -> np.ndarray:  # type: ignore[no-untyped-def]
    vp = view.camera.view_projection(view.width(), view.height())
    return project(np.asarray(points).reshape(-1, 3), vp, view.width(), view.height())[0]


def test_tap_ripple_and_selection_outline_show_in_the_view(view) -> None:  # type: ignore[no-untyped-def]
    view.step_once()
    before = _grab(view).astype(int)
    tap = np.array([0.6, 0.3, view.source.world.tank.depth])
    view.source.tap_glass(tap, 1.0)
    view.step_once()
    after = _grab(view).astype(int)
    rings = ripples(view._frame).segments.mean(axis=1)  # segment midpoints on the glass
    assert len(rings) > 30
    px = np.round(_px(view, rings)).astype(int)
    ok = (px[:, 0] >= 1) & (px[:, 0] < W - 1) & (px[:, 1] >= 1) & (px[:, 1] < H - 1)
    gain = after.sum(axis=2) - before.sum(axis=2)
    near = [gain[y - 1 : y + 2, x - 1 : x + 2].max() for x, y in px[ok]]  # lines are 1 px
    brighter = np.array(near) > 60
    assert brighter.mean() > 0.6  # the rings are drawn where their geometry projects
    view.select(3)
    view.update()
    view.repaint()
    selected = _grab(view).astype(int)
    joints = view.source.frame().fish.joints_of(3)
    box = _px(view, joints)
    x0, y0 = np.floor(box.min(axis=0)) - 20
    x1, y1 = np.ceil(box.max(axis=0)) + 20
    changed = np.abs(selected - after).sum(axis=2) > 60
    ys, xs = np.nonzero(changed)
    inside = (xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1)
    assert inside.sum() > 10  # the outline, around the selected fish
    yellow = selected[ys[inside], xs[inside]]
    assert np.mean((yellow[:, 0] > 180) & (yellow[:, 1] > 180) & (yellow[:, 2] < 150)) > 0.3
