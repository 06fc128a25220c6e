"""The undo/redo stack of one document, with a clean (saved) mark.

``push`` runs a command and records it; a command whose ``merge`` absorbs the next one
(same ``merge_key``) makes one undo step of a whole gesture. The stack reports its
state to listeners (undo/redo texts for menus, the unsaved mark for titles).
"""

from __future__ import annotations

from collections.abc import Callable

from btstudio.doc import events as ev
from btstudio.doc.commands import Command
from btstudio.doc.document import TreeDocument


class CommandStack:
    """Done commands (undoable) and undone ones (redoable) of ``doc``."""

    def __init__(self, doc: TreeDocument, limit: int = 500):
        self.doc = doc
        self.limit = limit
        self._done: list[Command] = []
        self._undone: list[Command] = []
        self._clean: int | None = 0
        self._listeners: list[Callable[[], None]] = []
        self._was_clean = True

    def on_change(self, listener: Callable[[], None]) -> None:
        self._listeners.append(listener)

    def _notify(self) -> None:
        clean = self.is_clean
        if clean != self._was_clean:
            self._was_clean = clean
            self.doc.events.emit(ev.CleanChanged(clean))
        for listener in list(self._listeners):
            listener()

    # ------------------------------------------------------------------ state
    @property
    def is_clean(self) -> bool:
        return self._clean == len(self._done)

    def set_clean(self) -> None:
        """Mark the current state as saved."""
        self._clean = len(self._done)
        self._notify()

    def set_dirty(self) -> None:
        """Mark the document as unsaved regardless of history (e.g. a recovered file)."""
        self._clean = None
        self._notify()

    def can_undo(self) -> bool:
        return bool(self._done)

    def can_redo(self) -> bool:
        return bool(self._undone)

    def undo_text(self) -> str:
        return self._done[-1].text if self._done else ""

    def redo_text(self) -> str:
        return self._undone[-1].text if self._undone else ""

    def __len__(self) -> int:
        return len(self._done)

    # ------------------------------------------------------------------ actions
    def push(self, command: Command) -> Command:
        """Do ``command`` and record it (merged into the previous one when it allows)."""
        command.do(self.doc)
        self._undone.clear()
        top = self._done[-1] if self._done else None
        if (
            top is not None
            and command.merge_key is not None
            and self._clean != len(self._done)
            and top.merge(command)
        ):
            self._notify()
            return top
        self._done.append(command)
        if len(self._done) > self.limit:
            self._done.pop(0)
            if self._clean is not None:
                self._clean = self._clean - 1 if self._clean > 0 else None
        self._notify()
        return command

    def undo(self) -> None:
        if not self._done:
            return
        command = self._done.pop()
        command.undo(self.doc)
        self._undone.append(command)
        self._notify()

    def redo(self) -> None:
        if not self._undone:
            return
        command = self._undone.pop()
        command.do(self.doc)
        self._done.append(command)
        self._notify()

    def history(self) -> list[str]:
        """Texts of every step, oldest first: the done ones, then the undone ones."""
        return [c.text for c in self._done] + [c.text for c in reversed(self._undone)]

    @property
    def position(self) -> int:
        """How many steps of :meth:`history` are currently done."""
        return len(self._done)

    def goto(self, position: int) -> None:
        """Undo or redo until exactly ``position`` steps are done (history panel clicks)."""
        position = max(0, min(position, len(self._done) + len(self._undone)))
        while len(self._done) > position:
            self.undo()
        while len(self._done) < position:
            self.redo()

    def end_merge(self) -> None:
        """Close the current gesture: the next command never merges into the top one."""
        if self._done:
            self._done[-1].merge_key = None
