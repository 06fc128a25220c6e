"""The studio's main window: tree canvas and aquarium side by side, panels around them.

The arrangement (:mod:`btstudio.ui.window_layout`): the tree tabs and the aquarium are
the two main panes of the central splitter; the palette is a narrow dock on the left;
Inspector and Steering (and whatever :meth:`MainWindow.add_side_tab` adds) are tabs of
the right strip; Problems, Debugger, History (and :meth:`MainWindow.add_bottom_tab`) are
tabs of the bottom strip, folded to its tab row until something needs showing. The
layout is remembered through QSettings (a layout of an older version is reset). Standing
problems appear as banners and in Problems (:mod:`btstudio.ui.notifications`).

Files open in tabs; a file that fails to load opens nothing and its located errors are
shown; closing asks about unsaved changes; unsaved work is autosaved to recovery files
and offered back after a crash.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from PySide6.QtCore import (
    QByteArray,
    QMimeData,
    QSettings,
    QStandardPaths,
    QStringListModel,
    Qt,
    QTimer,
    Signal,
)
from PySide6.QtGui import QCloseEvent, QCursor, QGuiApplication
from PySide6.QtWidgets import (
    QCompleter,
    QDockWidget,
    QLabel,
    QLineEdit,
    QMenu,
    QMessageBox,
    QTabWidget,
    QVBoxLayout,
    QWidget,
)

from btstudio.doc import clipboard
from btstudio.doc.document import TreeDocument
from btstudio.doc.layout import Orientation
from btstudio.doc.recovery import RecoveryStore
from btstudio.engine.node_types import make_registry
from btstudio.registry import Registry
from btstudio.ui.breakpoints import Breakpoints
from btstudio.ui.editor_tab import EditorTab
from btstudio.ui.history_panel import HistoryPanel
from btstudio.ui.inspector import Inspector
from btstudio.ui.menus import build_context_menu, build_menus, shortcut_table
from btstudio.ui.notifications import Notices, classify
from btstudio.ui.palette import Palette
from btstudio.ui.quick_add import QuickAdd
from btstudio.ui.steering_editor import SteeringEditor
from btstudio.ui.validation_panel import ValidationPanel
from btstudio.ui.window_files import WindowFiles
from btstudio.ui.window_layout import (
    EXPANDED_BOTTOM,
    LAYOUT_VERSION,
    CentralSplit,
    PanelTabs,
)

ORGANISATION = "btstudio"
APPLICATION = "btstudio"
AUTOSAVE_MS = 30_000
Area = Qt.DockWidgetArea
MIN_SIZE = (1100, 680)  # the window fits a 1200x720 screen
CENTRAL_PANES = ("dock.aquarium",)  # panels placed beside the canvas, not docked


def default_recovery_dir() -> Path:
    base = QStandardPaths.writableLocation(QStandardPaths.StandardLocation.AppDataLocation)
    return Path(base or Path.home() / ".btstudio") / "recovery"


class MainWindow(WindowFiles):
    """The studio window. ``settings`` and ``recovery_dir`` are injectable for tests."""

    docks_menu: QMenu
    wrap_menu: QMenu
    find_box: QLineEdit
    find_completer: QCompleter
    current_tab_changed = Signal(object)  # the EditorTab now shown, or None (debugger, engine)

    def __init__(
        self,
        registry: Registry | None = None,
        settings: QSettings | None = None,
        recovery_dir: str | Path | None = None,
        autosave_ms: int = AUTOSAVE_MS,
    ):
        super().__init__()
        self.registry = registry or make_registry()
        self.settings = settings or QSettings(ORGANISATION, APPLICATION)
        self.recovery = RecoveryStore(recovery_dir or default_recovery_dir())
        self.action_map: dict[str, Any] = {}
        self.docks: dict[str, QDockWidget] = {}
        self.last_load_errors: list[str] = []
        self.quick_add: QuickAdd | None = None
        self.find_model = QStringListModel()  # ids and names of the front tree, for Find
        self.fish_source: Any = None  # what the aquarium shows (may offer running_path)
        self.aquarium_panel: Any = None  # the docked aquarium (set by its install)
        self.debugger_dock: Any = None  # the step-debugger dock (btstudio.ui.debugger)
        self.steering_feed: Any = None  # live forces of the selected fish (steering_live)
        self.run_on: Any = None  # which species / fish run each tree (btstudio.ui.run_on)
        self.breakpoints = Breakpoints(self)  # F9 markers: debugger state, not the tree
        self.selected_fish: int | None = None
        self._layout_restored = False
        self._problems_shown = 0  # rows listed in Problems when last looked at
        self._default_state: QByteArray | None = None
        saved = str(self.settings.value("view/orientation", Orientation.TOP_DOWN.value))
        self.orientation = (
            Orientation(saved) if saved in ("top_down", "left_right") else Orientation.TOP_DOWN
        )
        self.setObjectName("btstudio.main")
        self.setDockNestingEnabled(True)
        self.setCorner(Qt.Corner.BottomLeftCorner, Area.LeftDockWidgetArea)
        self.setCorner(Qt.Corner.BottomRightCorner, Area.RightDockWidgetArea)
        self.tabs = QTabWidget()
        self.tabs.setObjectName("tabs.trees")
        self.tabs.setDocumentMode(True)
        self.tabs.setTabsClosable(True)
        self.tabs.setMovable(True)
        self.tabs.tabCloseRequested.connect(self.close_tab)
        self.tabs.currentChanged.connect(self._tab_switched)
        self.split = CentralSplit(self.tabs)
        self.notices = Notices()
        central = QWidget()
        central.setObjectName("central")
        column = QVBoxLayout(central)
        column.setContentsMargins(0, 0, 0, 0)
        column.setSpacing(0)
        column.addWidget(self.notices)
        column.addWidget(self.split, 1)
        self.setCentralWidget(central)
        self.node_palette = Palette(self.registry)
        self.inspector = Inspector()
        self.steering = SteeringEditor()
        self.problems = ValidationPanel()
        self.history = HistoryPanel()
        self.side = PanelTabs("tabs.side")
        self.bottom = PanelTabs("tabs.bottom", collapsible=True)
        self.add_dock(self.node_palette, "Palette", Area.LeftDockWidgetArea, "dock.palette")
        self._strip_dock(self.side, "Inspector · Steering", Area.RightDockWidgetArea, "dock.side")
        self._strip_dock(
            self.bottom, "Problems · Debugger · History", Area.BottomDockWidgetArea, "dock.bottom"
        )
        self.add_side_tab(self.inspector, "Inspector", "inspector")
        self.add_side_tab(self.steering, "Steering", "steering")
        self.add_bottom_tab(self.problems, "Problems", "problems")
        self.add_bottom_tab(self.history, "History", "history")
        self.bottom.setCurrentWidget(self.problems)
        self.bottom.set_collapsed(True)
        self.bottom.collapsed_changed.connect(self._bottom_folded)
        build_menus(self)
        for dock in self.docks.values():
            self.docks_menu.addAction(dock.toggleViewAction())
        self.node_palette.add_requested.connect(lambda t: self.on_tab("add_node", t))
        self.problems.node_clicked.connect(lambda i: self.on_tab("select_node", i))
        self.steering.select_node.connect(lambda i: self.on_tab("select_node", i))
        self.steering.message.connect(self.show_message)
        self.notices.changed.connect(self.problems.set_notices)
        self.notices.changed.connect(lambda _n: self._open_on_problems())
        self.status = QLabel()
        self.statusBar().addPermanentWidget(self.status)
        self._refresh_recent()
        self.setMinimumSize(MIN_SIZE[0], MIN_SIZE[1])
        self.resize(1600, 1000)
        self._default_sizes()
        self._default_state = self.saveState()
        self.autosave_ms = autosave_ms
        self._recovery_written: dict[int, str] = {}
        self.autosave_timer = QTimer(self)
        self.autosave_timer.setInterval(autosave_ms)
        self.autosave_timer.timeout.connect(self.autosave)
        self.autosave_timer.start()
        self._update_title()

    # ------------------------------------------------------------------ docks
    def add_dock(
        self,
        widget: QWidget,
        title: str,
        area: Area = Area.RightDockWidgetArea,
        name: str | None = None,
    ) -> QDockWidget | None:
        """Dock ``widget``; its place is remembered. The aquarium (title "Aquarium") is
        not docked: it becomes the central pane beside the tree canvas (``None``)."""
        name = name or f"dock.{title.lower().replace(' ', '_')}"
        if name in CENTRAL_PANES:
            self.place_aquarium(widget)
            return None
        dock = QDockWidget(title, self)
        dock.setObjectName(name)
        dock.setWidget(widget)
        dock.setFeatures(
            QDockWidget.DockWidgetFeature.DockWidgetMovable
            | QDockWidget.DockWidgetFeature.DockWidgetFloatable
            | QDockWidget.DockWidgetFeature.DockWidgetClosable
        )
        self.addDockWidget(area, dock)
        self.docks[dock.objectName()] = dock
        if hasattr(self, "docks_menu"):
            self.docks_menu.addAction(dock.toggleViewAction())
        if self._layout_restored:
            self.restoreState(self._saved_state())
        return dock

    def _strip_dock(self, strip: PanelTabs, title: str, area: Area, name: str) -> None:
        dock = self.add_dock(strip, title, area, name)
        assert dock is not None
        dock.setTitleBarWidget(QWidget())  # the strip's own tabs are its title
        dock.setFeatures(QDockWidget.DockWidgetFeature.DockWidgetClosable)

    def add_bottom_tab(self, widget: QWidget, title: str, name: str) -> QWidget:
        """One call for a new bottom panel (Log, Debugger, …): a tab of the bottom strip."""
        return self.bottom.add_page(widget, title, name)

    def add_side_tab(self, widget: QWidget, title: str, name: str) -> QWidget:
        """One call for a new right-side panel (e.g. a fish inspector): a tab beside the
        Inspector and Steering."""
        return self.side.add_page(widget, title, name)

    def show_panel(self, name: str) -> bool:
        """Bring panel ``name`` (a side or bottom tab) to the front; False if unknown."""
        for strip, dock in ((self.side, "dock.side"), (self.bottom, "dock.bottom")):
            if name in strip.pages:
                self.docks[dock].show()
                strip.open(name)
                if strip is self.bottom:
                    self._bottom_folded(False)
                return True
        return False

    def _bottom_folded(self, collapsed: bool) -> None:
        if not collapsed:  # once the strip's size limits are lifted, give it its height
            QTimer.singleShot(0, self._open_bottom)

    def _open_bottom(self) -> None:
        dock = self.docks["dock.bottom"]
        if not self.bottom.collapsed and dock.height() < EXPANDED_BOTTOM * 0.6:
            self.resizeDocks([dock], [EXPANDED_BOTTOM], Qt.Orientation.Vertical)

    def place_aquarium(self, widget: QWidget) -> None:
        """The aquarium panel becomes the right main pane (see :class:`CentralSplit`)."""
        self.split.set_aquarium(widget)

    def maximise_pane(self, pane: str) -> None:
        """Toggle the tree canvas or the aquarium filling the central area."""
        self.split.maximise(pane)

    def _default_sizes(self) -> None:
        self.resizeDocks(
            [self.docks["dock.palette"], self.docks["dock.side"]],
            [170, 330],
            Qt.Orientation.Horizontal,
        )
        self.split.balance()

    def _saved_state(self) -> QByteArray:
        value = self.settings.value("window/state")
        return value if isinstance(value, QByteArray) else QByteArray()

    def restore_layout(self) -> None:
        """Apply the remembered geometry and layout (called when first shown).

        A layout saved by another version of the arrangement is not restored (its docks
        would land in places that no longer exist): it is dropped and the default kept.
        """
        self._layout_restored = True
        version = self.settings.value("window/layout_version")
        if str(version) != str(LAYOUT_VERSION):
            if self.settings.contains("window/state"):
                for key in ("window/state", "window/geometry", "window/split_share"):
                    self.settings.remove(key)
                self.show_message("the saved panel layout was from an older version: reset")
            return
        geometry = self.settings.value("window/geometry")
        if isinstance(geometry, QByteArray) and not geometry.isEmpty():
            self.restoreGeometry(geometry)
        state = self._saved_state()
        if not state.isEmpty() and not self.restoreState(state):
            self.restoreState(self._default_state or QByteArray())
        self.split.restore_share(self.settings.value("window/split_share"))
        self.docks["dock.side"].show()  # the strips are the window's frame, never lost
        self.docks["dock.bottom"].show()

    def save_layout(self) -> None:
        self.split.restore()
        self.settings.setValue("window/layout_version", LAYOUT_VERSION)
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState())
        self.settings.setValue("window/split_share", round(self.split.share, 4))
        self.settings.setValue("view/orientation", self.orientation.value)
        self.settings.sync()

    def reset_layout(self) -> None:
        if self._default_state is not None:
            self.restoreState(self._default_state)
        self.split.restore()
        self.split.balance()

    def showEvent(self, event) -> None:
        if not self._layout_restored:
            self.restore_layout()
        super().showEvent(event)

    # ------------------------------------------------------------------ notices
    def notify(self, key: str, text: str, level: str = "error") -> None:
        """A standing problem (see :mod:`btstudio.ui.notifications`): banner + Problems."""
        if self.notices.raise_notice(key, text, level):
            self.statusBar().showMessage(text, 6000)

    def resolve(self, key: str) -> None:
        self.notices.resolve(key)

    # ------------------------------------------------------------------ tabs
    def tab(self, index: int | None = None) -> EditorTab | None:
        widget = self.tabs.currentWidget() if index is None else self.tabs.widget(index)
        return widget if isinstance(widget, EditorTab) else None

    def select_fish(self, index: int | None) -> None:
        """A fish was picked in the aquarium (the aquarium panel calls this).

        When the aquarium's source can tell which nodes run for that fish
        (``running_path(index)``), the canvas shows them as RUNNING.
        """
        self.selected_fish = index
        tab = self.tab()
        if index is None:
            self.show_message("no fish selected")
            if tab is not None:
                tab.set_statuses({})
            return
        self.show_message(f"fish #{index} selected")
        source = getattr(self, "fish_source", None)
        path = getattr(source, "running_path", None)
        if tab is not None and callable(path):
            running = path(index)
            tab.set_statuses({node_id: "RUNNING" for node_id in running if tab.shows_node(node_id)})

    def current_document(self) -> TreeDocument | None:
        """The document of the tab in front (what the debugger and hot reload follow)."""
        tab = self.tab()
        return tab.doc if tab is not None else None

    def all_tabs(self) -> list[EditorTab]:
        return [t for i in range(self.tabs.count()) if (t := self.tab(i)) is not None]

    def on_tab(self, method: str, *args: Any) -> Any:
        """Call an editing method of the current tab (menus, shortcuts, panels)."""
        tab = self.tab()
        return getattr(tab, method)(*args) if tab is not None else None

    def on_view(self, method: str, *args: Any) -> Any:
        tab = self.tab()
        return getattr(tab.view, method)(*args) if tab is not None else None

    def add_document(self, doc: TreeDocument) -> EditorTab:
        tab = EditorTab(doc, self.orientation)
        tab.selection_changed.connect(lambda ids, t=tab: self._selection(t, ids))
        tab.problems_changed.connect(lambda probs, t=tab: self._problems(t, probs))
        tab.state_changed.connect(lambda t=tab: self._tab_state(t))
        tab.message.connect(self.show_message)
        tab.view.context_menu = lambda node_id: build_context_menu(self, node_id)
        tab.view.node_activated.connect(  # after the click sequence has settled
            lambda _node_id: QTimer.singleShot(0, lambda: self.focus_rename(name=True))
        )
        tab.scene.layout_changed.connect(lambda t=tab: self.breakpoints.show(t))
        self.breakpoints.show(tab)
        index = self.tabs.addTab(tab, doc.title)
        self.tabs.setCurrentIndex(index)
        self._tab_state(tab)
        return tab

    def _tab_switched(self, _index: int) -> None:
        tab = self.tab()
        self.inspector.bind(tab.doc if tab else None, tab.push if tab else None)
        self.steering.bind(tab.doc if tab else None, tab.push if tab else None)
        self.history.bind(tab.stack if tab else None)
        if tab is not None:
            self.inspector.show_nodes(tab.selected())
            self.inspector.set_problems(tab.problems)
            self.problems.set_problems(tab.problems)
        else:
            self.problems.set_problems([])
        self._open_on_problems()
        self._refresh_find(tab)
        self._update_title()
        self.current_tab_changed.emit(tab)

    def _selection(self, tab: EditorTab, ids: list[str]) -> None:
        if tab is self.tab():
            self.inspector.show_nodes(ids)

    def _problems(self, tab: EditorTab, problems: list) -> None:
        if tab is self.tab():
            self.problems.set_problems(problems)
            self.inspector.set_problems(problems)
            self._refresh_find(tab)
            self._open_on_problems()

    def _open_on_problems(self) -> None:
        """Problems (or error notices) appeared where none were: the bottom strip opens
        on them."""
        count = len(self.problems.problems) + sum(
            1 for n in self.problems.notices if n.level == "error"
        )  # warnings (e.g. "runs nowhere") have their banner; they do not open the strip
        if count and not self._problems_shown:
            self.show_panel("problems")
        self._problems_shown = count

    def _refresh_find(self, tab: EditorTab | None) -> None:
        """Offer the front tree's ids and names in the Find box (after edits settle)."""
        words: list[str] = []
        if tab is not None:
            for node in tab.doc.nodes():
                words.append(node.id)
                if node.name and node.name != node.id:
                    words.append(node.name)
        self.find_model.setStringList(sorted(set(words), key=str.lower))

    def _tab_state(self, tab: EditorTab) -> None:
        index = self.tabs.indexOf(tab)
        if index >= 0:
            runs = self.run_on.fish_of(tab.doc.tree.name) if self.run_on is not None else True
            nowhere = "" if runs else " · runs nowhere"
            self.tabs.setTabText(index, tab.title + ("*" if tab.dirty else "") + nowhere)
            where = f"\n{self.run_on.describe(tab.doc.tree.name)}" if self.run_on else ""
            self.tabs.setTabToolTip(index, str(tab.doc.path or "not saved yet") + where)
        if tab is self.tab():
            self._update_title()

    def refresh_tabs(self) -> None:
        """Re-label every tab (title, dirty mark, where its tree runs)."""
        for tab in self.all_tabs():
            self._tab_state(tab)

    def _update_title(self) -> None:
        tab = self.tab()
        undo, redo = self.action_map.get("undo"), self.action_map.get("redo")
        if tab is None:
            self.setWindowTitle("btstudio")
        else:
            self.setWindowTitle(f"{tab.title}{'*' if tab.dirty else ''} — btstudio")
        if undo is not None and redo is not None:
            undo.setEnabled(bool(tab and tab.stack.can_undo()))
            redo.setEnabled(bool(tab and tab.stack.can_redo()))
            undo.setText(
                f"&Undo {tab.stack.undo_text()}" if tab and tab.stack.can_undo() else "&Undo"
            )
            redo.setText(
                f"&Redo {tab.stack.redo_text()}" if tab and tab.stack.can_redo() else "&Redo"
            )

    def show_message(self, text: str) -> None:
        """A transient status message; one that means a standing problem (or its end)
        raises (or resolves) a notice."""
        kind = classify(text)
        if kind is not None:
            key, level, what = kind
            if what == "raise":
                self.notify(key, text, level)
                return
            self.resolve(key)
        self.statusBar().showMessage(text, 6000)

    def closeEvent(self, event: QCloseEvent) -> None:
        for tab in self.all_tabs():
            if not self.confirm_close(tab):
                event.ignore()
                return
        for tab in self.all_tabs():
            self._discard_recovery(tab)
        self.autosave_timer.stop()
        self.save_layout()
        for tab in self.all_tabs():
            tab.close_document()
        event.accept()

    # ------------------------------------------------------------------ clipboard
    def copy(self) -> str | None:
        tab = self.tab()
        text = tab.copy_text() if tab else None
        if text is not None:
            mime = QMimeData()
            mime.setData(clipboard.MIME_TYPE, text.encode("utf-8"))
            mime.setText(text)
            QGuiApplication.clipboard().setMimeData(mime)
        return text

    def cut(self) -> None:
        if self.copy() is not None:
            self.on_tab("delete_selected")

    def paste(self) -> list[str]:
        mime = QGuiApplication.clipboard().mimeData()
        if mime is None:
            return []
        if mime.hasFormat(clipboard.MIME_TYPE):
            text = bytes(mime.data(clipboard.MIME_TYPE).data()).decode("utf-8")
        else:
            text = mime.text()
        return self.on_tab("paste_text", text) or []

    # ------------------------------------------------------------------ misc
    def set_orientation(self, orientation: Orientation) -> None:
        self.orientation = orientation
        for tab in self.all_tabs():
            tab.set_orientation(orientation)
        self.action_map["top_down"].setChecked(orientation is Orientation.TOP_DOWN)
        self.action_map["left_right"].setChecked(orientation is Orientation.LEFT_RIGHT)

    def quick_add_popup(self) -> QuickAdd | None:
        """Ctrl+Space: search every node type, Enter adds it to the selection."""
        tab = self.tab()
        if tab is None:
            return None
        if self.quick_add is None:
            self.quick_add = QuickAdd(self.registry, self)
            self.quick_add.chosen.connect(lambda t: self.on_tab("add_node", t))
        cursor = tab.view.mapFromGlobal(QCursor.pos())
        inside = tab.view.rect().contains(cursor)
        at = QCursor.pos() if inside else tab.view.mapToGlobal(tab.view.rect().center())
        self.quick_add.popup(at)
        return self.quick_add

    def toggle_breakpoint(self) -> bool | None:
        """F9: a breakpoint marker on the selected card, or off again (the tree and its
        file stay as they are); None when there is no single node selected."""
        tab = self.tab()
        sel = tab.selected() if tab is not None else []
        if tab is None or len(sel) != 1:
            self.show_message("select one node to toggle its breakpoint")
            return None
        added = self.breakpoints.toggle(tab, sel[0])
        self.show_message(f"breakpoint {'set on' if added else 'removed from'} '{sel[0]}'")
        return added

    def focus_find(self) -> None:
        self.find_box.setFocus()
        self.find_box.selectAll()

    def focus_rename(self, name: bool = False) -> None:
        """F2 edits the id (references follow); a double-click edits the display name."""
        self.show_panel("inspector")
        edit = self.inspector.name_edit if name else self.inspector.id_edit
        if edit is not None:
            edit.setFocus()
            edit.selectAll()

    def show_shortcuts(self) -> str:
        """F1: every shortcut and canvas gesture, built from the live actions."""
        rows = "".join(
            f"<tr><td><b>{k}</b>&nbsp;&nbsp;</td><td>{v}</td></tr>" for k, v in shortcut_table(self)
        )
        text = f"<table>{rows}</table>"
        QMessageBox.information(self, "Keyboard shortcuts", text)
        return text

    def about(self) -> None:
        QMessageBox.about(
            self,
            "About btstudio",
            "btstudio — author fish behaviour as behaviour trees and watch it "
            "live in a 3D aquarium.",
        )
