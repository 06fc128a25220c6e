"""Render the whole studio window offscreen to a PNG (``btstudio shot --window``)."""

from __future__ import annotations

import tempfile
from pathlib import Path

from PySide6.QtCore import QBuffer, QByteArray, QIODevice, QSettings

from btstudio.ui.app import application, default_tree, find_trees_dir
from btstudio.ui.main_window import MainWindow
from btstudio.yamlio import atomic_write_bytes


def render_window(
    out_path: str | Path,
    tree_path: str | Path | None = None,
    size: tuple[int, int] = (1600, 1000),
    with_aquarium: bool = True,
) -> None:
    """Open ``tree_path`` (default tree when None) in a fresh window and save a grab.

    Uses throw-away settings and recovery folders, so the shot never depends on (or
    changes) the user's remembered layout. Raises ``LoadError`` for a broken tree.
    """
    app = application()
    with tempfile.TemporaryDirectory() as tmp:
        settings = QSettings(str(Path(tmp) / "shot.ini"), QSettings.Format.IniFormat)
        window = MainWindow(settings=settings, recovery_dir=Path(tmp) / "recovery")
        if with_aquarium:
            from btstudio.ui.app import dock_aquarium

            dock_aquarium(window)
        path = Path(tree_path) if tree_path is not None else default_tree(find_trees_dir())
        if path is not None:
            from btstudio.doc.tree_file import load_tree

            load_tree(path, window.registry)  # raise the located errors, no dialog
            tab = window.open_file(path)
        else:
            tab = window.new_document()
        window.resize(*size)
        window.show()
        for _ in range(5):
            app.processEvents()
        if tab is not None:
            tab.view.fit_readable()
            tab.select([tab.doc.root.id])
        for _ in range(5):
            app.processEvents()
        image = window.grab()  # GL docks are grabbed through their framebuffers
        out = Path(out_path)
        encoded = QByteArray()
        buffer = QBuffer(encoded)
        buffer.open(QIODevice.OpenModeFlag.WriteOnly)
        if not image.save(buffer, "PNG"):
            raise OSError(f"could not encode {out}")
        atomic_write_bytes(out, bytes(encoded.data()))
        window.autosave_timer.stop()
        for t in window.all_tabs():
            t.stack.set_clean()
        window.close()
        window.deleteLater()
        app.processEvents()
