"""The native OpenGL window the aquarium view draws into (a ``QOpenGLWindow``).

Why not a ``QOpenGLWidget``: a GL widget renders into a framebuffer object that Qt then
composites, with the rest of the top-level window, in one more OpenGL pass before every
swap. On software OpenGL (llvmpipe) that composition cost ~20 ms of CPU per frame for an
empty 1280×720 view (measured: 32 ms per cleared frame against 10 ms for a native
window), and in the studio it redraws the whole main window each frame. A native window
in a ``QWidget.createWindowContainer`` draws straight into its own back buffer and swaps
it; the widgets around it stay plain raster widgets.

:class:`GLWindow` owns no state: it hands its GL callbacks and its input events to the
:class:`~.view.AquariumView` that created it, so the view keeps one set of handlers
(also reached directly by ``QTest`` on the view widget).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from PySide6.QtCore import QCoreApplication, QEvent, Qt
from PySide6.QtGui import QKeyEvent, QMouseEvent, QWheelEvent
from PySide6.QtOpenGL import QOpenGLWindow

if TYPE_CHECKING:
    from btstudio.ui.aquarium.view import AquariumView


class GLWindow(QOpenGLWindow):
    """Forwards GL callbacks and input to its view (see the module docstring)."""

    def __init__(self, view: AquariumView) -> None:
        super().__init__(QOpenGLWindow.UpdateBehavior.NoPartialUpdate)
        self.view = view

    def initializeGL(self) -> None:
        self.view.initializeGL()

    def resizeGL(self, width: int, height: int) -> None:
        self.view.resizeGL(width, height)

    def paintGL(self) -> None:
        self.view.paintGL()

    def mousePressEvent(self, event: QMouseEvent) -> None:
        self.view.setFocus(Qt.FocusReason.MouseFocusReason)
        self.view.mousePressEvent(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        self.view.mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        self.view.mouseReleaseEvent(event)

    def wheelEvent(self, event: QWheelEvent) -> None:
        self.view.wheelEvent(event)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        self._to_view(event)

    def keyReleaseEvent(self, event: QKeyEvent) -> None:
        self._to_view(event)

    def _to_view(self, event: QEvent) -> None:
        """Keys typed while the native window has the focus go to the view widget (and,
        unhandled, on to its parents, as any widget's keys do)."""
        QCoreApplication.sendEvent(self.view, event)
