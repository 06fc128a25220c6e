"""``btstudio studio``: opens the given trees; missing files are a one-line error."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.cli.main import main


def test_missing_tree_is_a_located_one_line_error(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    missing = tmp_path / "nope.yaml"
    assert main(["studio", str(missing)]) == 1
    err = capsys.readouterr().err
    assert err == f"{missing}:0:0: no such file\n"


def test_no_display_is_a_one_line_error(monkeypatch: pytest.MonkeyPatch, capsys) -> None:  # type: ignore[no-untyped-def]
    for name in ("DISPLAY", "WAYLAND_DISPLAY", "QT_QPA_PLATFORM"):
        monkeypatch.delenv(name, raising=False)
    monkeypatch.setattr("sys.platform", "linux")
    assert main(["studio"]) == 1
    err = capsys.readouterr().err
    assert err.startswith("btstudio: no display to open the studio on") and err.count("\n") == 1


def test_studio_runs_the_window_with_the_trees(tree_file, monkeypatch: pytest.MonkeyPatch) -> None:
    import btstudio.ui.app as app

    seen: list[tuple[list[str], str | None]] = []

    def fake_run(paths: list[Path], recording: str | None = None) -> int:
        seen.append(([str(p) for p in paths], recording))
        return 0

    monkeypatch.setattr(app, "run_studio", fake_run)
    assert main(["studio", str(tree_file)]) == 0
    assert seen == [([str(tree_file)], None)]
    rec = tree_file.parent / "run.btrec"
    rec.write_bytes(b"PK")
    assert main(["studio", str(tree_file), "--recording", str(rec)]) == 0
    assert seen[-1] == ([str(tree_file)], str(rec))
    assert main(["studio", "--recording", str(tree_file.parent / "none.btrec")]) == 1


def test_build_window_falls_back_to_a_new_document(make_window, monkeypatch, tmp_path) -> None:  # type: ignore[no-untyped-def]
    import btstudio.ui.app as app

    monkeypatch.setattr(app, "find_trees_dir", lambda: tmp_path / "no_trees")
    monkeypatch.setattr(app, "MainWindow", lambda: make_window(show=False))
    window = app.build_window([], with_aquarium=False)
    assert window.tabs.count() == 1 and window.tab().doc.root.type == "PrioritySelector"
    assert window.current_document() is window.tab().doc


def test_tree_page_edits_name_and_description(window) -> None:  # type: ignore[no-untyped-def]
    from PySide6.QtCore import Qt
    from PySide6.QtTest import QTest

    tab = window.tab()
    tab.select([])
    inspector = window.inspector
    inspector.tree_name.setFocus()
    inspector.tree_name.selectAll()
    QTest.keyClicks(inspector.tree_name, "renamed")
    QTest.keyClick(inspector.tree_name, Qt.Key.Key_Return)
    assert tab.doc.tree.name == "renamed"
    from PySide6.QtCore import QEvent
    from PySide6.QtGui import QFocusEvent
    from PySide6.QtWidgets import QApplication

    inspector.tree_description.setPlainText("new words")
    QApplication.sendEvent(inspector.tree_description, QFocusEvent(QEvent.Type.FocusOut))
    assert tab.doc.tree.description == "new words"
    tab.undo()
    assert tab.doc.tree.description == "for the studio tests"
