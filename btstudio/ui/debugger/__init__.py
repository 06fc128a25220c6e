"""The studio's step-debugger dock (see :mod:`.dock`) and :func:`install`."""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import Qt

from btstudio.ui.debugger.dock import DebuggerDock


def install(window: Any, panel: Any) -> DebuggerDock | None:
    """Dock a debugger for the session the aquarium ``panel`` shows; ``None`` when that
    session runs no trees (steering only)."""
    source = panel.view.source
    if source.session.steering_only:
        return None
    view = panel.view
    dock = DebuggerDock(window, source, view.run_on_source, view.play, view.select)
    add_tab = getattr(window, "add_bottom_tab", None)
    if callable(add_tab):  # the studio's bottom strip, beside Problems and History
        add_tab(dock, "Debugger", "debugger")
    else:
        window.add_dock(dock, "Debugger", Qt.DockWidgetArea.BottomDockWidgetArea, "dock.debugger")
    window.debugger_dock = dock
    return dock


__all__ = ["DebuggerDock", "install"]
