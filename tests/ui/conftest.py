"""Fixtures for the studio tests: a window with temporary settings, dialogs that answer.

Every modal dialog (QMessageBox, QFileDialog, QInputDialog) is patched: a test sets the
answer it wants in ``dialogs`` and the calls are recorded, so no test ever blocks.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pytest
from PySide6.QtCore import QSettings
from PySide6.QtWidgets import QFileDialog, QInputDialog, QMessageBox

from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import save_tree
from btstudio.ui import theme


@dataclass
class Dialogs:
    """Scripted answers of the patched dialogs and a log of what was asked."""

    question: list[QMessageBox.StandardButton] = field(default_factory=list)
    open_path: str = ""
    save_path: str = ""
    text: tuple[str, bool] = ("", False)
    shown: list[tuple[str, str, str]] = field(default_factory=list)

    def _question(self, _parent: Any, title: str, text: str, *args: Any) -> Any:
        self.shown.append(("question", title, text))
        if not self.question:
            raise AssertionError(f"unexpected question dialog: {title}: {text}")
        return self.question.pop(0)

    def _message(self, kind: str):  # type: ignore[no-untyped-def]
        def show(_parent: Any, title: str, text: str, *args: Any) -> Any:
            self.shown.append((kind, title, text))
            return QMessageBox.StandardButton.Ok

        return show

    def kinds(self) -> list[str]:
        return [k for k, _t, _x in self.shown]


@pytest.fixture
def dialogs(monkeypatch: pytest.MonkeyPatch) -> Dialogs:
    d = Dialogs()
    monkeypatch.setattr(QMessageBox, "question", d._question)
    for kind in ("critical", "warning", "information", "about"):
        monkeypatch.setattr(QMessageBox, kind, d._message(kind))
    monkeypatch.setattr(QFileDialog, "getOpenFileName", lambda *a, **k: (d.open_path, ""))
    monkeypatch.setattr(QFileDialog, "getSaveFileName", lambda *a, **k: (d.save_path, ""))
    monkeypatch.setattr(QInputDialog, "getText", lambda *a, **k: d.text)
    return d


@pytest.fixture
def settings_path(tmp_path: Path) -> Path:
    return tmp_path / "settings.ini"


@pytest.fixture
def make_window(qtbot, dialogs: Dialogs, settings_path: Path, tmp_path: Path):  # type: ignore[no-untyped-def]
    """Factory of main windows sharing one temporary settings file and recovery folder."""
    from btstudio.ui.main_window import MainWindow

    windows: list[MainWindow] = []

    def make(show: bool = True) -> MainWindow:
        from PySide6.QtWidgets import QApplication

        theme.apply_dark_palette(QApplication.instance())  # type: ignore[arg-type]
        settings = QSettings(str(settings_path), QSettings.Format.IniFormat)
        window = MainWindow(settings=settings, recovery_dir=tmp_path / "recovery")
        windows.append(window)
        if show:
            window.show()
            qtbot.waitExposed(window)
            window.activateWindow()
        return window

    yield make
    for window in windows:
        for tab in window.all_tabs():
            tab.stack.set_clean()
        window.autosave_timer.stop()
        window.close()
        window.deleteLater()


def sample_tree() -> TreeData:
    """A small tree with every kind of node and one steering profile."""
    root = NodeData(
        "root",
        "PrioritySelector",
        name="Root",
        children=[
            NodeData(
                "flee",
                "Sequence",
                children=[
                    NodeData("scared", "Mock", params={"statuses": ["FAILED"]}),
                    NodeData("run", "Mock", params={"statuses": ["RUNNING"]}),
                ],
            ),
            NodeData(
                "retry",
                "Retry",
                params={"attempts": 2},
                children=[
                    NodeData("try_it", "Mock", params={"statuses": ["FAILED", "SUCCESS"]}),
                ],
            ),
            NodeData("idle", "Mock", params={"statuses": ["RUNNING"]}),
        ],
    )
    return TreeData("sample", root, description="for the studio tests")


@pytest.fixture
def tree_file(tmp_path: Path) -> Path:
    path = tmp_path / "sample.yaml"
    save_tree(path, sample_tree())
    return path


@pytest.fixture
def window(make_window, tree_file: Path) -> Iterator[Any]:  # type: ignore[no-untyped-def]
    w = make_window()
    tab = w.open_file(tree_file)
    assert tab is not None
    yield w


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    """Delete the widgets pytest-qt closed with ``deleteLater`` before the interpreter
    exits: a panel still waiting for its deferred delete when PySide destroys the
    application crashes in ``QWindowContainer`` (the GL window's wrapper, owned by
    Python, is gone first), so running only a studio test module ended in SIGSEGV."""
    from PySide6.QtCore import QCoreApplication, QEvent

    if QCoreApplication.instance() is not None:
        QCoreApplication.sendPostedEvents(None, QEvent.Type.DeferredDelete)
