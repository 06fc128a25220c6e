"""The time-travel panel: a scrubber over the whole recorded range, and its commands.

:class:`Scrubber` draws the seekable range of the current branch (first .. head ticks),
a handle at the tick shown, user events (orange ticks) and tree edits (blue) on it;
clicking or dragging asks to show that tick. :class:`TimeTravelPanel` adds Step back
(Shift+F10), Step back event (Shift+F11), Replay from here, Live, the branches (a fork
is made by editing the tree or dropping food while rewound) and Discard branch.
"""

from __future__ import annotations

from typing import Any

from PySide6.QtCore import QRectF, Qt, Signal
from PySide6.QtGui import QColor, QMouseEvent, QPainter, QPaintEvent, QPen
from PySide6.QtWidgets import (
    QCheckBox,
    QComboBox,
    QHBoxLayout,
    QLabel,
    QPushButton,
    QSizePolicy,
    QVBoxLayout,
    QWidget,
)

from btstudio.ui.timetravel.controller import TimeTravel, TravelState

EVENT_COLOUR = QColor("#e8a33d")
RELOAD_COLOUR = QColor("#4aa3df")
HANDLE_COLOUR = QColor("#f0f0f0")
RANGE_COLOUR = QColor("#3b6e4f")
TRACK_COLOUR = QColor("#2a2d33")


class Scrubber(QWidget):
    """A horizontal tick range with a draggable handle (see the module docstring)."""

    seekRequested = Signal(int)

    def __init__(self) -> None:
        super().__init__()
        self.setObjectName("timetravel.scrubber")
        self.setMinimumHeight(34)
        self.setSizePolicy(QSizePolicy.Policy.Expanding, QSizePolicy.Policy.Fixed)
        self.setMouseTracking(False)
        self.first = 0
        self.head = 0
        self.tick = 0
        self.start = 0  # where the current branch forked (0: the main one)
        self.events: list[int] = []
        self.reloads: list[int] = []

    def set_state(self, state: TravelState) -> None:
        self.first, self.head, self.tick = state.first, state.head, state.tick
        self.start = state.branches[state.current][1] if state.branches else 0
        self.events, self.reloads = state.event_ticks, state.reload_ticks
        self.update()

    def _span(self) -> tuple[float, float]:
        return 8.0, max(9.0, float(self.width() - 8))

    def x_of(self, tick: int) -> float:
        left, right = self._span()
        if self.head <= 0:
            return left
        return left + (right - left) * tick / self.head

    def tick_at(self, x: float) -> int:
        left, right = self._span()
        share = (x - left) / max(1.0, right - left)
        return int(round(max(0.0, min(1.0, share)) * self.head))

    def paintEvent(self, event: QPaintEvent) -> None:
        p = QPainter(self)
        p.setRenderHint(QPainter.RenderHint.Antialiasing)
        h = self.height()
        left, right = self._span()
        p.fillRect(QRectF(left, h / 2 - 4, right - left, 8), TRACK_COLOUR)
        x0, x1 = self.x_of(self.first), self.x_of(self.head)
        p.fillRect(QRectF(x0, h / 2 - 4, max(1.0, x1 - x0), 8), RANGE_COLOUR)
        if self.start > 0:
            p.setPen(QPen(QColor("#c678dd"), 2))
            xs = self.x_of(self.start)
            p.drawLine(int(xs), 2, int(xs), h - 2)
        for ticks, colour in ((self.events, EVENT_COLOUR), (self.reloads, RELOAD_COLOUR)):
            p.setPen(QPen(colour, 2))
            for t in ticks:
                x = int(self.x_of(t))
                p.drawLine(x, int(h / 2 - 9), x, int(h / 2 - 5))
        xh = self.x_of(self.tick)
        p.setPen(QPen(HANDLE_COLOUR, 1))
        p.setBrush(HANDLE_COLOUR)
        p.drawRoundedRect(QRectF(xh - 3, h / 2 - 10, 6, 20), 2, 2)
        p.end()

    def mousePressEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.LeftButton:
            self._drag(event)

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if event.buttons() & Qt.MouseButton.LeftButton:
            self._drag(event)

    def _drag(self, event: QMouseEvent) -> None:
        tick = max(self.first, self.tick_at(event.position().x()))
        if tick != self.tick:
            self.tick = tick
            self.update()
            self.seekRequested.emit(tick)


class TimeTravelPanel(QWidget):
    """The bottom-strip "Time travel" tab (see the module docstring)."""

    def __init__(self, travel: TimeTravel) -> None:
        super().__init__()
        self.setObjectName("timetravel.panel")
        self.travel = travel
        self.scrubber = Scrubber()
        self.scrubber.seekRequested.connect(travel.seek)
        self.label = QLabel("recording…")
        self.label.setObjectName("timetravel.label")
        self.back = self._button("◀ Tick", "Step back one tick (Shift+F10)", travel.step_back)
        self.back_event = self._button(
            "◀ Event", "Step back one node event (Shift+F11)", travel.step_back_event
        )
        self.replay = self._button(
            "▶ Replay from here",
            "Continue the recorded run from this tick",
            travel.replay_from_here,
        )
        self.live = self._button("Live ▶▶", "Jump to the newest recorded tick", travel.live)
        self.branches = QComboBox()
        self.branches.setObjectName("timetravel.branches")
        self.branches.setToolTip("Timelines: editing the tree while rewound forks a new one")
        self.branches.activated.connect(travel.switch)
        self.discard = self._button(
            "Discard", "Forget the selected timeline (not the current one)", self._discard
        )
        self.population_box = QCheckBox("Population view")
        self.population_box.setToolTip("On every card: how many fish are in that node this tick")
        row = QHBoxLayout()
        for w in (self.back, self.back_event, self.replay, self.live):
            row.addWidget(w)
        row.addSpacing(12)
        row.addWidget(QLabel("Timeline:"))
        row.addWidget(self.branches, 1)
        row.addWidget(self.discard)
        row.addWidget(self.population_box)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(6, 4, 6, 4)
        layout.addLayout(row)
        layout.addWidget(self.scrubber)
        layout.addWidget(self.label)
        layout.addStretch(1)
        self._discard_index: int | None = None
        travel.changed.connect(self.show_state)

    def _button(self, text: str, tip: str, slot: Any) -> QPushButton:
        button = QPushButton(text)
        button.setToolTip(tip)
        button.clicked.connect(slot)
        return button

    def _discard(self) -> None:
        index = self.branches.currentIndex()
        state = self.travel.state
        if state is not None and index != state.current:
            self.travel.discard(index)

    def show_state(self, state: TravelState) -> None:
        self.scrubber.set_state(state)
        names = [
            f"{label} · ticks {start}–{head}" + (" (shown)" if i == state.current else "")
            for i, (label, start, head) in enumerate(state.branches)
        ]
        if [self.branches.itemText(i) for i in range(self.branches.count())] != names:
            keep = self.branches.currentIndex()
            self.branches.blockSignals(True)
            self.branches.clear()
            self.branches.addItems(names)
            self.branches.setCurrentIndex(state.current if keep < 0 else min(keep, len(names) - 1))
            self.branches.blockSignals(False)
        self.discard.setEnabled(len(state.branches) > 1)
        where = "live" if state.tick >= state.head else "rewound"
        self.label.setText(
            f"tick {state.tick} ({state.tick * state.dt:.1f} s) · {where} · recorded "
            f"{state.first}–{state.head} ({(state.head - state.first) * state.dt:.0f} s) · "
            f"{state.nbytes / 2**20:.1f} MB"
        )
        self.back.setEnabled(state.tick > state.first)
        self.back_event.setEnabled(state.tick > state.first or state.paused)
