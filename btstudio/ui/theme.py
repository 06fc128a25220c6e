"""Colours and fonts of the studio: one dark theme, colours by node kind and status."""

from __future__ import annotations

from PySide6.QtGui import QColor, QFont, QPalette
from PySide6.QtWidgets import QApplication

from btstudio.registry import NodeKind

BACKGROUND = QColor("#1e2127")
GRID_MINOR = QColor("#252930")
GRID_MAJOR = QColor("#2d323b")
NODE_BODY = QColor("#2c313a")
NODE_BODY_SELECTED = QColor("#343b47")
TEXT = QColor("#e6e9ef")
TEXT_DIM = QColor("#9aa3b2")
EDGE = QColor("#7a8494")
SELECTION = QColor("#ffcc4d")
ERROR = QColor("#ef5350")
DROP = QColor("#4dd0e1")
COMMENT = QColor("#8fbf8f")

KIND_COLOURS: dict[NodeKind | None, QColor] = {
    NodeKind.COMPOSITE: QColor("#3f7fd9"),
    NodeKind.DECORATOR: QColor("#9c6ade"),
    NodeKind.CONDITION: QColor("#e0a526"),
    NodeKind.ACTION: QColor("#36a86f"),
    None: QColor("#c0392b"),  # unknown type
}

KIND_GLYPHS: dict[NodeKind | None, str] = {
    NodeKind.COMPOSITE: "\u25a6",  # square with grid
    NodeKind.DECORATOR: "\u25c6",  # diamond
    NodeKind.CONDITION: "?",
    NodeKind.ACTION: "\u25b6",  # play
    None: "!",
}

STATUS_COLOURS: dict[str, QColor] = {
    "SUCCESS": QColor("#43c463"),
    "RUNNING": QColor("#f4b400"),
    "FAILED": QColor("#e5534b"),
    "ERROR": QColor("#d63bd6"),
}


BREAKPOINT = QColor("#e53935")


def blend(base: QColor, over: QColor, amount: float) -> QColor:
    """``base`` with ``amount`` (0..1) of ``over`` mixed in."""
    a = max(0.0, min(1.0, amount))
    return QColor(
        int(base.red() * (1 - a) + over.red() * a),
        int(base.green() * (1 - a) + over.green() * a),
        int(base.blue() * (1 - a) + over.blue() * a),
    )


def kind_colour(kind: NodeKind | None) -> QColor:
    return KIND_COLOURS.get(kind, KIND_COLOURS[None])


def ui_font(point_size: float = 9.5, bold: bool = False) -> QFont:
    font = QFont("DejaVu Sans")
    font.setPointSizeF(point_size)
    font.setBold(bold)
    return font


def apply_dark_palette(app: QApplication) -> None:
    """A dark Fusion palette like the editors designers know (Unreal, Groot2)."""
    app.setStyle("Fusion")
    pal = QPalette()
    pal.setColor(QPalette.ColorRole.Window, QColor("#262a31"))
    pal.setColor(QPalette.ColorRole.WindowText, TEXT)
    pal.setColor(QPalette.ColorRole.Base, QColor("#1f2228"))
    pal.setColor(QPalette.ColorRole.AlternateBase, QColor("#2a2e35"))
    pal.setColor(QPalette.ColorRole.ToolTipBase, QColor("#30343c"))
    pal.setColor(QPalette.ColorRole.ToolTipText, TEXT)
    pal.setColor(QPalette.ColorRole.Text, TEXT)
    pal.setColor(QPalette.ColorRole.PlaceholderText, TEXT_DIM)
    pal.setColor(QPalette.ColorRole.Button, QColor("#2f343c"))
    pal.setColor(QPalette.ColorRole.ButtonText, TEXT)
    pal.setColor(QPalette.ColorRole.Highlight, QColor("#3f7fd9"))
    pal.setColor(QPalette.ColorRole.HighlightedText, QColor("#ffffff"))
    pal.setColor(QPalette.ColorRole.Link, QColor("#6aa7ff"))
    for role in (
        QPalette.ColorRole.WindowText,
        QPalette.ColorRole.Text,
        QPalette.ColorRole.ButtonText,
    ):
        pal.setColor(QPalette.ColorGroup.Disabled, role, QColor("#6b7280"))
    app.setPalette(pal)
    app.setFont(ui_font(9.5))
