"""The studio's arrangement: tree canvas and aquarium side by side, panels in tab strips.

* :class:`CentralSplit` — the central widget: the tree tabs and the aquarium as the two
  main panes of a resizable splitter; either can be maximised (and restored) with one key.
* :class:`PanelTabs` — a tab strip used for the right side (Inspector, Steering, …) and
  the bottom (Problems, Log, Debugger, History). The bottom strip can *collapse* to its
  tab row: it stays collapsed until something asks to be shown (problems appear, the
  debugger stops) or the user clicks a tab; clicking the current tab collapses it again.

Panels are added with one call (``MainWindow.add_bottom_tab`` / ``add_side_tab``), so a
helper that brings a new panel (a log, a fish inspector) never touches the layout code.
"""

from __future__ import annotations

from PySide6.QtCore import Qt, Signal
from PySide6.QtGui import QResizeEvent
from PySide6.QtWidgets import (
    QLabel,
    QSizePolicy,
    QSplitter,
    QStackedWidget,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

LAYOUT_VERSION = 2  # bump when the arrangement changes: older saved layouts are reset
AQUARIUM_SHARE = 0.46  # of the central width, by default
EXPANDED_BOTTOM = 230  # px of the bottom strip when it opens


class CentralSplit(QSplitter):
    """Tree tabs (left) and aquarium (right); ``maximise`` gives one pane all the room."""

    def __init__(self, canvas: QWidget, parent: QWidget | None = None) -> None:
        super().__init__(Qt.Orientation.Horizontal, parent)
        self.setObjectName("split.central")
        self.setChildrenCollapsible(False)
        self.setHandleWidth(5)
        self.canvas = canvas
        self.addWidget(canvas)
        placeholder = QLabel("no aquarium (OpenGL unavailable or not started)")
        placeholder.setAlignment(Qt.AlignmentFlag.AlignCenter)
        placeholder.setObjectName("aquarium.placeholder")
        self.aquarium: QWidget = placeholder  # the aquarium panel itself
        self.pane: QWidget = placeholder  # what the splitter holds (header + panel)
        self.header = QLabel()
        self.header.setObjectName("aquarium.header")
        self.header.setWordWrap(True)
        self.header.setStyleSheet("padding: 2px 6px; color: #cbd5e1;")
        self.header.setToolTip("which tree each species runs (Run on ▾ beside the tree tabs)")
        self.addWidget(placeholder)
        self.setStretchFactor(0, 1)
        self.setStretchFactor(1, 1)
        self.maximised: str | None = None  # "canvas" or "aquarium"
        self.share = AQUARIUM_SHARE  # the aquarium's part of the width, kept on resize
        self._sizes_before: list[int] = []
        self.splitterMoved.connect(lambda _pos, _index: self._remember_share())

    def _remember_share(self) -> None:
        sizes = self.sizes()
        if self.maximised is None and len(sizes) == 2 and sum(sizes) > 0:
            self.share = sizes[1] / sum(sizes)

    def resizeEvent(self, event: QResizeEvent) -> None:
        """Keep the panes' proportions (Qt would hand all the change to one pane)."""
        super().resizeEvent(event)
        if self.maximised is None:
            self.balance(self.share)

    def set_aquarium(self, widget: QWidget) -> None:
        """Put the aquarium panel in the right pane (replacing the placeholder), under
        a header line that says which tree each species runs (:attr:`header`)."""
        old = self.pane
        widget.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Expanding)
        pane = QWidget()
        pane.setObjectName("pane.aquarium")
        pane.setMinimumWidth(240)
        column = QVBoxLayout(pane)
        column.setContentsMargins(0, 0, 0, 0)
        column.setSpacing(0)
        column.addWidget(self.header)
        column.addWidget(widget, 1)
        self.replaceWidget(1, pane)
        old.hide()
        old.deleteLater()
        self.aquarium, self.pane = widget, pane
        self.balance()

    def restore_share(self, share: object) -> None:
        """Apply a remembered proportion (ignored unless a sane number)."""
        try:
            value = float(share)  # type: ignore[arg-type]
        except (TypeError, ValueError):
            return
        if 0.1 <= value <= 0.9:
            self.balance(value)

    def balance(self, share: float | None = None) -> None:
        """The aquarium gets ``share`` of the width (default: the kept proportion)."""
        self.share = self.share if share is None else share
        total = max(self.width() - self.handleWidth(), 2)
        right = int(round(total * self.share))
        self.setSizes([total - right, right])

    def maximise(self, pane: str) -> None:
        """Toggle: give ``pane`` ("canvas" or "aquarium") the whole central area."""
        if self.maximised == pane:
            self.restore()
            return
        if self.maximised is None:
            self._sizes_before = self.sizes()
        self.maximised = pane
        self.canvas.setVisible(pane == "canvas")
        self.pane.setVisible(pane == "aquarium")

    def restore(self) -> None:
        self.maximised = None
        self.canvas.setVisible(True)
        self.pane.setVisible(True)
        if self._sizes_before and sum(self._sizes_before) > 0:
            self.setSizes(self._sizes_before)


class PanelTabs(QTabWidget):
    """A strip of named panels (see the module docstring); ``collapsible`` for the bottom."""

    collapsed_changed = Signal(bool)

    def __init__(self, name: str, collapsible: bool = False, parent: QWidget | None = None):
        super().__init__(parent)
        self.setObjectName(name)
        self.setDocumentMode(True)
        self.setMovable(True)
        self.collapsible = collapsible
        self.collapsed = False
        self.pages: dict[str, QWidget] = {}
        self._stack = self.findChild(QStackedWidget)
        self.tabBarClicked.connect(self._tab_clicked)

    def add_page(self, widget: QWidget, title: str, name: str) -> QWidget:
        """Add ``widget`` as tab ``title``; ``name`` is how the window finds it again."""
        widget.setObjectName(widget.objectName() or name)
        self.pages[name] = widget
        self.addTab(widget, title)
        return widget

    def open(self, name: str) -> None:
        """Show panel ``name`` (expanding a collapsed strip)."""
        page = self.pages.get(name)
        if page is None:
            return
        self.setCurrentWidget(page)
        self.set_collapsed(False)

    def set_collapsed(self, collapsed: bool) -> None:
        if not self.collapsible or collapsed == self.collapsed:
            return
        self.collapsed = collapsed
        if self._stack is not None:
            self._stack.setVisible(not collapsed)
        bar_h = self.tabBar().sizeHint().height()
        if collapsed:
            self.setMaximumHeight(bar_h + 2)
            self.setMinimumHeight(bar_h + 2)
        else:
            self.setMinimumHeight(0)
            self.setMaximumHeight(16_777_215)
        self.collapsed_changed.emit(collapsed)

    def _tab_clicked(self, index: int) -> None:
        if not self.collapsible:
            return
        if index == self.currentIndex() and not self.collapsed:
            self.set_collapsed(True)  # a click on the open tab folds the strip away
        else:
            self.setCurrentIndex(index)
            self.set_collapsed(False)
