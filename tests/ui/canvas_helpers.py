"""Helpers that drive the canvas the way a user does (mouse on the viewport, drops)."""

from __future__ import annotations

from PySide6.QtCore import QPoint, QPointF, Qt
from PySide6.QtGui import QDropEvent
from PySide6.QtTest import QTest

from btstudio.ui.editor_tab import EditorTab
from btstudio.ui.palette import palette_mime


def node_point(tab: EditorTab, node_id: str, fx: float = 0.5, fy: float = 0.5) -> QPoint:
    """Viewport point at the fraction (fx, fy) of a node's card."""
    rect = tab.scene.items_by_id[node_id].sceneBoundingRect().adjusted(4, 4, -4, -4)
    scene = QPointF(rect.left() + rect.width() * fx, rect.top() + rect.height() * fy)
    return tab.view.mapFromScene(scene)


def scene_to_view(tab: EditorTab, x: float, y: float) -> QPoint:
    return tab.view.mapFromScene(QPointF(x, y))


def click(tab: EditorTab, point: QPoint, modifiers=Qt.KeyboardModifier.NoModifier) -> None:  # type: ignore[no-untyped-def]
    QTest.mouseClick(tab.view.viewport(), Qt.MouseButton.LeftButton, modifiers, point)


def drag(tab: EditorTab, start: QPoint, end: QPoint, steps: int = 6) -> None:
    """Press at ``start``, move in steps, release at ``end`` (left button)."""
    viewport = tab.view.viewport()
    QTest.mousePress(viewport, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, start)
    for k in range(1, steps + 1):
        p = start + (end - start) * (k / steps)
        QTest.mouseMove(viewport, p)
    QTest.mouseRelease(viewport, Qt.MouseButton.LeftButton, Qt.KeyboardModifier.NoModifier, end)


def drop_type(tab: EditorTab, type_name: str, point: QPoint) -> bool:
    """Deliver a palette drop (the palette's own mime data) to the canvas drop handler."""
    mime = palette_mime(type_name)
    event = QDropEvent(
        QPointF(point),
        Qt.DropAction.CopyAction,
        mime,
        Qt.MouseButton.LeftButton,
        Qt.KeyboardModifier.NoModifier,
    )
    tab.view.dropEvent(event)
    return event.isAccepted()
