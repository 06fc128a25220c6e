"""The editor's SubTree gestures: expand in place, open the file, extract, inline.

:class:`SubtreeTabMixin` gives an :class:`~btstudio.ui.editor_tab.EditorTab` what it
needs on its selection (each edit is one undoable command, see
:mod:`btstudio.doc.subtree_edits`); :func:`add_subtree_actions` makes the window's
actions (Edit menu, context menu) that call them.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QFileDialog, QMenu

from btstudio.doc.subtree import SUBTREE, ParseCache, Resolved, referenced_path
from btstudio.doc.subtree_edits import ExtractSubtree, InlineSubtree
from btstudio.ui.canvas.subtree_item import SubtreeItem

if TYPE_CHECKING:
    from btstudio.doc.commands import Command
    from btstudio.doc.document import TreeDocument
    from btstudio.ui.canvas.scene import TreeScene
    from btstudio.ui.main_window import MainWindow

#: The window's SubTree actions, in menu order (``window.action_map`` names).
ACTIONS = ("expand_subtree", "open_subtree", "extract_subtree", "inline_subtree")


class SubtreeTabMixin:
    """SubTree gestures of an editor tab (mixed into ``EditorTab``)."""

    doc: TreeDocument
    scene: TreeScene
    resolved: Resolved | None = None

    push: Callable[[Command], bool]  # provided by EditorTab
    selected: Callable[[], list[str]]  # provided by EditorTab
    revalidate: Callable[[], object]  # provided by EditorTab: calls show_subtrees

    @property
    def parse_cache(self) -> ParseCache:
        """Parsed included files, kept while unchanged on disk (revalidation is per edit)."""
        found: ParseCache | None = getattr(self, "_parse_cache", None)
        if found is None:
            found = {}
            self._parse_cache = found
        return found

    @property
    def expanded_subtrees(self) -> set[str]:
        found: set[str] | None = getattr(self, "_expanded_subtrees", None)
        if found is None:
            found = set()
            self._expanded_subtrees = found
        return found

    def show_subtrees(self, resolved: Resolved) -> None:
        """Give every SubTree card its resolved subtree (and expansion); relayout once."""
        self.resolved = resolved
        changed = False
        for node_id, item in self.scene.items_by_id.items():
            if isinstance(item, SubtreeItem):
                root = resolved.subtrees.get(node_id)
                if item.set_resolved(root, self.doc.registry, node_id in self.expanded_subtrees):
                    self.scene.refresh_node(node_id)
                    changed = True
        if changed:
            self.scene.relayout()

    def selected_subtree(self) -> str | None:
        """The selected SubTree node (the first one of the selection), if any."""
        return next((i for i in self.selected() if self.doc.node(i).type == SUBTREE), None)

    def toggle_subtree_expanded(self, node_id: str | None = None) -> bool:
        """Show or hide a SubTree node's subtree inside its card; returns the new state."""
        node_id = node_id or self.selected_subtree()
        if node_id is None:
            return False
        shown = self.expanded_subtrees
        shown.symmetric_difference_update({node_id})
        self.revalidate()  # resolves the references afresh and shows them
        return node_id in shown

    def subtree_path(self, node_id: str | None = None) -> Path | None:
        """The file a SubTree node names (None when it names none or the tree is unsaved)."""
        node_id = node_id or self.selected_subtree()
        if node_id is None or self.doc.path is None:
            return None
        file = self.doc.node(node_id).params.get("file")
        if not isinstance(file, str) or not file:
            return None
        return Path(referenced_path(os.fspath(self.doc.path), file))

    def shows_node(self, node_id: str) -> bool:
        """Whether the canvas has a card for run-time id ``node_id`` (prefixed ids too)."""
        if node_id in self.doc:
            return True
        return any(
            node_id in item.inner
            for item in self.scene.items_by_id.values()
            if isinstance(item, SubtreeItem)
        )

    def extract_selected(self, target: str | os.PathLike[str]) -> bool:
        """Move the selected node's subtree to the new tree file ``target``."""
        chosen = self.selected()
        return bool(chosen) and self.push(ExtractSubtree(chosen[0], target))

    def inline_selected(self) -> bool:
        """Replace the selected SubTree node by the root of the file it names."""
        node_id = self.selected_subtree()
        return node_id is not None and self.push(InlineSubtree(node_id))


def _extract(window: MainWindow) -> None:
    tab = window.tab()
    if tab is None or not tab.selected():
        return
    if tab.doc.path is None:
        window.show_message("save the tree first: a subtree file is named relative to it")
        return
    start = str(tab.doc.path.parent / f"{tab.selected()[0]}.yaml")
    path, _ = QFileDialog.getSaveFileName(window, "Extract to subtree file", start, "*.yaml")
    if path:
        tab.extract_selected(path)


def _open(window: MainWindow) -> None:
    tab = window.tab()
    path = tab.subtree_path() if tab is not None else None
    if path is None:
        window.show_message("select a SubTree node of a saved tree")
        return
    window.open_file(path)


def add_subtree_actions(window: MainWindow, menu: QMenu, make: Any) -> None:
    """Create the SubTree actions with ``make`` (the menus' action factory), add to ``menu``."""
    entries = (
        (
            "expand_subtree",
            "E&xpand Subtree in Place",
            lambda: window.on_tab("toggle_subtree_expanded"),
            QKeySequence("Ctrl+T"),
            "show the referenced tree inside the card",
        ),
        (
            "open_subtree",
            "&Open Subtree File",
            lambda: _open(window),
            QKeySequence("Ctrl+Shift+T"),
            "open the file a SubTree node names in its own tab",
        ),
        (
            "extract_subtree",
            "Extract to Su&btree…",
            lambda: _extract(window),
            None,
            "move the selected node's subtree to a new tree file, leaving a SubTree node",
        ),
        (
            "inline_subtree",
            "&Inline Subtree",
            lambda: window.on_tab("inline_selected"),
            None,
            "replace the SubTree node by the tree it names",
        ),
    )
    sub = menu.addMenu("S&ubtree")
    for name, text, slot, shortcut, tip in entries:
        action: QAction = make(window, name, text, slot, shortcut, tip)
        sub.addAction(action)
