"""Menus, toolbar and shortcuts of the main window (the usual ones of editors)."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from PySide6.QtCore import Qt
from PySide6.QtGui import QAction, QActionGroup, QKeySequence
from PySide6.QtWidgets import QCompleter, QInputDialog, QLineEdit, QMenu, QToolBar

from btstudio.doc.layout import Orientation
from btstudio.registry import NodeKind
from btstudio.ui.subtree_actions import add_subtree_actions

if TYPE_CHECKING:
    from btstudio.ui.main_window import MainWindow

Std = QKeySequence.StandardKey


def _action(
    window: MainWindow, name: str, text: str, slot, shortcut=None, tip: str = ""
) -> QAction:
    action = QAction(text, window)
    action.setObjectName(name)
    if shortcut is not None:
        if isinstance(shortcut, list):
            action.setShortcuts(shortcut)
        else:
            action.setShortcut(shortcut)
    if tip:
        action.setToolTip(tip)
        action.setStatusTip(tip)
    action.triggered.connect(lambda _checked=False: slot())
    window.action_map[name] = action
    window.addAction(action)
    return action


def build_menus(w: MainWindow) -> None:
    """Create every action (``w.action_map[name]``), the menu bar and the toolbar."""
    bar = w.menuBar()
    file_menu = bar.addMenu("&File")
    file_menu.addAction(_action(w, "new", "&New Tree", w.new_document, Std.New))
    file_menu.addAction(_action(w, "open", "&Open…", w.open_dialog, Std.Open))
    w.recent_menu = QMenu("Open &Recent", w)
    file_menu.addMenu(w.recent_menu)
    file_menu.addSeparator()
    file_menu.addAction(_action(w, "save", "&Save", w.save_current, Std.Save))
    file_menu.addAction(_action(w, "save_as", "Save &As…", w.save_as_dialog, Std.SaveAs))
    file_menu.addSeparator()
    file_menu.addAction(_action(w, "close_tab", "&Close Tab", w.close_current_tab, Std.Close))
    file_menu.addAction(_action(w, "quit", "&Quit", w.close, Std.Quit))

    edit = bar.addMenu("&Edit")
    edit.addAction(_action(w, "undo", "&Undo", lambda: w.on_tab("undo"), Std.Undo))
    edit.addAction(
        _action(
            w,
            "redo",
            "&Redo",
            lambda: w.on_tab("redo"),
            [QKeySequence(Std.Redo), QKeySequence("Ctrl+Y")],
        )
    )
    edit.addSeparator()
    edit.addAction(_action(w, "cut", "Cu&t", w.cut, Std.Cut))
    edit.addAction(_action(w, "copy", "&Copy", w.copy, Std.Copy))
    edit.addAction(_action(w, "paste", "&Paste", w.paste, Std.Paste))
    edit.addAction(
        _action(
            w,
            "duplicate",
            "D&uplicate",
            lambda: w.on_tab("duplicate_selected"),
            QKeySequence("Ctrl+D"),
        )
    )
    edit.addAction(
        _action(
            w,
            "delete",
            "&Delete",
            lambda: w.on_tab("delete_selected"),
            [QKeySequence(Std.Delete), QKeySequence("Backspace")],
        )
    )
    edit.addAction(
        _action(w, "select_all", "Select &All", lambda: w.on_tab("select_all"), Std.SelectAll)
    )
    edit.addSeparator()
    edit.addAction(_action(w, "rename", "Re&name…", w.focus_rename, QKeySequence("F2")))
    edit.addAction(
        _action(
            w,
            "quick_add",
            "&Add Node…",
            w.quick_add_popup,
            QKeySequence("Ctrl+Space"),
            "search a node type and add it",
        )
    )
    wrap = QMenu("&Wrap In", w)
    for spec in w.registry:
        if spec.kind in (NodeKind.COMPOSITE, NodeKind.DECORATOR):
            wrap.addAction(
                _action(
                    w,
                    f"wrap_{spec.type_name}",
                    spec.type_name,
                    lambda t=spec.type_name: w.on_tab("wrap_selected", t),
                )
            )
    w.action_map["wrap_Sequence"].setShortcut(QKeySequence("Ctrl+G"))
    edit.addMenu(wrap)
    w.wrap_menu = wrap
    edit.addAction(
        _action(
            w,
            "unwrap",
            "Un&wrap (keep children)",
            lambda: w.on_tab("unwrap_selected"),
            QKeySequence("Ctrl+Shift+G"),
        )
    )
    add_subtree_actions(w, edit, _action)
    edit.addAction(
        _action(
            w,
            "toggle_breakpoint",
            "Toggle &Breakpoint",
            w.toggle_breakpoint,
            QKeySequence("F9"),
            "a breakpoint marker on the card: debugger state, the tree file is unchanged",
        )
    )
    edit.addAction(
        _action(
            w,
            "breakpoint_node",
            "Insert Breakpoint &Node",
            lambda: w.on_tab("toggle_breakpoint_node"),
            tip="wrap the node in a Breakpoint node (saved in the tree file)",
        )
    )
    edit.addAction(
        _action(
            w,
            "move_earlier",
            "Move &Earlier",
            lambda: w.on_tab("move_selected", -1),
            [QKeySequence("Alt+Left"), QKeySequence("Alt+Up")],
        )
    )
    edit.addAction(
        _action(
            w,
            "move_later",
            "Move &Later",
            lambda: w.on_tab("move_selected", 1),
            [QKeySequence("Alt+Right"), QKeySequence("Alt+Down")],
        )
    )

    view = bar.addMenu("&View")
    view.addAction(_action(w, "fit", "&Fit Tree", lambda: w.on_view("fit"), QKeySequence("Ctrl+0")))
    # plain F fits the tree only while the canvas has focus (the aquarium's F follows
    # the selected fish): an action on the tree tabs, not the window
    fit_key = QAction("Fit Tree (canvas focused)", w.tabs)
    fit_key.setShortcut(QKeySequence("F"))
    fit_key.setShortcutContext(Qt.ShortcutContext.WidgetWithChildrenShortcut)
    fit_key.triggered.connect(lambda _checked=False: w.on_view("fit"))
    w.tabs.addAction(fit_key)
    view.addAction(
        _action(
            w,
            "zoom_in",
            "Zoom &In",
            lambda: w.on_view("zoom_by", 1.25),
            [QKeySequence(Std.ZoomIn), QKeySequence("Ctrl+=")],
        )
    )
    view.addAction(
        _action(w, "zoom_out", "Zoom &Out", lambda: w.on_view("zoom_by", 0.8), Std.ZoomOut)
    )
    view.addAction(
        _action(
            w,
            "zoom_reset",
            "&Actual Size",
            lambda: w.on_view("set_zoom", 1.0),
            QKeySequence("Ctrl+1"),
        )
    )
    view.addSeparator()
    group = QActionGroup(w)
    for name, text, orient in (
        ("top_down", "Top-Down Layout", Orientation.TOP_DOWN),
        ("left_right", "Left-Right Layout", Orientation.LEFT_RIGHT),
    ):
        act = _action(w, name, text, lambda o=orient: w.set_orientation(o))
        act.setIconText(text.removesuffix(" Layout"))
        act.setCheckable(True)
        act.setChecked(orient is w.orientation)
        group.addAction(act)
        view.addAction(act)
    view.addAction(
        _action(
            w,
            "auto_layout",
            "Automatic Layout",
            lambda: w.on_tab("auto_layout"),
            QKeySequence("Ctrl+L"),
            "clear manual positions and re-lay out",
        )
    )
    view.addSeparator()
    view.addAction(
        _action(
            w,
            "collapse",
            "Collapse / Expand",
            lambda: w.on_tab("toggle_collapse"),
            QKeySequence("Ctrl+E"),
        )
    )
    view.addAction(
        _action(
            w,
            "expand_all",
            "Expand All",
            lambda: w.on_tab("expand_all"),
            QKeySequence("Ctrl+Shift+E"),
        )
    )
    view.addAction(_action(w, "find", "&Find Node…", w.focus_find, Std.Find))
    follow = _action(
        w,
        "follow_running",
        "Keep Running Leaf in &View",
        lambda: None,
        tip="scroll the canvas to the selected fish's running leaf each tick",
    )
    follow.setCheckable(True)
    view.addAction(follow)
    view.addSeparator()
    view.addAction(
        _action(
            w,
            "maximise_canvas",
            "Maximise Tree &Canvas",
            lambda: w.maximise_pane("canvas"),
            QKeySequence("Ctrl+Shift+1"),
            "the tree canvas fills the centre (again: both panes)",
        )
    )
    view.addAction(
        _action(
            w,
            "maximise_aquarium",
            "Maximise A&quarium",
            lambda: w.maximise_pane("aquarium"),
            QKeySequence("Ctrl+Shift+2"),
            "the aquarium fills the centre (again: both panes)",
        )
    )
    w.docks_menu = view.addMenu("&Panels")
    view.addAction(_action(w, "reset_layout", "Reset Panel Layout", w.reset_layout))

    help_menu = bar.addMenu("&Help")
    help_menu.addAction(
        _action(w, "shortcuts", "&Keyboard Shortcuts", w.show_shortcuts, QKeySequence("F1"))
    )
    help_menu.addAction(_action(w, "demo", "&Demo: a Tour of the Behaviours", lambda: _demo(w)))
    help_menu.addAction(_action(w, "about", "&About btstudio", w.about))

    w.action_map["undo"].setIconText("Undo")
    w.action_map["redo"].setIconText("Redo")
    tools = QToolBar("Main", w)
    tools.setObjectName("toolbar.main")
    tools.setToolButtonStyle(Qt.ToolButtonStyle.ToolButtonTextOnly)
    names: tuple[str | None, ...] = (
        "new",
        "open",
        "save",
        None,
        "undo",
        "redo",
        None,
        "fit",
        "auto_layout",
        "top_down",
        "left_right",
        None,
    )
    for entry in names:
        if entry is None:
            tools.addSeparator()
        else:
            tools.addAction(w.action_map[entry])
    w.find_box = QLineEdit()
    w.find_box.setObjectName("findBox")
    w.find_box.setPlaceholderText("Find node (id, name, type) — Enter: next")
    w.find_box.setClearButtonEnabled(True)
    w.find_box.setMaximumWidth(320)
    w.find_box.returnPressed.connect(lambda: w.on_tab("find_next", w.find_box.text()))
    w.find_completer = QCompleter(w.find_model, w.find_box)
    w.find_completer.setCaseSensitivity(Qt.CaseSensitivity.CaseInsensitive)
    w.find_completer.setFilterMode(Qt.MatchFlag.MatchContains)
    w.find_completer.activated.connect(lambda text: w.on_tab("find_next", text))
    w.find_box.setCompleter(w.find_completer)
    tools.addWidget(w.find_box)
    w.addToolBar(tools)


def build_context_menu(w: MainWindow, node_id: str | None) -> QMenu:
    """Right-click menu of the canvas: add/wrap/edit on a node, paste/layout elsewhere."""
    menu = QMenu(w)
    acts = w.action_map
    if node_id is not None:
        add = menu.addMenu("Add Child")
        for category, specs in w.registry.categories().items():
            sub = add.addMenu(category)
            for spec in specs:
                action = sub.addAction(spec.type_name)
                action.setToolTip(spec.doc)
                action.triggered.connect(lambda _c=False, t=spec.type_name: w.on_tab("add_node", t))
        menu.addMenu(w.wrap_menu)
        tab = w.tab()
        if tab is not None and node_id in w.breakpoints.of(tab.doc):
            breakpoint_menu(w, menu, tab, node_id)
        if w.on_tab("selected_subtree") is not None:
            for sub_name in ("expand_subtree", "open_subtree", "inline_subtree"):
                menu.addAction(acts[sub_name])
        else:
            menu.addAction(acts["extract_subtree"])
        for name in (
            "unwrap",
            "toggle_breakpoint",
            "collapse",
            None,
            "cut",
            "copy",
            "paste",
            "duplicate",
            "delete",
            None,
            "rename",
            "move_earlier",
            "move_later",
        ):
            if name is None:
                menu.addSeparator()
            else:
                menu.addAction(acts[name])
    else:
        for name in ("paste", None, "fit", "auto_layout", "expand_all", "select_all"):
            if name is None:
                menu.addSeparator()
            else:
                menu.addAction(acts[name])
    return menu


def breakpoint_menu(w: MainWindow, menu: QMenu, tab: Any, node_id: str) -> QMenu:
    """The breakpoint marker's menu: condition, one fish, enable, remove."""
    bp = w.breakpoints.of(tab.doc)[node_id]
    sub = menu.addMenu("Breakpoint")
    sub.setObjectName("menu.breakpoint")

    def update(**changes: Any) -> None:
        problem = w.breakpoints.update(tab, node_id, **changes)
        if problem:
            w.show_message(problem)

    def ask_condition() -> None:
        text, ok = QInputDialog.getText(
            w,
            "Breakpoint condition",
            "Pause only when (agent, time, tick, dt, status; e.g. status == FAILED):",
            text=bp.condition,
        )
        if ok:
            update(condition=text.strip())

    def ask_fish() -> None:
        text, ok = QInputDialog.getText(
            w, "Breakpoint fish", "Pause only for fish number:", text=str(bp.fish or "")
        )
        if ok:
            try:
                update(fish=int(text) if text.strip() else None)
            except ValueError:
                w.show_message(f"not a fish number: {text!r}")

    sub.addAction("Condition…", ask_condition).setObjectName("bp.condition")
    sub.addAction("Only for Fish…", ask_fish).setObjectName("bp.fish")
    selected = w.selected_fish
    if selected is not None:
        sub.addAction(f"Only for the Selected Fish #{selected}", lambda: update(fish=selected))
    if bp.fish is not None or bp.condition:
        sub.addAction("Any Fish, No Condition", lambda: update(fish=None, condition=""))
    sub.addAction(
        "Disable" if bp.enabled else "Enable", lambda: update(enabled=not bp.enabled)
    ).setObjectName("bp.enable")
    sub.addAction("Remove", lambda: w.breakpoints.remove(tab, node_id)).setObjectName("bp.remove")
    return sub


CANVAS_KEYS = (
    ("F (canvas focused)", "fit the tree"),
    ("Arrow keys", "select parent / child / sibling"),
    ("Middle drag, Space + drag", "pan"),
    ("Wheel", "zoom at the pointer"),
    ("Drag a card onto a node", "make it the node's last child"),
    ("Drag a card between children", "insert it there"),
    ("Drag a card onto empty canvas", "pin it there (Automatic Layout unpins)"),
    ("Drag on empty canvas", "rubber-band select; Ctrl+click adds to the selection"),
    ("Esc during a drag", "cancel the drag"),
)


def shortcut_table(w: MainWindow) -> list[tuple[str, str]]:
    """(keys, what they do) for every action with a shortcut, then the canvas gestures."""
    rows = []
    for action in w.action_map.values():
        keys = ", ".join(
            s.toString(QKeySequence.SequenceFormat.NativeText) for s in action.shortcuts()
        )
        if keys:
            rows.append((keys, action.text().replace("&", "")))
    return rows + list(CANVAS_KEYS)


def _demo(w: MainWindow) -> None:
    """Help ▸ Demo: play the shipped tour in the aquarium (again: restart it)."""
    from btstudio.ui.demo_player import start_demo

    start_demo(w)
