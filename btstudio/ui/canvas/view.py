"""TreeView: pan, zoom, fit, rubber-band selection, node drags and palette drops.

The view never edits the document itself: a finished gesture becomes one command that
it hands to ``push`` (the tab's command stack), and the scene follows the events.
"""

from __future__ import annotations

from collections.abc import Callable

from PySide6.QtCore import QPoint, QPointF, QRect, QRectF, Qt, Signal
from PySide6.QtGui import (
    QContextMenuEvent,
    QDragEnterEvent,
    QDragMoveEvent,
    QDropEvent,
    QKeyEvent,
    QMouseEvent,
    QPainter,
    QPen,
    QResizeEvent,
    QWheelEvent,
)
from PySide6.QtWidgets import QGraphicsView, QMenu

from btstudio.doc import edits
from btstudio.doc.commands import Command, Macro, SetUi
from btstudio.doc.document import EditError
from btstudio.doc.layout import Orientation
from btstudio.doc.subtree_edits import add_subtree_node
from btstudio.ui import theme
from btstudio.ui.canvas.drop import DropTarget, find_drop_target
from btstudio.ui.canvas.minimap import Minimap, StatusLegend
from btstudio.ui.canvas.node_item import NodeItem
from btstudio.ui.canvas.scene import TreeScene

READABLE_ZOOM = 0.5  # Fit Tree never zooms out further: card titles stay readable

NODE_TYPE_MIME = "application/x-btstudio-node-type"
SUBTREE_FILE_MIME = "application/x-btstudio-subtree-file"  # a tree file path, with "SubTree"
DRAG_THRESHOLD = 6


class TreeView(QGraphicsView):
    """The canvas widget of one tab."""

    message = Signal(str)  # user-facing notes (refused drops ...) for the status bar
    node_activated = Signal(str)  # a card was double-clicked (the window focuses its name)

    def __init__(self, scene: TreeScene, push: Callable[[Command], object]):
        super().__init__(scene)
        self.tree_scene = scene
        self.push = push
        self.setRenderHints(QPainter.RenderHint.Antialiasing | QPainter.RenderHint.TextAntialiasing)
        self.setDragMode(QGraphicsView.DragMode.RubberBandDrag)
        self.setRubberBandSelectionMode(Qt.ItemSelectionMode.IntersectsItemShape)
        self.setTransformationAnchor(QGraphicsView.ViewportAnchor.AnchorUnderMouse)
        self.setViewportUpdateMode(QGraphicsView.ViewportUpdateMode.SmartViewportUpdate)
        self.setAcceptDrops(True)
        self.setHorizontalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setVerticalScrollBarPolicy(Qt.ScrollBarPolicy.ScrollBarAlwaysOff)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self._pan_from: QPoint | None = None
        self._space = False
        self._press: tuple[QPointF, NodeItem] | None = None
        self._dragging: list[str] | None = None
        self._drag_start: dict[str, QPointF] = {}
        self._highlight: NodeItem | None = None
        self._fitted = False
        self.navigate: Callable[[str], object] | None = None  # arrow keys (set by the tab)
        self.context_menu: Callable[[str | None], QMenu | None] | None = None
        self.minimap = Minimap(self)
        self.legend = StatusLegend(self)
        scene.statuses_shown.connect(self.legend.setVisible)

    # ------------------------------------------------------------------ zoom / pan
    @property
    def zoom(self) -> float:
        return self.transform().m11()

    def set_zoom(self, factor: float) -> None:
        factor = max(0.1, min(4.0, factor))
        self.scale(factor / self.zoom, factor / self.zoom)
        self.minimap.refit()

    def zoom_by(self, step: float) -> None:
        self.set_zoom(self.zoom * step)

    def fit(self) -> None:
        """Fit Tree: the whole tree when it fits at a readable zoom, else the top of it
        at that zoom (the minimap shows the rest); never magnified above 120 %."""
        self.fit_readable(READABLE_ZOOM)

    def fit_all(self) -> None:
        """Show the whole tree, however small (never magnified above 120 %)."""
        rect = self.tree_scene.itemsBoundingRect().adjusted(-40, -40, 40, 40)
        if rect.isEmpty():
            return
        self.setSceneRect(rect.adjusted(-2000, -2000, 2000, 2000))
        self.fitInView(rect, Qt.AspectRatioMode.KeepAspectRatio)
        if self.zoom > 1.2:
            self.set_zoom(1.2)
        self.centerOn(rect.center())

    def fit_readable(self, min_zoom: float = 0.6) -> None:
        """Fit the tree, but never below ``min_zoom``: a big tree opens at a readable
        size with its root at the top, as Groot2 and Unreal open large graphs."""
        self.fit_all()
        if self.zoom >= min_zoom:
            return
        self.set_zoom(min_zoom)
        root = self.tree_scene.items_by_id.get(self.tree_scene.doc.root.id)
        if root is None:
            return
        box = root.sceneBoundingRect()
        visible = self.mapToScene(self.viewport().rect()).boundingRect()
        if self.tree_scene.orientation is Orientation.TOP_DOWN:
            self.centerOn(box.center().x(), box.top() - 30 + visible.height() / 2)
        else:
            self.centerOn(box.left() - 30 + visible.width() / 2, box.center().y())

    def jump_to(self, node_id: str) -> None:
        item = self.tree_scene.items_by_id.get(node_id)
        if item is not None:
            self.ensure_scene_rect()
            self.centerOn(item.sceneBoundingRect().center())

    def ensure_scene_rect(self) -> None:
        rect = self.tree_scene.itemsBoundingRect().adjusted(-2000, -2000, 2000, 2000)
        self.setSceneRect(rect.united(self.sceneRect()))

    def wheelEvent(self, event: QWheelEvent) -> None:
        if event.modifiers() & Qt.KeyboardModifier.ShiftModifier:
            super().wheelEvent(event)
            return
        steps = event.angleDelta().y() / 120.0
        if steps:
            self.zoom_by(1.15**steps)

    def drawBackground(self, painter: QPainter, rect: QRectF | QRect) -> None:
        rect = QRectF(rect)
        painter.fillRect(rect, theme.BACKGROUND)
        if self.zoom < 0.35:
            return
        for step, colour in ((20, theme.GRID_MINOR), (100, theme.GRID_MAJOR)):
            painter.setPen(QPen(colour, 0))
            left = int(rect.left()) - int(rect.left()) % step
            top = int(rect.top()) - int(rect.top()) % step
            x = float(left)
            while x < rect.right():
                painter.drawLine(QPointF(x, rect.top()), QPointF(x, rect.bottom()))
                x += step
            y = float(top)
            while y < rect.bottom():
                painter.drawLine(QPointF(rect.left(), y), QPointF(rect.right(), y))
                y += step

    def resizeEvent(self, event: QResizeEvent) -> None:
        super().resizeEvent(event)
        self.minimap.place()
        self.legend.place()
        self.minimap.refit()

    def scrollContentsBy(self, dx: int, dy: int) -> None:
        super().scrollContentsBy(dx, dy)
        self.minimap.viewport().update()

    def showEvent(self, event) -> None:
        super().showEvent(event)
        if not self._fitted:
            self._fitted = True
            self.fit_readable()

    # ------------------------------------------------------------------ mouse
    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.MiddleButton or (
            event.button() == Qt.MouseButton.LeftButton and self._space
        ):
            self._pan_from = event.position().toPoint()
            self.viewport().setCursor(Qt.CursorShape.ClosedHandCursor)
            return
        if event.button() == Qt.MouseButton.LeftButton:
            item = self.tree_scene.node_at(self.mapToScene(event.position().toPoint()))
            if item is not None:
                self._press = (self.mapToScene(event.position().toPoint()), item)
                if not item.isSelected():
                    if not event.modifiers() & (
                        Qt.KeyboardModifier.ControlModifier | Qt.KeyboardModifier.ShiftModifier
                    ):
                        self.tree_scene.clearSelection()
                    item.setSelected(True)
                elif event.modifiers() & Qt.KeyboardModifier.ControlModifier:
                    item.setSelected(False)
                    self._press = None
                return
        super().mousePressEvent(event)

    def mouseDoubleClickEvent(self, event: QMouseEvent) -> None:
        item = self.tree_scene.node_at(self.mapToScene(event.position().toPoint()))
        if item is not None and event.button() == Qt.MouseButton.LeftButton:
            self.tree_scene.select_ids([item.node_id])
            self.node_activated.emit(item.node_id)
            return
        super().mouseDoubleClickEvent(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if self._pan_from is not None:
            delta = event.position().toPoint() - self._pan_from
            self._pan_from = event.position().toPoint()
            self.horizontalScrollBar().setValue(self.horizontalScrollBar().value() - delta.x())
            self.verticalScrollBar().setValue(self.verticalScrollBar().value() - delta.y())
            return
        if self._press is not None:
            scene_pos = self.mapToScene(event.position().toPoint())
            start, _item = self._press
            if self._dragging is None:
                moved = (scene_pos - start).manhattanLength() * self.zoom
                if moved < DRAG_THRESHOLD:
                    return
                self._begin_drag()
            self._drag_to(scene_pos - start, scene_pos)
            return
        super().mouseMoveEvent(event)

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        if self._pan_from is not None:
            self._pan_from = None
            self.viewport().unsetCursor()
            return
        if self._press is not None:
            scene_pos = self.mapToScene(event.position().toPoint())
            start, _item = self._press
            self._press = None
            if self._dragging is not None:
                self._finish_drag(scene_pos - start, scene_pos)
            return
        super().mouseReleaseEvent(event)

    def keyPressEvent(self, event: QKeyEvent) -> None:
        if event.key() == Qt.Key.Key_Space and not event.isAutoRepeat():
            self._space = True
            self.viewport().setCursor(Qt.CursorShape.OpenHandCursor)
            return
        if event.key() == Qt.Key.Key_Escape and self._dragging is not None:
            self._cancel_drag()
            return
        step = self._arrow_step(event)
        if step is not None and self.navigate is not None:
            self.navigate(step)
            return
        super().keyPressEvent(event)

    def _arrow_step(self, event: QKeyEvent) -> str | None:
        if event.modifiers() & ~Qt.KeyboardModifier.KeypadModifier:
            return None
        top_down = self.tree_scene.orientation is Orientation.TOP_DOWN
        keys = {
            Qt.Key.Key_Up: "parent" if top_down else "previous",
            Qt.Key.Key_Down: "child" if top_down else "next",
            Qt.Key.Key_Left: "previous" if top_down else "parent",
            Qt.Key.Key_Right: "next" if top_down else "child",
        }
        return keys.get(Qt.Key(event.key()))

    def contextMenuEvent(self, event: QContextMenuEvent) -> None:
        if self.context_menu is None:
            return
        item = self.tree_scene.node_at(self.mapToScene(event.pos()))
        if item is not None and not item.isSelected():
            self.tree_scene.select_ids([item.node_id])
        menu = self.context_menu(item.node_id if item is not None else None)
        if menu is not None:
            menu.exec(event.globalPos())

    def keyReleaseEvent(self, event: QKeyEvent) -> None:
        if event.key() == Qt.Key.Key_Space and not event.isAutoRepeat():
            self._space = False
            self.viewport().unsetCursor()
            return
        super().keyReleaseEvent(event)

    # ------------------------------------------------------------------ node drag
    def _begin_drag(self) -> None:
        doc = self.tree_scene.doc
        from btstudio.doc.clipboard import top_level

        ids = [i for i in top_level(doc, self.tree_scene.selected_ids()) if i != doc.root.id]
        self._dragging = ids
        self._drag_start = {}
        for top in ids:
            for node in doc.node(top).walk():
                item = self.tree_scene.items_by_id[node.id]
                self._drag_start[node.id] = item.pos()
                item.setZValue(5.0)
                item.setOpacity(0.8)

    def _excluded(self) -> set[str]:
        return set(self._drag_start)

    def _drag_to(self, delta: QPointF, scene_pos: QPointF) -> None:
        for node_id, pos in self._drag_start.items():
            self.tree_scene.items_by_id[node_id].setPos(pos + delta)
        self.tree_scene.update_edges(live=self._excluded())
        target = self._target_at(scene_pos, self._excluded(), len(self._dragging or []))
        self._show_target(target)

    def _target_at(self, pos: QPointF, exclude: set[str], incoming: int) -> DropTarget | None:
        return find_drop_target(
            self.tree_scene.doc, self.tree_scene.layout, pos.x(), pos.y(), exclude, incoming
        )

    def _show_target(self, target: DropTarget | None) -> None:
        onto = self.tree_scene.items_by_id.get(target.onto) if target and target.onto else None
        if self._highlight is not None and self._highlight is not onto:
            self._highlight.set_drop_highlight(False)
        self._highlight = onto
        if onto is not None:
            onto.set_drop_highlight(True)
        line = target.line if target is not None else None
        self.tree_scene.edges.set_indicator(
            (QPointF(line[0], line[1]), QPointF(line[2], line[3])) if line else None
        )

    def _end_visuals(self) -> None:
        self.tree_scene.forget_positions(self._drag_start)
        for node_id in self._drag_start:
            item = self.tree_scene.items_by_id.get(node_id)
            if item is not None:
                item.setZValue(1.0)
                item.setOpacity(1.0)
        self._show_target(None)
        self._dragging = None
        self._drag_start = {}

    def _cancel_drag(self) -> None:
        self._press = None
        self._end_visuals()
        self.tree_scene.relayout()

    def _finish_drag(self, delta: QPointF, scene_pos: QPointF) -> None:
        """One gesture, one command: reparent/reorder onto a target, else a manual position."""
        ids = list(self._dragging or [])
        target = self._target_at(scene_pos, self._excluded(), len(ids))
        self._end_visuals()
        if not ids:
            self.tree_scene.relayout()
            return
        doc = self.tree_scene.doc
        try:
            if target is not None:
                self.push(edits.move(doc, ids, target.parent, target.index))
            else:
                commands = []
                for node_id in ids:
                    x, y, _w, _h = self.tree_scene.layout.rects[node_id]
                    pos = [round(x + delta.x()), round(y + delta.y())]
                    commands.append(SetUi(node_id, "pos", pos))
                self.push(commands[0] if len(commands) == 1 else Macro("move nodes", commands))
        except EditError as exc:
            self.message.emit(str(exc))
        self.tree_scene.relayout()
        self.tree_scene.select_ids(ids)

    # ------------------------------------------------------------------ palette drops
    def dragEnterEvent(self, event: QDragEnterEvent) -> None:
        if event.mimeData().hasFormat(NODE_TYPE_MIME):
            event.acceptProposedAction()
        else:
            super().dragEnterEvent(event)

    def dragMoveEvent(self, event: QDragMoveEvent) -> None:
        if event.mimeData().hasFormat(NODE_TYPE_MIME):
            target = self._target_at(self.mapToScene(event.position().toPoint()), set(), 1)
            self._show_target(target)
            if target is not None:
                event.acceptProposedAction()
            else:
                event.ignore()
        else:
            super().dragMoveEvent(event)

    def dragLeaveEvent(self, event) -> None:
        self._show_target(None)
        super().dragLeaveEvent(event)

    def dropEvent(self, event: QDropEvent) -> None:
        if not event.mimeData().hasFormat(NODE_TYPE_MIME):
            super().dropEvent(event)
            return
        type_name = bytes(event.mimeData().data(NODE_TYPE_MIME).data()).decode("utf-8")
        file = bytes(event.mimeData().data(SUBTREE_FILE_MIME).data()).decode("utf-8") or None
        if self.drop_node_type(type_name, self.mapToScene(event.position().toPoint()), file):
            event.acceptProposedAction()
        else:
            event.ignore()

    def drop_node_type(
        self, type_name: str, scene_pos: QPointF, file: str | None = None
    ) -> str | None:
        """Add a ``type_name`` node where ``scene_pos`` points; returns its id (or None).
        With ``file`` (a tree file from the palette's Subtrees) a SubTree node naming it."""
        self._show_target(None)
        doc = self.tree_scene.doc
        if type_name not in doc.registry:
            self.message.emit(f"unknown node type '{type_name}'")
            return None
        target = self._target_at(scene_pos, set(), 1)
        if target is None:
            self.message.emit("drop onto a node, or between two children")
            return None
        try:
            if file is not None:
                command, new_id = add_subtree_node(doc, target.parent, file, target.index)
            else:
                command, new_id = edits.add_child(doc, target.parent, type_name, target.index)
            if self.push(command) is False:  # refused (the tab reported why)
                return None
        except EditError as exc:
            self.message.emit(str(exc))
            return None
        self.tree_scene.select_ids([new_id])
        return new_id
