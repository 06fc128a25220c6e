"""Wiring the aquarium to the studio: fish selection → tree canvas, edited tree → fish.

* Selecting a fish in the view calls ``window.select_fish(index)``; the window asks the
  source's ``running_path(index)`` and highlights those nodes on the canvas.
* The tree in the front tab is the one the fish run: edits to that document are
  hot-reloaded into the running session (debounced, by tree name, keeping per-agent
  state by node id — :meth:`btstudio.engine.session.Session.reload_tree`).
* A front tab holding a file that running trees include (SubTree) reloads every tree
  that uses it (:meth:`btstudio.engine.session.Session.reload_included`).
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtCore import QObject, QTimer, Signal

from btstudio.doc import events as ev
from btstudio.doc.document import TreeDocument
from btstudio.doc.tree_data import TreeData
from btstudio.engine.aquarium_source import AquariumSource
from btstudio.engine.session import Session

if TYPE_CHECKING:
    from btstudio.ui.main_window import MainWindow

RELOAD_DELAY_MS = 400


class StudioLink(QObject):
    """Keeps the running session in step with the window's front document.

    ``run_on_source`` executes a call on the source's thread (the view's simulation thread
    when it has one), so a reload never races a step; messages come back as a queued
    signal to the window's status bar.
    """

    message = Signal(str)

    def __init__(
        self,
        window: MainWindow | None,
        source: AquariumSource | None,
        run_on_source: Callable[[Callable[[], None]], None] | None = None,
    ) -> None:
        super().__init__(window)
        self.window = window
        self.source = source
        self._run = run_on_source or (lambda call: call())
        if window is not None:
            self.message.connect(window.show_message)
        self.reloads: list[str] = []  # names of trees reloaded (for tests and the status bar)
        self._doc: TreeDocument | None = None
        self._timer = QTimer(self)
        self._timer.setSingleShot(True)
        self._timer.setInterval(RELOAD_DELAY_MS)
        self._timer.timeout.connect(self.reload_now)
        if window is not None:
            window.current_tab_changed.connect(lambda _tab: self.follow(window.current_document()))
            self.follow(window.current_document())

    def follow(self, doc: TreeDocument | None) -> None:
        """Listen to ``doc`` (the front tab's document) instead of the previous one."""
        if self._doc is not None:
            self._doc.events.disconnect(self._changed)
        self._doc = doc
        if doc is not None:
            doc.events.connect(self._changed)
            self._timer.start()

    def _changed(self, event: object) -> None:
        # editor-only data (card positions, collapse, comments) and the saved mark do not
        # change what the fish run: no reload (and no "now runs" message) for a card drag
        if not isinstance(event, ev.UiChanged | ev.CleanChanged):
            self._timer.start()

    @property
    def pending(self) -> bool:
        """Whether a reload is scheduled (an edit arrived within the debounce delay)."""
        return self._timer.isActive()

    def reload_now(self) -> bool:
        """Reload the followed document's tree into the session; False if it does not run.

        The reload itself happens on the source's thread; ``reloads`` lists the tree names
        once done (at once when the source runs on this thread).
        """
        doc = self._doc
        if self.source is None or doc is None:
            return False
        session = self.source.session
        tree = doc.tree.clone()
        if doc.tree.name not in session.trees:
            path = doc.path  # a file that running trees include (SubTree): reload those
            if path is None or not any(s.uses(path) for s in session.trees.values()):
                return False
            self._run(lambda: self._reload_included(session, path, tree))
            return True
        if doc.path is not None:
            tree.source = str(doc.path)
        self._run(lambda: self._reload(session, tree))
        return True

    def _reload_included(self, session: Session, path: Path, tree: TreeData) -> None:
        try:
            vanished = session.reload_included(path, tree)
        except Exception as exc:  # noqa: BLE001 - an invalid edit must not stop the run
            self.message.emit(f"tree not reloaded into the aquarium: {exc}")
            return
        self.reloads.extend(vanished)
        names = ", ".join(f"'{n}'" for n in vanished)
        self.message.emit(f"aquarium now runs the edited {path.name} in {names}")

    def _reload(self, session: Session, tree: TreeData) -> None:
        try:
            vanished = session.reload_tree(tree)
        except Exception as exc:  # noqa: BLE001 - an invalid edit must not stop the run
            self.message.emit(f"tree not reloaded into the aquarium: {exc}")
            return
        self.reloads.append(tree.name)
        note = f" ({len(vanished)} nodes removed)" if vanished else ""
        self.message.emit(f"aquarium now runs the edited '{tree.name}'{note}")
