"""The node palette: every registered type by category, searchable, draggable.

Built from the registry (``Registry.categories()``), never from a hand-kept list; each
entry's tooltip is the type's doc, description and parameters. Under "Subtrees" it lists
the project's tree files (``trees/**.yaml``, kept current by a file watcher): dragging
one onto the canvas adds a ``SubTree`` node naming it relative to the edited file.
"""

from __future__ import annotations

from pathlib import Path

from PySide6.QtCore import QFileSystemWatcher, QMimeData, Qt, Signal
from PySide6.QtGui import QColor, QIcon, QPainter, QPixmap
from PySide6.QtWidgets import (
    QAbstractItemView,
    QLineEdit,
    QTreeWidget,
    QTreeWidgetItem,
    QVBoxLayout,
    QWidget,
)

from btstudio.registry import NodeKind, NodeSpec, Registry
from btstudio.ui import theme
from btstudio.ui.canvas.view import NODE_TYPE_MIME, SUBTREE_FILE_MIME

TYPE_ROLE = Qt.ItemDataRole.UserRole + 1
FILE_ROLE = Qt.ItemDataRole.UserRole + 2
SUBTREES = "Subtrees"


def subtree_mime(path: str | Path) -> QMimeData:
    """The drag payload of a tree file under "Subtrees" (a SubTree node naming it)."""
    mime = palette_mime("SubTree")
    mime.setData(SUBTREE_FILE_MIME, str(Path(path).resolve()).encode("utf-8"))
    return mime


def project_trees_dir() -> Path:
    """``trees/`` in the working directory, else the project's own."""
    here = Path.cwd() / "trees"
    if here.is_dir():
        return here
    from btstudio.engine.loading import TREES_DIR

    return TREES_DIR


def palette_mime(type_name: str) -> QMimeData:
    """The drag payload of a palette entry (also what tests drop on the canvas)."""
    mime = QMimeData()
    mime.setData(NODE_TYPE_MIME, type_name.encode("utf-8"))
    mime.setText(type_name)
    return mime


def kind_icon(kind: NodeKind | None) -> QIcon:
    pix = QPixmap(14, 14)
    pix.fill(QColor(0, 0, 0, 0))
    painter = QPainter(pix)
    painter.setRenderHint(QPainter.RenderHint.Antialiasing)
    painter.setPen(Qt.PenStyle.NoPen)
    painter.setBrush(theme.kind_colour(kind))
    painter.drawRoundedRect(1, 1, 12, 12, 3, 3)
    painter.end()
    return QIcon(pix)


def spec_tooltip(spec: NodeSpec) -> str:
    params = "".join(
        f"<br>&nbsp;&nbsp;<b>{p.name}</b> <i>{p.type.value}</i>"
        + (f" [{p.describe_range()}]" if p.describe_range() else "")
        + (f" = {p.default!r}" if not p.required and p.default is not None else "")
        + (" (required)" if p.required else "")
        + f" — {p.doc}"
        for p in spec.params
    )
    body = f"<br><br>{spec.description}" if spec.description else ""
    arity = spec.children.describe()
    return f"<b>{spec.type_name}</b> <i>({spec.kind.value}, {arity})</i><br>{spec.doc}{body}" + (
        f"<br><br>Parameters:{params}" if params else ""
    )


class _PaletteTree(QTreeWidget):
    def mimeData(self, items: list[QTreeWidgetItem]) -> QMimeData:  # type: ignore[override]
        files = [i.data(0, FILE_ROLE) for i in items if i.data(0, FILE_ROLE)]
        if files:
            return subtree_mime(files[0])
        names = [i.data(0, TYPE_ROLE) for i in items if i.data(0, TYPE_ROLE)]
        return palette_mime(names[0]) if names else QMimeData()

    def mimeTypes(self) -> list[str]:
        return [NODE_TYPE_MIME]


class Palette(QWidget):
    """Search field over a category tree; double-click (or Enter) asks to add the type."""

    add_requested = Signal(str)

    def __init__(
        self, registry: Registry, parent: QWidget | None = None, trees_dir: Path | None = None
    ):
        super().__init__(parent)
        self.registry = registry
        self.trees_dir = trees_dir or project_trees_dir()
        self.file_items: dict[str, QTreeWidgetItem] = {}
        self.watcher = QFileSystemWatcher(self)
        self.watcher.directoryChanged.connect(lambda _d: self.list_tree_files())
        self.search = QLineEdit()
        self.search.setPlaceholderText("Search nodes…")
        self.search.setClearButtonEnabled(True)
        self.tree = _PaletteTree()
        self.tree.setHeaderHidden(True)
        self.tree.setDragEnabled(True)
        self.tree.setDragDropMode(QAbstractItemView.DragDropMode.DragOnly)
        self.tree.setSelectionMode(QAbstractItemView.SelectionMode.SingleSelection)
        self.tree.setIndentation(14)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(4, 4, 4, 4)
        layout.addWidget(self.search)
        layout.addWidget(self.tree)
        self.items: dict[str, QTreeWidgetItem] = {}
        self._build()
        self.list_tree_files()
        self.search.textChanged.connect(self.filter)
        self.tree.itemActivated.connect(self._activated)

    def _build(self) -> None:
        self.tree.clear()
        self.items.clear()
        for category, specs in self.registry.categories().items():
            group = QTreeWidgetItem([category])
            group.setFlags(Qt.ItemFlag.ItemIsEnabled)
            font = group.font(0)
            font.setBold(True)
            group.setFont(0, font)
            self.tree.addTopLevelItem(group)
            for spec in specs:
                item = QTreeWidgetItem([spec.type_name])
                item.setData(0, TYPE_ROLE, spec.type_name)
                item.setIcon(0, kind_icon(spec.kind))
                item.setToolTip(0, spec_tooltip(spec))
                item.setFlags(
                    Qt.ItemFlag.ItemIsEnabled
                    | Qt.ItemFlag.ItemIsSelectable
                    | Qt.ItemFlag.ItemIsDragEnabled
                )
                group.addChild(item)
                self.items[spec.type_name] = item
            group.setExpanded(True)

    def list_tree_files(self, trees_dir: Path | None = None) -> list[str]:
        """(Re)list the tree files under ``trees_dir`` (default: the current one) in the
        "Subtrees" group; returns their paths relative to it."""
        if trees_dir is not None:
            self.trees_dir = trees_dir
        folder = self.trees_dir
        files = sorted(folder.rglob("*.yaml")) if folder.is_dir() else []
        group = next(
            (
                g
                for i in range(self.tree.topLevelItemCount())
                if (g := self.tree.topLevelItem(i)) is not None and g.text(0) == SUBTREES
            ),
            None,
        )
        if group is None:
            group = QTreeWidgetItem([SUBTREES])
            group.setFlags(Qt.ItemFlag.ItemIsEnabled)
            font = group.font(0)
            font.setBold(True)
            group.setFont(0, font)
            self.tree.addTopLevelItem(group)
        for k in reversed(range(group.childCount())):  # the SubTree type itself stays
            child = group.child(k)
            if child is not None and child.data(0, FILE_ROLE):
                group.removeChild(child)
        self.file_items.clear()
        spec = self.registry.get("SubTree") if "SubTree" in self.registry else None
        for path in files:
            rel = path.relative_to(folder).as_posix()
            item = QTreeWidgetItem([rel])
            item.setData(0, FILE_ROLE, str(path))
            item.setIcon(0, kind_icon(spec.kind if spec else None))
            item.setToolTip(0, f"<b>{rel}</b><br>drag onto the canvas: a SubTree node running it")
            item.setFlags(
                Qt.ItemFlag.ItemIsEnabled
                | Qt.ItemFlag.ItemIsSelectable
                | Qt.ItemFlag.ItemIsDragEnabled
            )
            group.addChild(item)
            self.file_items[rel] = item
        group.setExpanded(True)
        group.setHidden(group.childCount() == 0)
        watched = self.watcher.directories()
        if watched:
            self.watcher.removePaths(watched)
        if folder.is_dir():
            self.watcher.addPaths([str(folder), *(str(d) for d in folder.rglob("*") if d.is_dir())])
        self.filter(self.search.text())
        return list(self.file_items)

    def filter(self, text: str) -> None:
        """Show types whose name, category or doc contains ``text``."""
        needle = text.strip().lower()
        for i in range(self.tree.topLevelItemCount()):
            group = self.tree.topLevelItem(i)
            assert group is not None
            shown = 0
            for k in range(group.childCount()):
                item = group.child(k)
                assert item is not None
                if item.data(0, FILE_ROLE):
                    hay = f"{item.text(0)} {SUBTREES}".lower()
                else:
                    spec = self.registry.get(item.data(0, TYPE_ROLE))
                    hay = f"{spec.type_name} {spec.category} {spec.doc}".lower()
                hit = not needle or needle in hay
                item.setHidden(not hit)
                shown += hit
            group.setHidden(shown == 0)

    def visible_types(self) -> list[str]:
        return [
            name
            for name, item in self.items.items()
            if not item.isHidden() and not (item.parent() or item).isHidden()
        ]

    def _activated(self, item: QTreeWidgetItem, _column: int) -> None:
        type_name = item.data(0, TYPE_ROLE)
        if type_name:
            self.add_requested.emit(type_name)
