"""The studio's main window: tree tabs in the centre, panels docked around them.

Docks (palette, inspector, steering table, problems, plus whatever others add with
:meth:`MainWindow.add_dock`, such as the aquarium and the debugger) remember their
layout through QSettings. Files open in tabs; a file that fails to load opens nothing
and its located errors are shown; closing asks about unsaved changes; unsaved work is
autosaved to recovery files and offered back after a crash.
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
    QWidget,
)

from btstudio.doc import clipboard
from btstudio.doc.document import TreeDocument
from btstudio.doc.layout import Orientation
from btstudio.doc.recovery import RecoveryStore
from btstudio.engine.node_types import make_registry
from btstudio.registry import Registry
from btstudio.ui.editor_tab import EditorTab
from btstudio.ui.history_panel import HistoryPanel
from btstudio.ui.inspector import Inspector
from btstudio.ui.menus import build_context_menu, build_menus, shortcut_table
from btstudio.ui.palette import Palette
from btstudio.ui.quick_add import QuickAdd
from btstudio.ui.steering_editor import SteeringEditor
from btstudio.ui.validation_panel import ValidationPanel
from btstudio.ui.window_files import WindowFiles

ORGANISATION = "btstudio"
APPLICATION = "btstudio"
AUTOSAVE_MS = 30_000
Area = Qt.DockWidgetArea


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
        self.selected_fish: int | None = None
        self._layout_restored = False
        self._default_state: QByteArray | None = None
        saved = str(self.settings.value("view/orientation", Orientation.TOP_DOWN.value))
        self.orientation = (
            Orientation(saved) if saved in ("top_down", "left_right") else Orientation.TOP_DOWN
        )
        self.setObjectName("btstudio.main")
        self.setDockNestingEnabled(True)
        self.tabs = QTabWidget()
        self.tabs.setDocumentMode(True)
        self.tabs.setTabsClosable(True)
        self.tabs.setMovable(True)
        self.tabs.tabCloseRequested.connect(self.close_tab)
        self.tabs.currentChanged.connect(self._tab_switched)
        self.setCentralWidget(self.tabs)
        self.node_palette = Palette(self.registry)
        self.inspector = Inspector()
        self.steering = SteeringEditor()
        self.problems = ValidationPanel()
        self.add_dock(self.node_palette, "Palette", Area.LeftDockWidgetArea, "dock.palette")
        self.add_dock(self.inspector, "Inspector", Area.RightDockWidgetArea, "dock.inspector")
        self.add_dock(self.steering, "Steering", Area.RightDockWidgetArea, "dock.steering")
        self.add_dock(self.problems, "Problems", Area.BottomDockWidgetArea, "dock.problems")
        self.history = HistoryPanel()
        self.add_dock(self.history, "History", Area.BottomDockWidgetArea, "dock.history")
        self.tabifyDockWidget(self.docks["dock.problems"], self.docks["dock.history"])
        self.docks["dock.problems"].raise_()
        self.tabifyDockWidget(self.docks["dock.inspector"], self.docks["dock.steering"])
        self.docks["dock.inspector"].raise_()
        build_menus(self)
        for dock in self.docks.values():
            self.docks_menu.addAction(dock.toggleViewAction())
        self.node_palette.add_requested.connect(lambda t: self.on_tab("add_node", t))
        self.problems.node_clicked.connect(lambda i: self.on_tab("select_node", i))
        self.steering.select_node.connect(lambda i: self.on_tab("select_node", i))
        self.steering.message.connect(self.show_message)
        self.status = QLabel()
        self.statusBar().addPermanentWidget(self.status)
        self._refresh_recent()
        self.resize(1600, 1000)
        self.resizeDocks(
            [self.docks["dock.palette"], self.docks["dock.inspector"]],
            [230, 340],
            Qt.Orientation.Horizontal,
        )
        self.resizeDocks([self.docks["dock.problems"]], [140], Qt.Orientation.Vertical)
        self._default_state = self.saveState()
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
    ) -> QDockWidget:
        """Dock ``widget`` (e.g. the aquarium view or debugger); its place is remembered."""
        dock = QDockWidget(title, self)
        dock.setObjectName(name or f"dock.{title.lower().replace(' ', '_')}")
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

    def _saved_state(self) -> QByteArray:
        value = self.settings.value("window/state")
        return value if isinstance(value, QByteArray) else QByteArray()

    def restore_layout(self) -> None:
        """Apply the remembered geometry and dock layout (called when first shown)."""
        geometry = self.settings.value("window/geometry")
        if isinstance(geometry, QByteArray) and not geometry.isEmpty():
            self.restoreGeometry(geometry)
        state = self._saved_state()
        if not state.isEmpty():
            self.restoreState(state)
        self._layout_restored = True

    def save_layout(self) -> None:
        self.settings.setValue("window/geometry", self.saveGeometry())
        self.settings.setValue("window/state", self.saveState())
        self.settings.setValue("view/orientation", self.orientation.value)
        self.settings.sync()

    def reset_layout(self) -> None:
        if self._default_state is not None:
            self.restoreState(self._default_state)

    def showEvent(self, event) -> None:  # noqa: N802
        if not self._layout_restored:
            self.restore_layout()
        super().showEvent(event)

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
            tab.set_statuses({node_id: "RUNNING" for node_id in path(index) if node_id in tab.doc})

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
            self.tabs.setTabText(index, tab.title + ("*" if tab.dirty else ""))
            self.tabs.setTabToolTip(index, str(tab.doc.path or "not saved yet"))
        if tab is self.tab():
            self._update_title()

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
        self.statusBar().showMessage(text, 6000)

    def closeEvent(self, event: QCloseEvent) -> None:  # noqa: N802 - Qt API
        for tab in self.all_tabs():
            if not self.confirm_close(tab):
                event.ignore()
                return
        for tab in self.all_tabs():
            self.recovery.discard(self._recovery_key(tab))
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

    def focus_find(self) -> None:
        self.find_box.setFocus()
        self.find_box.selectAll()

    def focus_rename(self, name: bool = False) -> None:
        """F2 edits the id (references follow); a double-click edits the display name."""
        self.docks["dock.inspector"].show()
        self.docks["dock.inspector"].raise_()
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
