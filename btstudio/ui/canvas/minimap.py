"""Overlays of the tree canvas: a minimap of the whole tree and the status legend.

The :class:`Minimap` is a second, non-interactive view of the same scene, fitted to the
whole tree, with the main view's visible area drawn as a frame; a click or drag in it
moves the main view there. It sits in the canvas' bottom-right corner and hides itself
while the whole tree is visible anyway.

The :class:`StatusLegend` explains the card tints (SUCCESS / RUNNING / FAILED / ERROR,
dimmed = not visited) while the canvas shows a fish's statuses.
"""

from __future__ import annotations

from PySide6.QtCore import QPointF, QRect, QRectF, Qt, QTimer
from PySide6.QtGui import QColor, QMouseEvent, QPainter, QPen, QWheelEvent
from PySide6.QtWidgets import QGraphicsView, QLabel, QWidget

from btstudio.ui import theme

MINIMAP_SIZE = (200, 130)
MARGIN = 8


class Minimap(QGraphicsView):
    """The whole tree with the main view's viewport (see the module docstring)."""

    def __init__(self, main: QGraphicsView) -> None:
        super().__init__(main.scene(), main)
        self.main = main
        self.setObjectName("canvas.minimap")
        self.setFixedSize(*MINIMAP_SIZE)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setInteractive(False)
        self.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        self.setRenderHint(QPainter.RenderHint.Antialiasing, False)
        self.setStyleSheet("border: 1px solid #3b4252; background: #151a22;")
        self.setBackgroundBrush(QColor("#151a22"))
        self._refit = QTimer(self)
        self._refit.setSingleShot(True)
        self._refit.setInterval(60)
        self._refit.timeout.connect(self.refit)
        for bar in (main.horizontalScrollBar(), main.verticalScrollBar()):
            bar.valueChanged.connect(lambda _v: self.viewport().update())
        main.scene().changed.connect(lambda _r: self._refit.start())

    def tree_rect(self) -> QRectF:
        return self.scene().itemsBoundingRect().adjusted(-20, -20, 20, 20)

    def visible_rect(self) -> QRectF:
        """The main view's visible scene area."""
        return self.main.mapToScene(self.main.viewport().rect()).boundingRect()

    def refit(self) -> None:
        """Fit the whole tree; hide when the main view shows all of it anyway."""
        rect = self.tree_rect()
        if rect.isEmpty():
            self.hide()
            return
        self.setSceneRect(rect)
        self.fitInView(rect, Qt.AspectRatioMode.KeepAspectRatio)
        self.setVisible(not self.visible_rect().contains(rect))
        self.viewport().update()

    def drawBackground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        painter.fillRect(QRectF(rect), QColor("#151a22"))

    def drawForeground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        painter.setPen(QPen(theme.SELECTION, 0))
        painter.setBrush(QColor(255, 255, 255, 28))
        painter.drawRect(self.visible_rect())

    def _move_main(self, event: QMouseEvent) -> None:
        self.main.centerOn(self.mapToScene(event.position().toPoint()))
        self.refit()

    def mousePressEvent(self, event: QMouseEvent) -> None:
        self._move_main(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if event.buttons() & Qt.MouseButton.LeftButton:
            self._move_main(event)

    def wheelEvent(self, event: QWheelEvent) -> None:
        event.ignore()  # zooming happens in the main view

    def place(self) -> None:
        parent = self.parentWidget()
        if parent is not None:
            self.move(
                parent.width() - self.width() - MARGIN, parent.height() - self.height() - MARGIN
            )


class StatusLegend(QLabel):
    """What the card tints mean (shown while a fish's statuses are on the canvas)."""

    def __init__(self, parent: QWidget) -> None:
        super().__init__(parent)
        self.setObjectName("canvas.legend")
        swatches = "".join(
            f"<span style='color:{c.name()}'>\u25a0</span>&nbsp;{name.lower()}&nbsp;&nbsp;"
            for name, c in theme.STATUS_COLOURS.items()
        )
        self.setText(f"{swatches}<span style='color:#6b7280'>\u25a0</span>&nbsp;not visited")
        self.setStyleSheet(
            "background: rgba(21, 26, 34, 220); padding: 3px 6px; border: 1px solid #3b4252;"
        )
        self.adjustSize()
        self.hide()

    def place(self) -> None:
        """Bottom-left (the tree's root is at the top, the minimap bottom-right)."""
        parent = self.parentWidget()
        if parent is not None:
            self.move(MARGIN, parent.height() - self.height() - MARGIN)


def scene_point(view: QGraphicsView, x: float, y: float) -> QPointF:
    """The scene point under a viewport point (tests and the minimap use it)."""
    return view.mapToScene(int(x), int(y))
