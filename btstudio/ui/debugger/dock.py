"""The debugger dock: Continue / Pause / Step node / Step tick, where the run stopped,
and the selected fish's timeline.

The dock drives the session's :class:`~btstudio.engine.session_debugger.SessionDebugger`
only through ``run_on_source`` (the aquarium's simulation thread when it has one), so a
debugger call never races a step; the view stops stepping while the debugger is paused
(``SessionSource.paused``). A poll timer asks for a fresh :class:`DebugSnapshot` on that
thread and shows it: when the run stops at a node, the tree's tab comes to the front
with that node selected, the fish it stopped for is selected, and the canvas colours the
statuses of this tick so far. Clicking a tick in the timeline shows that tick's statuses
on the canvas until *Live* is pressed.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from PySide6.QtCore import Qt, QTimer
from PySide6.QtGui import QAction, QKeySequence
from PySide6.QtWidgets import (
    QCheckBox,
    QHBoxLayout,
    QLabel,
    QScrollArea,
    QSplitter,
    QToolBar,
    QVBoxLayout,
    QWidget,
)

from btstudio.engine.session_debugger import PauseLocation, SessionDebugger
from btstudio.ui.debugger.breakpoint_list import BreakpointList
from btstudio.ui.debugger.snapshot import DebugSnapshot, take_snapshot
from btstudio.ui.debugger.timeline_view import TimelineView

POLL_MS = 120
TIMELINE_TICKS = 120
TIMELINE_MIN_HEIGHT = 150  # px: eight node rows stay readable in any layout


class DebuggerDock(QWidget):
    """Step-debugger controls and timeline for the session behind ``source``."""

    def __init__(
        self,
        window: Any,
        source: Any,
        run_on_source: Callable[[Callable[[], object]], None] | None = None,
        play: Callable[[], None] | None = None,
        select_in_view: Callable[[int], None] | None = None,
    ) -> None:
        super().__init__()
        self.studio = window
        self.source = source
        self._run = run_on_source or (lambda call: call())
        self._play = play
        self._select_in_view = select_in_view
        self.debugger = SessionDebugger.attach(source.session, TIMELINE_TICKS * 5)
        self.snapshot: DebugSnapshot | None = None
        self._incoming: DebugSnapshot | None = None
        self._shown_location: PauseLocation | None = None
        self.pinned: int | None = None  # timeline column shown on the canvas
        self._canvas_tree: str | None = None  # the tree whose cards show statuses
        self._build()
        self.timer = QTimer(self)
        self.timer.setInterval(POLL_MS)
        self.timer.timeout.connect(self.refresh)
        self.timer.start()

    # -- layout -------------------------------------------------------------------------
    def _action(self, text: str, tip: str, slot: Callable[[], None], key: str = "") -> QAction:
        action = QAction(text, self)
        action.setToolTip(f"{tip} ({key})" if key else tip)
        if key:
            action.setShortcut(QKeySequence(key))
            action.setShortcutContext(Qt.ShortcutContext.WindowShortcut)
        action.triggered.connect(slot)
        return action

    def _build(self) -> None:
        bar = QToolBar(self)
        self.continue_action = self._action("Continue", "Resume the run", self.resume, "F5")
        self.pause_action = self._action("Pause", "Hold the run after this step", self.pause)
        self.step_node_action = self._action(
            "Step node", "Advance one node event", self.step_node, "F11"
        )
        self.step_tick_action = self._action(
            "Step tick", "Finish this tick, stop after the next", self.step_tick, "F10"
        )
        for action in (
            self.continue_action,
            self.pause_action,
            self.step_node_action,
            self.step_tick_action,
        ):
            bar.addAction(action)
        self.break_box = QCheckBox("Break on Breakpoint nodes")
        self.break_box.setChecked(True)
        self.break_box.toggled.connect(self.set_break_on_breakpoints)
        self.location_label = QLabel("running")
        self.location_label.setTextInteractionFlags(Qt.TextInteractionFlag.TextSelectableByMouse)
        self.location_label.setWordWrap(True)
        self.timeline_label = QLabel("timeline")
        self.live_action = self._action(
            "Live", "Show the current tick on the canvas again", self.show_live
        )
        self.live_action.setEnabled(False)
        live_bar = QToolBar(self)
        live_bar.addAction(self.live_action)
        self.visited_box = QCheckBox("Visited nodes only")
        self.visited_box.setToolTip("Timeline rows only for the nodes the fish ran in these ticks")
        self.visited_box.toggled.connect(lambda _on: self._show_timeline())
        self.timeline = TimelineView()
        self.timeline.tickClicked.connect(self.show_tick)
        scroll = QScrollArea()
        scroll.setWidgetResizable(True)
        scroll.setWidget(self.timeline)
        scroll.setMinimumHeight(TIMELINE_MIN_HEIGHT)
        head = QHBoxLayout()
        head.addWidget(self.timeline_label, 1)
        head.addWidget(self.visited_box)
        head.addWidget(live_bar)
        left = QWidget()
        layout = QVBoxLayout(left)
        layout.setContentsMargins(4, 2, 4, 4)
        layout.addWidget(bar)
        layout.addWidget(self.break_box)
        layout.addWidget(self.location_label)
        layout.addLayout(head)
        layout.addWidget(scroll, 1)
        self.breakpoint_list = BreakpointList(self.studio)
        split = QSplitter(Qt.Orientation.Horizontal)
        split.addWidget(left)
        split.addWidget(self.breakpoint_list)
        split.setStretchFactor(0, 3)
        split.setStretchFactor(1, 1)
        outer = QVBoxLayout(self)
        outer.setContentsMargins(0, 0, 0, 0)
        outer.addWidget(split)

    # -- commands (run on the simulation's thread) ------------------------------------
    def resume(self) -> None:
        """Continue (F5): run on to the next pause; starts the aquarium if it was stopped."""
        self._run(self.debugger.resume)
        if self._play is not None:
            self._play()
        self.refresh()

    def pause(self) -> None:
        self._run(self.debugger.pause)
        self.refresh()

    def step_node(self) -> None:
        """Step node (F11): one event of a tree's tick."""
        self._run(self.debugger.step_node)
        self.refresh()

    def step_tick(self) -> None:
        """Step tick (F10): finish this step, run the next, hold at its end."""
        self._run(self.debugger.step_tick)
        self.refresh()

    def set_break_on_breakpoints(self, on: bool) -> None:
        self._run(lambda: self.debugger.set_break_on_breakpoints(on))

    # -- showing ----------------------------------------------------------------------
    def _fish(self) -> int | None:
        fish = getattr(self.studio, "selected_fish", None)
        return fish if isinstance(fish, int) else None

    def refresh(self) -> None:
        """Ask for a fresh snapshot (on the source thread) and show the newest one."""
        fish = self._fish()

        def take() -> None:
            loc = self.debugger.location
            chosen = fish
            if loc is not None and loc.fish and chosen not in loc.fish:
                chosen = loc.fish[0]  # show the fish the run stopped for
            self._incoming = take_snapshot(self.debugger, chosen, TIMELINE_TICKS)

        self._run(take)
        snap, self._incoming = self._incoming, None
        if snap is not None:
            self.show_snapshot(snap)

    def show_snapshot(self, snap: DebugSnapshot) -> None:
        self.snapshot = snap
        loc = snap.location
        if loc is None:
            self.location_label.setText(f"running · tick {snap.tick}")
        else:
            self.location_label.setText(f"<b>paused</b> · {loc.describe()}")
        for action in (self.continue_action,):
            action.setEnabled(snap.paused)
        self.pause_action.setEnabled(not snap.paused)
        if self.pinned is not None and self.pinned < len(snap.ticks):
            # a picked tick keeps its label until another tick (or Live) is chosen
            self.timeline_label.setText(self._pinned_text(snap, self.pinned))
        else:
            self.timeline_label.setText(
                "select a fish to see its timeline"
                if snap.fish is None
                else f"fish #{snap.fish} · {snap.tree} · last {len(snap.ticks)} ticks"
            )
        self._show_timeline()
        if loc is not None and loc.node_id is not None and loc != self._shown_location:
            self._jump_to(loc, snap)
        self._shown_location = loc
        if self.pinned is not None and self.pinned < len(snap.ticks):
            self._set_canvas(snap.tree, snap.tick_statuses(self.pinned))
        elif snap.fish is not None:  # live: the selected fish's statuses of this tick
            self._set_canvas(snap.tree, snap.statuses)
            self._follow_leaf(snap.tree, snap.statuses)
        elif self._canvas_tree is not None:
            self._set_canvas(None, {})

    def _show_timeline(self) -> None:
        """The snapshot's history: every node, or those visited in the kept ticks."""
        snap = self.snapshot
        if snap is None:
            return
        labels, history = snap.labels, snap.history
        if self.visited_box.isChecked() and history.size:
            rows = np.flatnonzero(history.any(axis=0))
            labels, history = tuple(labels[i] for i in rows), history[:, rows]
        self.timeline.set_data(labels, snap.ticks, history)

    def _tab_for(self, tree: str | None) -> Any:
        for tab in self.studio.all_tabs():
            if tab.doc.tree.name == tree:
                return tab
        return None

    def _jump_to(self, loc: PauseLocation, snap: DebugSnapshot) -> None:
        """Bring the stopped tree to the front, select the node and the fish."""
        show = getattr(self.studio, "show_panel", None)
        if callable(show):
            show("debugger")  # the bottom strip opens on the stopped run
        tab = self._tab_for(loc.tree)
        if tab is None:
            return
        self.studio.tabs.setCurrentWidget(tab)
        if snap.fish is not None and self._fish() != snap.fish:
            if self._select_in_view is not None:
                self._select_in_view(snap.fish)
            else:
                self.studio.select_fish(snap.fish)
        if loc.node_id in tab.doc:
            tab.select([loc.node_id], jump=True)

    def _set_canvas(self, tree: str | None, statuses: dict[str, str]) -> None:
        """Statuses on the tab of ``tree``; every other tab's cards are cleared."""
        self._canvas_tree = tree
        tab = self._tab_for(tree)
        for other in self.studio.all_tabs():
            if other is not tab and other.scene.statuses:
                other.set_statuses({})
        if tab is not None:
            tab.set_statuses({k: v for k, v in statuses.items() if tab.shows_node(k)})

    def _follow_leaf(self, tree: str | None, statuses: dict[str, str]) -> None:
        """View ▸ Keep Running Leaf in View: scroll the canvas to the running leaf."""
        action = getattr(self.studio, "action_map", {}).get("follow_running")
        tab = self._tab_for(tree)
        if action is not None and action.isChecked() and tab is not None:
            tab.show_running_leaf(statuses)

    def show_tick(self, column: int) -> None:
        """A timeline column was clicked: that tick's statuses go on the canvas."""
        snap = self.snapshot
        if snap is None or not 0 <= column < len(snap.ticks):
            return
        self.pinned = column
        self.live_action.setEnabled(True)
        self.timeline_label.setText(self._pinned_text(snap, column))
        self._set_canvas(snap.tree, snap.tick_statuses(column))

    @staticmethod
    def _pinned_text(snap: DebugSnapshot, column: int) -> str:
        return f"fish #{snap.fish} · tick {int(snap.ticks[column])} on the canvas"

    def show_live(self) -> None:
        """Stop showing a picked tick; the canvas follows the run again."""
        self.pinned = None
        self.timeline.picked = None
        self.timeline.update()
        self.live_action.setEnabled(False)
        snap = self.snapshot
        if snap is not None:
            self._set_canvas(snap.tree, snap.statuses)
