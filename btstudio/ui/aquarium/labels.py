"""Fish labels (running action and needs) drawn with QPainter over the GL image.

The live view draws them every frame through :class:`LabelSprites`: each text is laid
out and painted once into a small image (the same :func:`paint_labels` drawing), and a
frame draws that image: one textured quad, where text and a rounded box through Qt's
OpenGL paint engine cost about a millisecond of the frame.
"""

from __future__ import annotations

import math

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QFontMetricsF, QGuiApplication, QImage, QPainter

LABEL_BG = QColor(10, 20, 28, 190)
LABEL_FG = QColor(235, 245, 250)


def _font() -> QFont:
    font = QFont()
    font.setPointSizeF(8.5)
    return font


def _box(metrics: QFontMetricsF, text: str) -> tuple[float, float]:
    """Width and height of a label's box."""
    lines = text.split("\n")
    return max(metrics.horizontalAdvance(line) for line in lines) + 10, metrics.height() * len(
        lines
    ) + 6


def paint_labels(painter: QPainter, labels: list[tuple[float, float, str]]) -> None:
    """Draw each label as a small rounded box centred above its pixel anchor."""
    font = _font()
    painter.setFont(font)
    metrics = QFontMetricsF(font)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    for x, y, text in labels:
        w, h = _box(metrics, text)
        rect = QRectF(x - w / 2, y - h - 4, w, h)
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(LABEL_BG)
        painter.drawRoundedRect(rect, 4, 4)
        painter.setPen(LABEL_FG)
        painter.drawText(rect, int(Qt.AlignmentFlag.AlignCenter), text)
        painter.drawLine(QPointF(x, y - 4), QPointF(x, y))


class LabelSprites:
    """Labels painted once per text into cached images, then drawn as images (see the
    module docstring); a few dozen texts are kept (the needs change as the fish live)."""

    LIMIT = 64

    def __init__(self) -> None:
        self._metrics = QFontMetricsF(_font())
        self._images: dict[tuple[str, float], tuple[QImage, float, float]] = {}
        self.painted = 0  # texts laid out and painted (tests count them)

    def _sprite(self, text: str, ratio: float) -> tuple[QImage, float, float]:
        """The label's image and where its anchor lies in it (logical pixels)."""
        key = (text, ratio)
        hit = self._images.get(key)
        if hit is not None:
            return hit
        w, h = _box(self._metrics, text)
        width, height = math.ceil(w) + 4, math.ceil(h) + 8
        image = QImage(
            max(1, round(width * ratio)),
            max(1, round(height * ratio)),
            QImage.Format.Format_ARGB32_Premultiplied,
        )
        image.setDevicePixelRatio(ratio)
        image.fill(Qt.GlobalColor.transparent)
        ax, ay = width / 2, height - 2.0
        painter = QPainter(image)
        paint_labels(painter, [(ax, ay, text)])
        painter.end()
        if len(self._images) >= self.LIMIT:
            self._images.clear()
        self._images[key] = (image, ax, ay)
        self.painted += 1
        return image, ax, ay

    def paint(
        self, painter: QPainter, labels: list[tuple[float, float, str]], ratio: float = 1.0
    ) -> None:
        """Draw the labels (as :func:`paint_labels` does) from their cached images."""
        for x, y, text in labels:
            image, ax, ay = self._sprite(text, ratio)
            painter.drawImage(QPointF(round(x - ax), round(y - ay)), image)


def draw_labels_on_image(image: np.ndarray, labels: list[tuple[float, float, str]]) -> np.ndarray:
    """The (H, W, 3) image with labels painted on (needs a Qt GUI application; made if absent)."""
    if QGuiApplication.instance() is None:
        import os

        os.environ.setdefault("QT_QPA_PLATFORM", "offscreen")
        _APP.append(QGuiApplication([]))
    h, w, _ = image.shape
    data = np.ascontiguousarray(image)
    qimage = QImage(data.data, w, h, 3 * w, QImage.Format.Format_RGB888).copy()
    painter = QPainter(qimage)
    paint_labels(painter, labels)
    painter.end()
    qimage = qimage.convertToFormat(QImage.Format.Format_RGB888)
    ptr = qimage.constBits()
    out = np.frombuffer(ptr, np.uint8, count=qimage.sizeInBytes()).reshape(h, qimage.bytesPerLine())
    return out[:, : w * 3].reshape(h, w, 3).copy()


_APP: list[QGuiApplication] = []
