"""Fish labels (running action and needs) drawn with QPainter over the GL image."""

from __future__ import annotations

import numpy as np
from PySide6.QtCore import QPointF, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QFontMetricsF, QGuiApplication, QImage, QPainter

LABEL_BG = QColor(10, 20, 28, 190)
LABEL_FG = QColor(235, 245, 250)


def paint_labels(painter: QPainter, labels: list[tuple[float, float, str]]) -> None:
    """Draw each label as a small rounded box centred above its pixel anchor."""
    font = QFont()
    font.setPointSizeF(8.5)
    painter.setFont(font)
    metrics = QFontMetricsF(font)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
    for x, y, text in labels:
        lines = text.split("\n")
        w = max(metrics.horizontalAdvance(line) for line in lines) + 10
        h = metrics.height() * len(lines) + 6
        rect = QRectF(x - w / 2, y - h - 4, w, h)
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(LABEL_BG)
        painter.drawRoundedRect(rect, 4, 4)
        painter.setPen(LABEL_FG)
        painter.drawText(rect, int(Qt.AlignmentFlag.AlignCenter), text)
        painter.drawLine(QPointF(x, y - 4), QPointF(x, y))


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
