"""Time travel in the studio: the always-on recording of the aquarium's session, the
"Time travel" scrubber tab, the "Log" tab, the "Fish" inspector tab, Shift+F10 /
Shift+F11, and
File > Save Recording.

:func:`install` wires them into the main window for the session the aquarium panel runs.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import QFileDialog, QMenu

from btstudio.ui.timetravel.controller import TimeTravel, TravelState
from btstudio.ui.timetravel.fish_inspector import FishInspector
from btstudio.ui.timetravel.log_panel import LogPanel
from btstudio.ui.timetravel.population import PopulationView
from btstudio.ui.timetravel.scrubber import Scrubber, TimeTravelPanel


def _menu(window: Any, title: str) -> QMenu | None:
    for action in window.menuBar().actions():
        menu = action.menu()
        if isinstance(menu, QMenu) and action.text().replace("&", "") == title:
            return menu
    return None


def _action(window: Any, text: str, key: str, slot: Any) -> QAction:
    action = QAction(text, window)
    if key:
        action.setShortcut(QKeySequence(key))
    action.triggered.connect(slot)
    window.addAction(action)
    return action


def save_recording(window: Any, travel: TimeTravel, path: str | None = None) -> bool:
    """File > Save Recording: the current timeline from tick 0 as a ``.btrec``."""
    if path is None:
        path, _ = QFileDialog.getSaveFileName(
            window, "Save Recording", str(Path.cwd() / "session.btrec"), "Recordings (*.btrec)"
        )
        if not path:
            return False
    try:
        rec = travel.recording()
        if rec is None:
            window.show_message("nothing recorded yet")
            return False
        rec.save(path)
    except (OSError, ValueError) as exc:
        window.show_message(f"cannot save the recording: {exc}")
        return False
    window.show_message(f"recording saved: {path} ({rec.ticks} ticks)")
    return True


def open_recording(
    window: Any, travel: TimeTravel, path: str | None = None, at_tick: int | None = None
) -> bool:
    """File > Open Recording: the aquarium shows the recorded run from its start — or
    from ``at_tick``, else the recording's ``focus`` (e.g. the tick a scenario failed);
    the scrubber covers all of it. The recording stays as it was: editing a tree or
    dropping food while rewound forks a new timeline."""
    from btstudio.engine.recording import load_recording
    from btstudio.engine.snapshot_file import SnapshotError
    from btstudio.engine.time_machine import TimeMachine
    from btstudio.yamlio import LoadError

    if path is None:
        path, _ = QFileDialog.getOpenFileName(
            window, "Open Recording", str(Path.cwd()), "Recordings (*.btrec)"
        )
        if not path:
            return False
    try:
        recording = load_recording(path)
        machine = TimeMachine.of_recording(recording, path)
    except LoadError as exc:
        window.show_message(exc.lines()[0])
        return False
    except (SnapshotError, KeyError, ValueError) as exc:
        window.show_message(f"{path}: cannot replay this recording: {exc}")
        return False
    done: list[bool] = []

    def swap() -> None:
        source = travel.source
        old = travel.machine
        if old is not None:
            old.close()
        source.__init__(machine.session)  # the aquarium's source now shows the recording
        dock = getattr(window, "debugger_dock", None)
        if dock is not None:
            from btstudio.engine.session_debugger import SessionDebugger

            dock.debugger = SessionDebugger.attach(machine.session, dock.debugger.timeline_ticks)
            dock.debugger.pause()
        travel.machine = machine
        done.append(True)

    travel.run_now(swap)
    if not done:
        return False
    focus = recording.focus_tick if at_tick is None else at_tick
    if focus is not None:
        travel.seek(focus)
        note = f" — {recording.focus_note}" if recording.focus_note and at_tick is None else ""
        window.show_message(f"recording opened at tick {focus}: {path}{note}")
    else:
        window.show_message(f"recording opened: {path} ({machine.branch.head} ticks)")
    return True


def install(window: Any, panel: Any) -> TimeTravel | None:
    """Record the aquarium panel's session; add the Time travel and Fish tabs and the
    commands. ``None`` when the aquarium runs no engine session."""
    source = panel.view.source
    if getattr(source, "session", None) is None:
        return None
    from btstudio.engine.replay import read_sources

    try:
        aquarium, tree = getattr(source, "input_files", (None, None))
        sources = read_sources(aquarium, tree_path=tree)  # the files this session runs
    except Exception:  # noqa: BLE001 - unreadable project files: record without saving
        sources = None
    travel = TimeTravel(window, source, panel.view.run_on_source, panel.view.play, sources)
    timeline = TimeTravelPanel(travel)
    inspector = FishInspector(travel)
    log = LogPanel(window, travel)
    window.add_bottom_tab(timeline, "Time travel", "timetravel")
    window.add_bottom_tab(log, "Log", "log")
    window.add_side_tab(inspector, "Fish", "fish")
    window.time_travel = travel
    window.time_travel_panel = timeline
    window.fish_inspector = inspector
    window.log_panel = log

    def choose(fish: int) -> None:
        window.select_fish(fish)
        view = getattr(getattr(window, "aquarium_panel", None), "view", None)
        if view is not None and hasattr(view, "select"):
            view.select(fish)

    population = PopulationView(window, choose)
    window.population_view = population

    def set_population(on: bool) -> None:
        population.set_enabled(on)
        travel.population_tree = population.tree_name() if on else None
        timeline.population_box.setChecked(on)
        toggle.setChecked(on)
        travel.refresh()

    def on_state(state: TravelState) -> None:
        if population.enabled:
            travel.population_tree = population.tree_name()
            population.show(state.population)

    travel.changed.connect(on_state)
    timeline.population_box.toggled.connect(set_population)
    toggle = _action(window, "&Population View", "", lambda: None)
    toggle.setCheckable(True)
    toggle.toggled.connect(set_population)
    view_menu = _menu(window, "View")
    if view_menu is not None:
        view_menu.addSeparator()
        view_menu.addAction(toggle)
    window.action_map["population_view"] = toggle
    _action(window, "Step Back Tick", "Shift+F10", travel.step_back)
    _action(window, "Step Back Event", "Shift+F11", travel.step_back_event)
    menu = _menu(window, "File")
    save = _action(window, "Save &Recording…", "", lambda: save_recording(window, travel))
    if menu is not None:
        actions = menu.actions()
        if len(actions) > 2:
            menu.insertAction(actions[-2], save)  # before Close Tab / Quit
        else:
            menu.addAction(save)
    window.action_map["save_recording"] = save
    opener = _action(window, "Open Re&cording…", "", lambda: open_recording(window, travel))
    if menu is not None:
        menu.insertAction(save, opener)
    window.action_map["open_recording"] = opener
    return travel


__all__ = [
    "FishInspector",
    "LogPanel",
    "Scrubber",
    "TimeTravel",
    "TimeTravelPanel",
    "TravelState",
    "install",
]
