"""The studio's arrangement at the two screen sizes designers use: nothing overlaps,
nothing is off-screen, the aquarium is a main pane, the steering table shows its rows,
and a bottom/side panel is one call. Geometry is read from the real widgets."""

from __future__ import annotations

from pathlib import Path

import pytest
from PySide6.QtCore import QPoint, QRect, QSettings
from PySide6.QtWidgets import QLabel, QWidget

from btstudio.ui.window_layout import LAYOUT_VERSION

SIZES = [(1280, 800), (1600, 1000)]


def _global_rect(widget: QWidget) -> QRect:
    return QRect(widget.mapToGlobal(QPoint(0, 0)), widget.size())


def _panes(window) -> dict[str, QWidget]:  # type: ignore[no-untyped-def]
    panes: dict[str, QWidget] = {
        "canvas": window.tabs,
        "aquarium": window.split.aquarium,
        "status": window.statusBar(),
        "menu": window.menuBar(),
    }
    for name, dock in window.docks.items():
        panes[name] = dock
    return {k: w for k, w in panes.items() if w.isVisible()}


@pytest.fixture
def sized(make_window, tree_file: Path, qtbot):  # type: ignore[no-untyped-def]
    def make(size: tuple[int, int]):  # type: ignore[no-untyped-def]
        window = make_window(show=False)
        window.place_aquarium(QLabel("aquarium"))
        window.open_file(tree_file)
        window.resize(*size)
        window.show()
        qtbot.waitExposed(window)
        qtbot.waitUntil(lambda: window.width() == size[0] and window.height() == size[1])
        return window

    return make


@pytest.mark.parametrize("size", SIZES)
def test_no_two_visible_panes_overlap_and_all_are_inside_the_window(sized, size) -> None:  # type: ignore[no-untyped-def]
    window = sized(size)
    panes = _panes(window)
    assert {"canvas", "aquarium", "status", "dock.palette", "dock.side", "dock.bottom"} <= set(
        panes
    )
    frame = _global_rect(window)
    rects = {name: _global_rect(w) for name, w in panes.items()}
    for name, rect in rects.items():
        assert frame.contains(rect), f"{name} {rect} leaves the window {frame}"
    names = sorted(rects)
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            assert not rects[a].intersects(rects[b]), f"{a} {rects[a]} overlaps {b} {rects[b]}"


@pytest.mark.parametrize("size", SIZES)
def test_the_aquarium_is_a_main_pane_and_the_steering_table_shows_eight_rows(sized, size) -> None:  # type: ignore[no-untyped-def]
    window = sized(size)
    central = window.centralWidget().width()
    assert window.split.aquarium.width() >= 0.4 * central
    assert window.tabs.width() >= 0.4 * central
    window.show_panel("steering")
    table = window.steering.table
    row_h = table.verticalHeader().defaultSectionSize()
    visible = table.viewport().height() // row_h
    assert visible >= 8, f"only {visible} rows of {row_h} px fit"


def test_minimum_size_fits_a_small_screen(make_window) -> None:  # type: ignore[no-untyped-def]
    window = make_window()
    window.place_aquarium(QLabel("aquarium"))
    hint = window.minimumSizeHint().expandedTo(window.minimumSize())
    assert hint.width() <= 1200 and hint.height() <= 720, hint


def test_bottom_strip_is_folded_until_problems_appear(window, qtbot) -> None:  # type: ignore[no-untyped-def]
    assert window.bottom.collapsed
    tab = window.tab()
    tab.select(["idle"])
    tab.add_node("Sequence")  # an empty Sequence is a problem
    tab.revalidate()
    assert not window.bottom.collapsed
    assert window.bottom.currentWidget() is window.problems
    qtbot.waitUntil(lambda: window.docks["dock.bottom"].height() > 150)


def test_a_click_on_the_open_tab_folds_the_strip_and_another_tab_opens_it(window) -> None:  # type: ignore[no-untyped-def]
    window.show_panel("history")
    assert not window.bottom.collapsed and window.bottom.currentWidget() is window.history
    bar = window.bottom.tabBar()
    window.bottom.tabBarClicked.emit(window.bottom.indexOf(window.history))
    assert window.bottom.collapsed
    assert window.bottom.height() <= bar.sizeHint().height() + 4
    window.bottom.tabBarClicked.emit(window.bottom.indexOf(window.problems))
    assert not window.bottom.collapsed and window.bottom.currentWidget() is window.problems


def test_adding_a_bottom_or_side_tab_is_one_call(window) -> None:  # type: ignore[no-untyped-def]
    log = window.add_bottom_tab(QLabel("log"), "Log", "log")
    fish = window.add_side_tab(QLabel("fish"), "Fish", "fish")
    assert window.bottom.indexOf(log) >= 0 and window.side.indexOf(fish) >= 0
    assert window.show_panel("log") and window.bottom.currentWidget() is log
    assert window.show_panel("fish") and window.side.currentWidget() is fish
    assert not window.show_panel("nothing")


def test_either_main_pane_is_maximised_with_one_key(window, qtbot) -> None:  # type: ignore[no-untyped-def]
    aquarium = QLabel("aquarium")
    window.place_aquarium(aquarium)
    window.action_map["maximise_aquarium"].trigger()
    assert aquarium.isVisible() and not window.tabs.isVisible()
    window.action_map["maximise_canvas"].trigger()
    assert window.tabs.isVisible() and not aquarium.isVisible()
    window.action_map["maximise_canvas"].trigger()  # again: both
    assert window.tabs.isVisible() and aquarium.isVisible()
    assert window.action_map["maximise_aquarium"].shortcut().toString() == "Ctrl+Shift+2"


def test_a_layout_saved_by_an_older_version_is_reset_not_restored(
    make_window, settings_path: Path
) -> None:  # type: ignore[no-untyped-def]
    old = QSettings(str(settings_path), QSettings.Format.IniFormat)
    first = make_window()
    first.docks["dock.palette"].hide()
    old.setValue("window/state", first.saveState())  # a state without a version mark
    old.setValue("window/layout_version", LAYOUT_VERSION - 1)
    old.sync()
    second = make_window()
    assert second.docks["dock.palette"].isVisible()
    assert second.docks["dock.side"].isVisible() and second.docks["dock.bottom"].isVisible()
    fresh = QSettings(str(settings_path), QSettings.Format.IniFormat)
    assert not fresh.contains("window/state")


def test_the_split_between_canvas_and_aquarium_is_remembered(make_window) -> None:  # type: ignore[no-untyped-def]
    first = make_window()
    first.place_aquarium(QLabel("aquarium"))
    total = sum(first.split.sizes())
    first.split.moveSplitter(total - 300, 1)  # as a drag of the handle does
    share = first.split.share
    assert abs(share - 300 / total) < 0.02
    first.close()
    second = make_window(show=False)
    second.place_aquarium(QLabel("aquarium"))
    second.show()
    assert abs(second.split.share - share) < 1e-3
    sizes = second.split.sizes()
    assert abs(sizes[1] / sum(sizes) - share) < 0.02


def test_a_notice_is_a_banner_inside_the_window_and_listed_until_resolved(window, qtbot) -> None:  # type: ignore[no-untyped-def]
    window.show_message("tree not reloaded into the aquarium: weights do not match")
    assert window.notices.isVisible()
    assert window.notices.banner_texts() == [
        "tree not reloaded into the aquarium: weights do not match"
    ]
    banner = _global_rect(window.notices)
    assert _global_rect(window).contains(banner)
    assert "tree not reloaded into the aquarium: weights do not match" in window.problems.messages()
    assert not window.bottom.collapsed and window.bottom.currentWidget() is window.problems
    window.notices.dismiss("reload")  # the banner goes, the problem row stays
    assert not window.notices.isVisible()
    assert window.problems.count() == 1
    window.show_message("aquarium now runs the edited 'sample'")
    assert window.problems.count() == 0


def test_a_failed_save_is_a_notice_not_a_modal_dialog(window, dialogs, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    target = tmp_path / "missing_dir" / "sub" / "x.yaml"
    (tmp_path / "missing_dir").write_text("a file where a folder should be")
    assert not window.save_tab(tab, target)
    assert dialogs.kinds() == []
    assert any(t.startswith("save failed") for t in window.notices.banner_texts())
    assert window.save_tab(tab, tmp_path / "ok.yaml")
    assert not any(m.startswith("save failed") for m in window.problems.messages())


def test_f_fits_only_while_the_canvas_has_focus(window) -> None:  # type: ignore[no-untyped-def]
    keys = [s.toString() for s in window.action_map["fit"].shortcuts()]
    assert "F" not in keys  # a window-wide F would clash with the aquarium's follow key
    fit_keys = [a for a in window.tabs.actions() if a.shortcut().toString() == "F"]
    assert len(fit_keys) == 1
