"""One open tree file: document, command stack, canvas, live validation and file I/O.

Menus, shortcuts and tests call the editing methods here; each turns the selection into
one command (:mod:`btstudio.doc.edits`), so every gesture is one undo step.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QTimer, Signal
from PySide6.QtWidgets import QVBoxLayout, QWidget

from btstudio.doc import clipboard, edits
from btstudio.doc import events as ev
from btstudio.doc.command_stack import CommandStack
from btstudio.doc.commands import Command, Macro, ReorderNode, SetUi
from btstudio.doc.document import EditError, TreeDocument
from btstudio.doc.layout import Orientation
from btstudio.doc.subtree import resolve_document
from btstudio.doc.tree_file import dump_tree, save_tree
from btstudio.doc.tree_validate import Locator, condition_warnings
from btstudio.ui.canvas.scene import TreeScene
from btstudio.ui.canvas.view import TreeView
from btstudio.ui.subtree_actions import SubtreeTabMixin
from btstudio.yamlio import Problem


class EditorTab(SubtreeTabMixin, QWidget):
    """The canvas page of one document inside the main window's tab bar."""

    selection_changed = Signal(list)
    problems_changed = Signal(list)
    state_changed = Signal()  # title, dirty mark, undo/redo availability
    message = Signal(str)

    def __init__(
        self,
        doc: TreeDocument,
        orientation: Orientation = Orientation.TOP_DOWN,
        parent: QWidget | None = None,
    ):
        super().__init__(parent)
        self.doc = doc
        self.stack = CommandStack(doc)
        self.scene = TreeScene(doc, orientation)
        self.scene.setParent(self)
        self.view = TreeView(self.scene, self.push)
        self.problems: list[Problem] = []
        self._find_hits: list[str] = []
        self._find_text = ""
        self._find_at = -1
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.view)
        self._validate_timer = QTimer(self)
        self._validate_timer.setSingleShot(True)
        self._validate_timer.setInterval(150)
        self._validate_timer.timeout.connect(self.revalidate)
        self.scene.selectionChanged.connect(self._selection_changed)
        self.view.message.connect(self.message)
        self.view.navigate = self.navigate
        self.stack.on_change(self.state_changed.emit)
        doc.events.connect(self._on_event)
        self.revalidate()

    # ------------------------------------------------------------------ state
    @property
    def title(self) -> str:
        return self.doc.title

    @property
    def dirty(self) -> bool:
        return not self.stack.is_clean

    def close_document(self) -> None:
        """Detach from the document (the tab is about to be deleted)."""
        self._validate_timer.stop()
        self.scene.selectionChanged.disconnect(self._selection_changed)
        self.doc.events.disconnect(self._on_event)
        self.scene.close()

    def _on_event(self, event: ev.DocEvent) -> None:
        if not isinstance(event, ev.CleanChanged):
            self._validate_timer.start()

    def revalidate(self) -> list[Problem]:
        """Run the tree validator now (normally 150 ms after the last change)."""
        self._validate_timer.stop()
        file = str(self.doc.path) if self.doc.path else self.doc.title
        resolved = resolve_document(
            self.doc.tree, self.doc.registry, self.doc.path, file, self.parse_cache
        )
        self.problems = resolved.problems  # with those of the files its SubTree nodes name
        self.problems += condition_warnings(self.doc.tree, self.doc.registry, Locator(file))
        by_node: dict[str, list[str]] = {}
        for p in self.problems:
            if p.node_id and p.file in (file, "<tree>"):  # this file's cards only
                text = f"warning: {p.message}" if p.is_warning else p.message
                by_node.setdefault(p.node_id, []).append(text)
        self.scene.set_problems(by_node)
        self.show_subtrees(resolved)
        self.problems_changed.emit(self.problems)
        return self.problems

    # ------------------------------------------------------------------ commands
    def push(self, command: Command) -> bool:
        """Run ``command`` as one undo step; a refused edit becomes a status message."""
        try:  # weighted RandomSelectors keep one weight per child, in the same step
            self.stack.push(edits.keep_weights(self.doc, command))
        except EditError as exc:
            self.message.emit(str(exc))
            return False
        return True

    def undo(self) -> None:
        self.stack.undo()

    def redo(self) -> None:
        self.stack.redo()

    # ------------------------------------------------------------------ selection
    def selected(self) -> list[str]:
        return self.scene.selected_ids()

    def select(self, ids: list[str], jump: bool = False) -> None:
        self.scene.select_ids(ids)
        if jump and ids:
            self.view.jump_to(ids[0])

    def select_node(self, node_id: str) -> None:
        """Select one node, expanding collapsed ancestors so it is visible, and show it."""
        if node_id not in self.doc:
            return
        closed = [a for a in self.doc.ancestors(node_id) if self.doc.node(a).ui.get("collapsed")]
        if closed:
            self.push(Macro("expand", [SetUi(a, "collapsed", present=False) for a in closed]))
        self.select([node_id], jump=True)

    def _selection_changed(self) -> None:
        self.selection_changed.emit(self.selected())

    def select_all(self) -> None:
        self.select([n.id for n in self.doc.nodes()])

    # ------------------------------------------------------------------ edits
    def add_node(self, type_name: str) -> str | None:
        """Add ``type_name`` under the selected node (or after a selected leaf)."""
        sel = self.selected()
        parent, index = edits.paste_target(self.doc, sel[-1] if sel else None)
        try:
            command, new_id = edits.add_child(self.doc, parent, type_name, index)
        except EditError as exc:
            self.message.emit(str(exc))
            return None
        if not self.push(command):
            return None
        self.select([new_id])
        return new_id

    def delete_selected(self) -> bool:
        try:
            command = edits.delete(self.doc, self.selected())
        except EditError as exc:
            self.message.emit(str(exc))
            return False
        return self.push(command)

    def copy_text(self) -> str | None:
        sel = self.selected()
        return clipboard.copy_text(self.doc, sel) if sel else None

    def paste_text(self, text: str) -> list[str]:
        """Paste clipboard text into/after the selection; selects and returns the new ids."""
        nodes = clipboard.parse_text(text)
        if not nodes:
            self.message.emit("the clipboard holds no btstudio nodes")
            return []
        sel = self.selected()
        parent, index = edits.paste_target(self.doc, sel[-1] if sel else None)
        try:
            command, new_ids = edits.paste(self.doc, nodes, parent, index)
        except EditError as exc:
            self.message.emit(str(exc))
            return []
        if not self.push(command):
            return []
        self.select(new_ids)
        return new_ids

    def duplicate_selected(self) -> list[str]:
        text = self.copy_text()
        if text is None:
            return []
        ids = clipboard.top_level(self.doc, self.selected())
        nodes = clipboard.parse_text(text) or []
        parent = self.doc.parent_id(ids[-1])
        if parent is None:
            self.message.emit("the root cannot be duplicated")
            return []
        try:
            command, new_ids = edits.paste(self.doc, nodes, parent, self.doc.index_of(ids[-1]) + 1)
        except EditError as exc:
            self.message.emit(str(exc))
            return []
        if self.push(command):
            self.select(new_ids)
            return new_ids
        return []

    def wrap_selected(self, type_name: str) -> str | None:
        try:
            command, wrapper_id = edits.wrap(self.doc, self.selected(), type_name)
        except EditError as exc:
            self.message.emit(str(exc))
            return None
        if self.push(command):
            self.select([wrapper_id])
            return wrapper_id
        return None

    def unwrap_selected(self) -> bool:
        sel = self.selected()
        try:
            command = edits.unwrap(self.doc, sel)
        except EditError as exc:
            self.message.emit(str(exc))
            return False
        kids = self.doc.children_ids(sel[0])
        if self.push(command):
            self.select(kids)
            return True
        return False

    def toggle_breakpoint_node(self) -> bool:
        """Wrap the selected node in a ``Breakpoint`` node (in the file), or remove it
        again. F9 instead sets a breakpoint that is debugger state only."""
        sel = clipboard.top_level(self.doc, self.selected())
        if len(sel) != 1:
            self.message.emit("select one node to toggle its breakpoint")
            return False
        try:
            command, keep = edits.toggle_breakpoint(self.doc, sel[0])
        except EditError as exc:
            self.message.emit(str(exc))
            return False
        if self.push(command):
            self.select([keep])
            return True
        return False

    def navigate(self, step: str) -> str | None:
        """Move the selection: ``parent``, ``child``, ``previous`` or ``next`` sibling."""
        sel = self.selected()
        if not sel:
            self.select([self.doc.root.id])
            return self.doc.root.id
        current = sel[-1]
        target: str | None = None
        parent = self.doc.parent_id(current)
        if step == "parent":
            target = parent
        elif step == "child":
            node = self.doc.node(current)
            target = node.children[0].id if node.children and not node.ui.get("collapsed") else None
        elif parent is not None:
            siblings = self.doc.children_ids(parent)
            k = siblings.index(current) + (1 if step == "next" else -1)
            target = siblings[k] if 0 <= k < len(siblings) else None
        if target is not None:
            self.select([target], jump=False)
            self.view.ensureVisible(self.scene.items_by_id[target], 40, 40)
        return target

    def move_selected(self, delta: int) -> bool:
        sel = clipboard.top_level(self.doc, self.selected())
        if len(sel) != 1:
            self.message.emit("select one node to reorder it")
            return False
        try:
            command = ReorderNode(self.doc, sel[0], delta)
        except EditError as exc:
            self.message.emit(str(exc))
            return False
        if command.new_index == self.doc.index_of(sel[0]):
            return False
        ok = self.push(command)
        self.select(sel)
        return ok

    def toggle_collapse(self) -> None:
        sel = [i for i in self.selected() if self.doc.node(i).children]
        if not sel:
            return
        collapse = not all(self.doc.node(i).ui.get("collapsed") for i in sel)
        commands: list[Command] = [
            SetUi(i, "collapsed", True) if collapse else SetUi(i, "collapsed", present=False)
            for i in sel
        ]
        self.push(commands[0] if len(commands) == 1 else Macro("collapse", commands))
        self.select(sel)

    def expand_all(self) -> None:
        commands: list[Command] = [
            SetUi(n.id, "collapsed", present=False)
            for n in self.doc.nodes()
            if n.ui.get("collapsed")
        ]
        if commands:
            self.push(Macro("expand all", commands))

    def auto_layout(self) -> None:
        command = edits.clear_positions(self.doc)
        if command is not None:
            self.push(command)
        self.view.fit()

    def set_orientation(self, orientation: Orientation) -> None:
        self.scene.set_orientation(orientation)
        self.view.fit()

    def set_statuses(self, statuses: dict[str, str | None]) -> None:
        """Colour the cards by run status (SUCCESS/RUNNING/FAILED/ERROR), for the debugger."""
        self.scene.set_statuses(statuses)

    def show_running_leaf(self, statuses: dict[str, str]) -> str | None:
        """Scroll the canvas so the deepest RUNNING leaf (else the last visited leaf)
        is in view; returns its id."""
        leaves = [n.id for n in self.doc.nodes() if not n.children and n.id in statuses]
        running = [i for i in leaves if statuses[i] == "RUNNING"]
        chosen = running or leaves
        target = chosen[-1] if chosen else None
        item = self.scene.items_by_id.get(target) if target is not None else None
        if item is None or not item.isVisible():
            return None
        self.view.ensureVisible(item, 60, 60)
        return target

    # ------------------------------------------------------------------ search
    def find_next(self, text: str) -> str | None:
        """Select and show the next node whose id, name or type contains ``text``."""
        if text != self._find_text:
            self._find_text = text
            self._find_hits = self.doc.find_nodes(text)
            self._find_at = -1
        if not self._find_hits:
            self.message.emit(f"no node matches '{text}'")
            return None
        self._find_at = (self._find_at + 1) % len(self._find_hits)
        node_id = self._find_hits[self._find_at]
        self.select_node(node_id)
        self.message.emit(f"{self._find_at + 1}/{len(self._find_hits)}: {node_id}")
        return node_id

    # ------------------------------------------------------------------ files
    def text(self) -> str:
        return dump_tree(self.doc.tree)

    def save(self, path: str | Path | None = None) -> Path:
        """Write the tree atomically to ``path`` (default: its own file); marks it clean."""
        target = Path(path) if path is not None else self.doc.path
        if target is None:
            raise ValueError("no file name to save to")
        save_tree(target, self.doc.tree)
        self.doc.path = target
        self.stack.set_clean()
        self.state_changed.emit()
        return target
