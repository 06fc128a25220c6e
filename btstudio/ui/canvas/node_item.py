"""One node on the canvas: a card coloured by kind with type, name and key params."""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QRectF, Qt
from PySide6.QtGui import QBrush, QColor, QFont, QFontMetricsF, QPainter, QPainterPath, QPen
from PySide6.QtWidgets import (
    QGraphicsItem,
    QGraphicsSceneHoverEvent,
    QStyleOptionGraphicsItem,
    QWidget,
)

from btstudio.doc.tree_data import NodeData
from btstudio.registry import NodeSpec
from btstudio.ui import theme

HEADER_H = 20.0
LINE_H = 15.0
PAD = 8.0
MIN_W = 120.0
MAX_W = 260.0
LOD_TEXT = 0.35  # below this zoom, cards are drawn with their title only
OVERVIEW_TITLE_PX = 11.0  # on-screen height of that title
STATUS_TINT = 0.38  # how much of the status colour goes into a card's body
DIMMED_OPACITY = 0.35  # cards the selected fish did not visit this tick


def format_value(value: Any) -> str:
    """Short text of a parameter value for the card."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list):
        return "[" + ", ".join(format_value(v) for v in value) + "]"
    return str(value)


class NodeItem(QGraphicsItem):
    """A selectable card; its size follows its text (the layout asks :attr:`size`)."""

    _fonts: tuple[QFont, QFont, QFont] | None = None
    _metrics: tuple[QFontMetricsF, QFontMetricsF, QFontMetricsF] | None = None

    def __init__(self, node: NodeData, spec: NodeSpec | None):
        super().__init__()
        self.node_id = node.id
        self.setFlag(QGraphicsItem.GraphicsItemFlag.ItemIsSelectable, True)
        self.setAcceptHoverEvents(True)
        self.setZValue(1.0)
        self.problems: list[str] = []
        self.status: str | None = None
        self.dimmed = False  # statuses are shown and this node was not visited
        self.breakpoint: str | None = None  # None | "plain" | "conditional" | "disabled"
        self.order: int | None = None
        self.hidden_count = 0
        self.drop_highlight = False
        self.hovered = False
        self._rect = QRectF()
        self._in_scene = False
        self.update_from(node, spec)
        self._in_scene = True

    @classmethod
    def fonts(cls) -> tuple[QFont, QFont, QFont]:
        if cls._fonts is None:
            cls._fonts = (
                theme.ui_font(8.0, bold=True),
                theme.ui_font(9.5, bold=True),
                theme.ui_font(8.0),
            )
            cls._metrics = tuple(QFontMetricsF(f) for f in cls._fonts)  # type: ignore[assignment]
        return cls._fonts

    _widths: dict[tuple[int, str], float] = {}
    _comment_font: QFont | None = None

    @classmethod
    def comment_font(cls) -> QFont:
        if cls._comment_font is None:
            cls._comment_font = theme.ui_font(8.0)
            cls._comment_font.setItalic(True)
        return cls._comment_font

    @classmethod
    def text_width(cls, font: int, text: str) -> float:
        """Width of ``text`` in font 0 (header), 1 (title) or 2 (params), memoised:
        type names and parameter lines repeat across a tree."""
        key = (font, text)
        width = cls._widths.get(key)
        if width is None:
            if len(cls._widths) > 20_000:
                cls._widths.clear()
            width = cls.metrics()[font].horizontalAdvance(text)
            cls._widths[key] = width
        return width

    @classmethod
    def metrics(cls) -> tuple[QFontMetricsF, QFontMetricsF, QFontMetricsF]:
        cls.fonts()
        assert cls._metrics is not None
        return cls._metrics

    # ------------------------------------------------------------------ content
    def update_from(self, node: NodeData, spec: NodeSpec | None) -> None:
        """Take the node's current texts; recompute the size."""
        self.node_id = node.id
        self.kind = spec.kind if spec is not None else None
        self.type_text = node.type
        self.title = node.display_name
        self.lines: list[str] = []
        if spec is not None and spec.key_params:
            params = node.params
            for name in spec.key_params:
                if name in params:
                    value = params[name]
                else:
                    p = spec.param(name)
                    value = p.default if p is not None and not p.required else None
                if value is not None:
                    self.lines.append(f"{name}: {format_value(value)}")
        self.collapsed = bool(node.ui.get("collapsed")) and bool(node.children)
        self.hidden_count = sum(1 for _ in node.walk()) - 1 if self.collapsed else 0
        self.comment = str(node.ui.get("comment") or "")
        advance = self.text_width
        widths = [
            advance(0, f"\u25a6  {self.type_text}    00") + 2 * PAD + 8,
            advance(1, self.title) + 2 * PAD + 12,
        ]
        widths += [advance(2, ln) + 2 * PAD + 12 for ln in self.lines]
        width = min(MAX_W, max(MIN_W, *widths))
        height = HEADER_H + PAD / 2 + LINE_H + 2 + LINE_H * len(self.lines) + PAD / 2
        if self.comment:
            height += LINE_H
        if self.collapsed:
            height += 10
        rect = QRectF(0, 0, round(width), round(height))
        if rect != self._rect:
            if self._in_scene:
                self.prepareGeometryChange()
            self._rect = rect
        self._node, self._spec = node, spec
        self._tip_stale = True
        if self._in_scene:
            self.update()

    def hoverEnterEvent(self, event: QGraphicsSceneHoverEvent) -> None:
        if self._tip_stale:  # tooltips are built on demand: opening 500 nodes stays fast
            self.setToolTip(self._tooltip(self._node, self._spec))
            self._tip_stale = False
        self.hovered = True
        self.update()
        super().hoverEnterEvent(event)

    def hoverLeaveEvent(self, event: QGraphicsSceneHoverEvent) -> None:
        self.hovered = False
        self.update()
        super().hoverLeaveEvent(event)

    def _tooltip(self, node: NodeData, spec: NodeSpec | None) -> str:
        head = f"<b>{node.display_name}</b> &nbsp;<i>{node.type}</i> &nbsp;(id {node.id})"
        doc = spec.doc if spec is not None else "unknown node type"
        extra = "".join(f"<br><span style='color:#ef5350'>{p}</span>" for p in self.problems)
        note = f"<br><i>{self.comment}</i>" if self.comment else ""
        return f"{head}<br>{doc}{note}{extra}"

    @property
    def size(self) -> tuple[float, float]:
        return (self._rect.width(), self._rect.height())

    def set_problems(self, problems: list[str]) -> None:
        if problems != self.problems:
            self.problems = problems
            self._tip_stale = True
            self.update()

    def set_status(self, status: str | None, dimmed: bool = False) -> None:
        """This tick's status (tints the card, Groot-style); ``dimmed``: not visited."""
        if status != self.status or dimmed != self.dimmed:
            self.status = status
            self.dimmed = dimmed
            self.update()

    def set_breakpoint(self, marker: str | None) -> None:
        """The debugger's breakpoint marker on this card (not part of the tree)."""
        if marker != self.breakpoint:
            self.breakpoint = marker
            self.update()

    def set_drop_highlight(self, on: bool) -> None:
        if on != self.drop_highlight:
            self.drop_highlight = on
            self.update()

    # ------------------------------------------------------------------ geometry
    def boundingRect(self) -> QRectF:
        # the problem badge and the breakpoint marker stick out of the card by 7 px:
        # they must lie inside, or their pixels stay behind after a repaint
        return self._rect.adjusted(-9, -9, 9, 9)

    def shape(self) -> QPainterPath:
        path = QPainterPath()
        path.addRoundedRect(self._rect, 6, 6)
        return path

    # ------------------------------------------------------------------ drawing
    def _paint_overview(self, painter: QPainter, colour: QColor, body: QColor, lod: float) -> None:
        """Zoomed far out the card's small text is unreadable: draw it as coloured blocks
        with only its title, in a font that stays about 11 px high on screen."""
        rect = self._rect
        painter.setPen(Qt.PenStyle.NoPen)
        painter.fillRect(rect, body)
        painter.fillRect(QRectF(0, 0, rect.width(), HEADER_H), colour.darker(115))
        if lod > 0.08:
            font = QFont(self.fonts()[1])
            font.setPixelSize(max(1, int(OVERVIEW_TITLE_PX / lod)))
            painter.setFont(font)
            painter.setPen(QPen(theme.TEXT))
            metrics = QFontMetricsF(font)
            text = metrics.elidedText(self.title, Qt.TextElideMode.ElideRight, rect.width() - 4)
            painter.drawText(
                rect.adjusted(2, HEADER_H / 2, -2, 0), Qt.AlignmentFlag.AlignCenter, text
            )
        if self.status in theme.STATUS_COLOURS:
            painter.fillRect(
                QRectF(0, HEADER_H, 6, rect.height() - HEADER_H), theme.STATUS_COLOURS[self.status]
            )
        outline = (
            theme.SELECTION
            if self.isSelected()
            else theme.DROP
            if self.drop_highlight
            else theme.ERROR
            if self.problems
            else None
        )
        if outline is not None:
            painter.setPen(QPen(outline, 4.0))
            painter.setBrush(Qt.BrushStyle.NoBrush)
            painter.drawRect(rect)

    def paint(
        self, painter: QPainter, option: QStyleOptionGraphicsItem, widget: QWidget | None = None
    ) -> None:
        rect = self._rect
        colour = theme.kind_colour(self.kind)
        body = theme.NODE_BODY_SELECTED if self.isSelected() else theme.NODE_BODY
        if self.status in theme.STATUS_COLOURS:  # tinted by this tick's status
            body = theme.blend(body, theme.STATUS_COLOURS[self.status], STATUS_TINT)
        if self.dimmed:
            painter.setOpacity(DIMMED_OPACITY)
        lod = option.levelOfDetailFromTransform(painter.worldTransform())
        if lod < LOD_TEXT:
            self._paint_overview(painter, colour, body, lod)
            self._paint_breakpoint(painter)
            return
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        painter.setPen(Qt.PenStyle.NoPen)
        painter.setBrush(QBrush(body))
        painter.drawRoundedRect(rect, 6, 6)
        header = QPainterPath()
        header.addRoundedRect(QRectF(0, 0, rect.width(), HEADER_H + 6), 6, 6)
        clip = QPainterPath()
        clip.addRect(QRectF(0, 0, rect.width(), HEADER_H))
        painter.setBrush(QBrush(colour.darker(115)))
        painter.drawPath(header.intersected(clip))
        if self.status in theme.STATUS_COLOURS:
            painter.setBrush(QBrush(theme.STATUS_COLOURS[self.status]))
            painter.drawRoundedRect(QRectF(0, HEADER_H, 5, rect.height() - HEADER_H), 2, 2)
        head, title, small = self.fonts()
        painter.setPen(QPen(QColor("#ffffff")))
        painter.setFont(head)
        glyph = theme.KIND_GLYPHS.get(self.kind, "!")
        painter.drawText(
            QRectF(PAD, 0, rect.width() - 2 * PAD, HEADER_H),
            Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft,
            f"{glyph}  {self.type_text}",
        )
        if self.order is not None:
            painter.drawText(
                QRectF(PAD, 0, rect.width() - 2 * PAD, HEADER_H),
                Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignRight,
                str(self.order),
            )
        y = HEADER_H + PAD / 2
        painter.setPen(QPen(theme.TEXT))
        painter.setFont(title)
        m_head, m_title, m_small = self.metrics()
        elide = m_title.elidedText(self.title, Qt.TextElideMode.ElideRight, rect.width() - 2 * PAD)
        painter.drawText(
            QRectF(PAD, y, rect.width() - 2 * PAD, LINE_H + 2), Qt.AlignmentFlag.AlignVCenter, elide
        )
        y += LINE_H + 2
        painter.setFont(small)
        painter.setPen(QPen(theme.TEXT_DIM))
        metrics = m_small
        for line in self.lines:
            text = metrics.elidedText(line, Qt.TextElideMode.ElideRight, rect.width() - 2 * PAD)
            painter.drawText(
                QRectF(PAD, y, rect.width() - 2 * PAD, LINE_H), Qt.AlignmentFlag.AlignVCenter, text
            )
            y += LINE_H
        if self.comment:
            painter.setPen(QPen(theme.COMMENT))
            painter.setFont(self.comment_font())
            text = metrics.elidedText(
                f"\u201c{self.comment}\u201d", Qt.TextElideMode.ElideRight, rect.width() - 2 * PAD
            )
            painter.drawText(
                QRectF(PAD, y, rect.width() - 2 * PAD, LINE_H), Qt.AlignmentFlag.AlignVCenter, text
            )
            painter.setFont(small)
        if self.collapsed:
            painter.setPen(QPen(colour.lighter(130)))
            painter.drawText(
                QRectF(0, rect.height() - 14, rect.width(), 12),
                Qt.AlignmentFlag.AlignCenter,
                f"\u25bc +{self.hidden_count}",
            )
        # Outline: selection > drop target > problem > kind.
        painter.setBrush(Qt.BrushStyle.NoBrush)
        if self.isSelected():
            pen = QPen(theme.SELECTION, 2.5)
        elif self.status in theme.STATUS_COLOURS:
            pen = QPen(theme.STATUS_COLOURS[self.status], 2.5)
        elif self.drop_highlight:
            pen = QPen(theme.DROP, 2.5)
        elif self.problems:
            pen = QPen(theme.ERROR, 2.0, Qt.PenStyle.DashLine)
        elif self.hovered:
            pen = QPen(colour.lighter(150), 2.0)
        else:
            pen = QPen(colour, 1.2)
        painter.setPen(pen)
        painter.drawRoundedRect(rect, 6, 6)
        if self.problems:
            painter.setPen(Qt.PenStyle.NoPen)
            painter.setBrush(QBrush(theme.ERROR))
            badge = QRectF(rect.width() - 9, -7, 16, 16)
            painter.drawEllipse(badge)
            painter.setPen(QPen(QColor("#ffffff")))
            painter.setFont(head)
            painter.drawText(badge, Qt.AlignmentFlag.AlignCenter, "!")
        self._paint_breakpoint(painter)

    def _paint_breakpoint(self, painter: QPainter) -> None:
        """A red dot on the card's top-left corner (ring: disabled; "?": conditional)."""
        if self.breakpoint is None:
            return
        painter.setOpacity(1.0)
        painter.setRenderHint(QPainter.RenderHint.Antialiasing, True)
        dot = QRectF(-7, -7, 16, 16)
        if self.breakpoint == "disabled":
            painter.setPen(QPen(theme.BREAKPOINT, 2.0))
            painter.setBrush(Qt.BrushStyle.NoBrush)
        else:
            painter.setPen(QPen(QColor("#ffffff"), 1.2))
            painter.setBrush(QBrush(theme.BREAKPOINT))
        painter.drawEllipse(dot)
        if self.breakpoint == "conditional":
            painter.setPen(QPen(QColor("#ffffff")))
            painter.setFont(self.fonts()[0])
            painter.drawText(dot, Qt.AlignmentFlag.AlignCenter, "?")
