"""File handling of the main window: open, save, close prompts, recovery, recent files.

A mixin of :class:`~btstudio.ui.main_window.MainWindow`, kept apart so each module
stays one concept. Dialogs go through QMessageBox / QFileDialog static calls, which the
tests patch so that no modal dialog ever blocks a run.
"""

from __future__ import annotations

import contextlib
import os
import re
import time
from pathlib import Path
from typing import TYPE_CHECKING

from PySide6.QtWidgets import QFileDialog, QMainWindow, QMessageBox

from btstudio.doc.commands import SetMeta
from btstudio.doc.document import TreeDocument
from btstudio.doc.edits import unique_ids
from btstudio.doc.recovery import RecoveryStore
from btstudio.doc.tree_file import read_located_tree, read_tree
from btstudio.ui.editor_tab import EditorTab
from btstudio.yamlio import LoadError, loads_located
from btstudio.yamlio.atomic import remove_orphans

if TYPE_CHECKING:
    from PySide6.QtCore import QSettings, QTimer
    from PySide6.QtWidgets import QMenu, QTabWidget

    from btstudio.registry import Registry

MAX_RECENT = 10
GENERATED_NAME = re.compile(r"untitled(_\d+)?")  # what New Tree names a tree
AUTOSAVE_RETRY_MS = 5_000  # while autosave fails, it is retried this often
AUTOSAVE_NOTICE = "autosave"


class WindowFiles(QMainWindow):
    """Open/save/close/recovery/recent-file behaviour of the studio window."""

    registry: Registry
    settings: QSettings
    recovery: RecoveryStore
    tabs: QTabWidget
    recent_menu: QMenu
    last_load_errors: list[str]
    autosave_timer: QTimer
    autosave_ms: int
    _recovery_written: dict[int, str]  # id(tab) -> the recovery key last written for it

    # provided by MainWindow
    def tab(self, index: int | None = None) -> EditorTab | None:
        raise NotImplementedError

    def all_tabs(self) -> list[EditorTab]:
        raise NotImplementedError

    def add_document(self, doc: TreeDocument) -> EditorTab:
        raise NotImplementedError

    def show_message(self, text: str) -> None:
        raise NotImplementedError

    def notify(self, key: str, text: str, level: str = "error") -> None:
        raise NotImplementedError

    def resolve(self, key: str) -> None:
        raise NotImplementedError

    def _tab_state(self, tab: EditorTab) -> None:
        raise NotImplementedError

    # ------------------------------------------------------------------ files
    def new_document(self) -> EditorTab:
        taken = {t.doc.tree.name for t in self.all_tabs()}
        name, n = "untitled", 1
        while name in taken:
            n += 1
            name = f"untitled_{n}"
        return self.add_document(TreeDocument.new(self.registry, name))

    def open_file(self, path: str | Path) -> EditorTab | None:
        """Open a tree file in a tab (or switch to it).

        A file that does not load opens nothing and its located errors are shown. When
        the file could still be read as a tree (e.g. a work-in-progress save with an
        empty sequence), the designer may choose to open it anyway and fix it.
        """
        path = Path(path)
        for tab in self.all_tabs():
            if tab.doc.path is not None and tab.doc.path.resolve() == path.resolve():
                self.tabs.setCurrentWidget(tab)
                return tab
        tree, problems = read_tree(path, self.registry)
        if problems or tree is None:
            self.last_load_errors = [str(p) for p in problems] or [f"{path}:1:1: not a tree"]
            self.show_message(f"could not open {path.name}: {len(problems)} problem(s)")
            listing = "\n".join(self.last_load_errors[:30])
            if tree is None:
                QMessageBox.critical(
                    self, f"Cannot open {path.name}", f"{path.name} was not opened:\n\n{listing}"
                )
                return None
            answer = QMessageBox.question(
                self,
                f"Cannot open {path.name}",
                f"{path.name} has problems:\n\n{listing}\n\nOpen it anyway to fix them?",
                QMessageBox.StandardButton.Open | QMessageBox.StandardButton.Cancel,
                QMessageBox.StandardButton.Cancel,
            )
            if answer != QMessageBox.StandardButton.Open:
                return None
        self.last_load_errors = []
        self._add_recent(path)
        tree, renames = unique_ids(tree)  # one card per node, none on top of another
        tab = self.add_document(TreeDocument(tree, self.registry, path))
        if renames:
            listing = ", ".join(f"'{a}' → '{b}'" for a, b in renames)
            self.notify(
                f"duplicates:{path}",
                f"{path.name} repeats node ids; the repeats were renamed ({listing}) and "
                "are not saved until you save",
                "warning",
            )
            tab.stack.set_dirty()
            self._tab_state(tab)
        return tab

    def open_dialog(self) -> None:
        start = str(self._recent()[0].parent) if self._recent() else str(Path.cwd())
        path, _ = QFileDialog.getOpenFileName(self, "Open tree", start, "Tree files (*.yaml)")
        if path:
            self.open_file(path)

    def save_tab(self, tab: EditorTab, path: str | Path | None = None) -> bool:
        if path is None and tab.doc.path is None:
            return self.save_as_dialog(tab)
        key = f"save:{id(tab)}"
        try:
            saved = tab.save(path)
        except OSError as exc:
            # non-modal: the banner and the Problems row stay until a save succeeds
            self.notify(key, f"save failed — {tab.title} is not saved: {exc}")
            return False
        self.resolve(key)
        if tab.doc.path is not None:
            self.resolve(f"duplicates:{tab.doc.path}")  # the renamed ids are in the file now
        self._discard_recovery(tab)
        self._add_recent(saved)
        self.show_message(f"saved {saved}")
        self._tab_state(tab)
        return True

    def save_current(self) -> bool:
        tab = self.tab()
        return self.save_tab(tab) if tab is not None else False

    def save_as_dialog(self, tab: EditorTab | None = None) -> bool:
        tab = tab or self.tab()
        if tab is None:
            return False
        start = str(tab.doc.path or Path.cwd() / f"{tab.doc.tree.name}.yaml")
        path, _ = QFileDialog.getSaveFileName(self, "Save tree as", start, "Tree files (*.yaml)")
        if not path:
            return False
        self._name_from_file(tab, Path(path))
        return self.save_tab(tab, path)  # drops the recovery entry under the old name

    @staticmethod
    def _name_from_file(tab: EditorTab, path: Path) -> None:
        """Save As names the tree after the new file, unless the designer named it:
        a generated name (``untitled``, ``untitled_2``) or the old file's stem follows."""
        name = tab.doc.tree.name
        old_stem = tab.doc.path.stem if tab.doc.path is not None else None
        if name != path.stem and (GENERATED_NAME.fullmatch(name) or name == old_stem):
            tab.push(SetMeta("name", path.stem))

    # ------------------------------------------------------------------ closing
    def confirm_close(self, tab: EditorTab) -> bool:
        """Ask about unsaved changes; True when the tab may close."""
        if not tab.dirty:
            return True
        self.tabs.setCurrentWidget(tab)
        answer = QMessageBox.question(
            self,
            "Unsaved changes",
            f"Save the changes to {tab.title} before closing?",
            QMessageBox.StandardButton.Save
            | QMessageBox.StandardButton.Discard
            | QMessageBox.StandardButton.Cancel,
            QMessageBox.StandardButton.Save,
        )
        if answer == QMessageBox.StandardButton.Save:
            return self.save_tab(tab)
        return answer == QMessageBox.StandardButton.Discard

    def close_tab(self, index: int) -> bool:
        tab = self.tab(index)
        if tab is None or not self.confirm_close(tab):
            return False
        self._discard_recovery(tab)
        self.tabs.removeTab(self.tabs.indexOf(tab))
        tab.close_document()
        tab.deleteLater()
        return True

    def close_current_tab(self) -> bool:
        return self.close_tab(self.tabs.currentIndex()) if self.tab() else False

    # ------------------------------------------------------------------ recovery
    def _recovery_key(self, tab: EditorTab) -> str:
        """The file's key, or for an untitled tree one that its name does not change
        (renaming it must not leave the old entry behind), unique to this process."""
        return RecoveryStore.key_for(tab.doc.path, f"{os.getpid()}:{id(tab.doc)}")

    def _discard_recovery(self, tab: EditorTab) -> None:
        """Drop the tab's recovery entry, under its current key and the last written."""
        keys = {self._recovery_key(tab)}
        written = self._recovery_written.pop(id(tab), None)
        if written is not None:
            keys.add(written)
        for key in keys:
            self._forget(key)

    def _forget(self, key: str) -> None:
        # a read-only recovery folder: the entry stays stale, the next start asks
        with contextlib.suppress(OSError):
            self.recovery.discard(key)

    def autosave(self) -> int:
        """Write every unsaved tab to its recovery file; returns how many were written.

        Runs from a timer, so nothing may escape: a failure (disk full, read-only or
        missing recovery folder) raises the standing "autosave" notice (banner + Problems
        row, non-modal), the next attempt comes after :data:`AUTOSAVE_RETRY_MS`, and the
        first autosave that works again clears the notice and the normal pace returns.
        A tab whose key changed (Save As, a new name) loses its old entry.
        """
        written = 0
        failures: list[str] = []
        for tab in self.all_tabs():
            key = self._recovery_key(tab)
            before = self._recovery_written.get(id(tab))
            if before is not None and before != key:
                self._forget(before)
                del self._recovery_written[id(tab)]
            if not tab.dirty:
                self._forget(key)
                self._recovery_written.pop(id(tab), None)
                continue
            try:
                self.recovery.write(key, tab.doc.path, tab.title, tab.text())
            except (OSError, ValueError) as exc:
                failures.append(f"{tab.title}: {_reason(exc)}")
                continue
            self._recovery_written[id(tab)] = key
            written += 1
        self._autosave_outcome(failures)
        return written

    def _autosave_outcome(self, failures: list[str]) -> None:
        if not failures:
            self.resolve(AUTOSAVE_NOTICE)
            if self.autosave_timer.interval() != self.autosave_ms:
                self.autosave_timer.setInterval(self.autosave_ms)
            return
        retry = min(AUTOSAVE_RETRY_MS, self.autosave_ms)
        self.notify(
            AUTOSAVE_NOTICE,
            f"autosave failed — unsaved changes are not backed up in {self.recovery.folder} "
            f"({'; '.join(failures)}); retrying every {retry / 1000:g} s",
        )
        self.autosave_timer.setInterval(retry)

    def sweep_orphans(self) -> int:
        """Remove temporary files that killed saves left (ours, older than this
        process) in the recovery folder and the folders of the recent files."""
        folders = {self.recovery.folder, *(p.parent for p in self._recent())}
        return sum(remove_orphans(folder) for folder in sorted(folders))

    def offer_recovery(self) -> list[EditorTab]:
        """Offer back what a crash left in the recovery folder; opens what is accepted
        (at start: the litter of killed saves is swept first)."""
        self.sweep_orphans()
        opened = []
        for entry in self.recovery.entries():
            when = time.strftime("%Y-%m-%d %H:%M", time.localtime(entry.saved_at))
            answer = QMessageBox.question(
                self,
                "Recover unsaved work",
                f"btstudio closed with unsaved changes to {entry.title} (autosaved {when}).\n"
                "Recover them?",
                QMessageBox.StandardButton.Yes | QMessageBox.StandardButton.No,
                QMessageBox.StandardButton.Yes,
            )
            if answer != QMessageBox.StandardButton.Yes:
                self._forget(entry.key)
                continue
            try:
                located = loads_located(entry.text(), str(entry.text_path))
            except LoadError as exc:
                QMessageBox.critical(self, "Recovery failed", "\n".join(exc.lines()))
                self._forget(entry.key)
                continue
            tree, _problems = read_located_tree(located, self.registry)  # shown live
            if tree is None:
                QMessageBox.critical(self, "Recovery failed", f"{entry.title}: not a tree")
                self._forget(entry.key)
                continue
            tab = self.add_document(TreeDocument(tree, self.registry, entry.original))
            tab.stack.set_dirty()
            self._forget(entry.key)
            self.autosave()
            opened.append(tab)
        return opened

    # ------------------------------------------------------------------ recent files
    def _recent(self) -> list[Path]:
        value = self.settings.value("files/recent", [])
        items = (
            [value]
            if isinstance(value, str)
            else list(value or [])
            if isinstance(value, list | tuple)
            else []
        )
        return [Path(p) for p in items if p]

    def _add_recent(self, path: Path) -> None:
        items = [str(path.resolve())] + [
            str(p) for p in self._recent() if str(p) != str(path.resolve())
        ]
        self.settings.setValue("files/recent", items[:MAX_RECENT])
        self._refresh_recent()

    def recent_files(self) -> list[Path]:
        return self._recent()

    def _refresh_recent(self) -> None:
        if not hasattr(self, "recent_menu"):
            return
        self.recent_menu.clear()
        for path in self._recent():
            action = self.recent_menu.addAction(path.name)
            action.setToolTip(str(path))
            action.triggered.connect(lambda _c=False, p=path: self.open_file(p))
        self.recent_menu.setEnabled(bool(self._recent()))


def _reason(exc: BaseException) -> str:
    """Why a write failed, briefly: an OSError's reason ("Read-only file system"; the
    notice names the folder), else the message."""
    if isinstance(exc, OSError) and exc.strerror:
        return exc.strerror
    return str(exc)
