"""Qt pieces of the editor benchmarks (``btstudio/bench/bench_doc.py`` may not import Qt).

Builds a document's scene and draws it into an image, the way the canvas does, so the
benchmark measures what a designer waits for when opening or editing a tree.
"""

from __future__ import annotations

import os

from PySide6.QtCore import QRectF
from PySide6.QtGui import QImage, QPainter
from PySide6.QtWidgets import QApplication

from btstudio.doc.document import TreeDocument
from btstudio.ui.canvas.scene import TreeScene


def ensure_app() -> QApplication:
    """A QApplication; offscreen when no display is available (headless bench runs)."""
    app = QApplication.instance()
    if isinstance(app, QApplication):
        return app
    if not os.environ.get("DISPLAY") and not os.environ.get("WAYLAND_DISPLAY"):
        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
    return QApplication([])


def build_scene(doc: TreeDocument) -> TreeScene:
    """Cards, layout and edges of ``doc``."""
    return TreeScene(doc)


def draw(scene: TreeScene, size: tuple[int, int] = (1600, 1000)) -> QImage:
    """Paint the whole tree, fitted into an image of ``size`` (the 'fit' view)."""
    image = QImage(size[0], size[1], QImage.Format.Format_ARGB32_Premultiplied)
    painter = QPainter(image)
    scene.render(painter, QRectF(0, 0, size[0], size[1]), scene.itemsBoundingRect())
    painter.end()
    return image
