"""The fish inspector - the designer's blackboard - for the fish selected in the aquarium.

The top lists what :func:`~btstudio.engine.fish_facts.fish_facts` reads from the engine:
species, needs with their thresholds, the running action and steering profile,
perception, intents, each steering behaviour's force this step, and the species traits.
Below, pyqtgraph plots over the recorded range: needs, speed and depth, and the force
magnitude of every steering behaviour (recorded while the aquarium shows its overlays,
when steps keep their debug record). A cursor in every plot follows the scrubber; a
click in a plot shows that tick.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pyqtgraph as pg
from PySide6.QtCore import Qt
from PySide6.QtWidgets import QSplitter, QTreeWidget, QTreeWidgetItem, QVBoxLayout, QWidget

from btstudio.engine.fish_facts import FishFacts
from btstudio.ui.timetravel.controller import TimeTravel, TravelState

NEED_COLOURS = {"hunger": "#e5c07b", "stress": "#e06c75", "fatigue": "#61afef"}
MOTION_COLOURS = {"speed": "#98c379", "depth": "#c678dd"}
FORCE_COLOURS = ("#56b6c2", "#d19a66", "#e06c75", "#98c379", "#61afef", "#c678dd", "#e5c07b")


def _fmt(value: Any) -> str:
    if value is None:
        return "—"
    if isinstance(value, float):
        return f"{value:.3f}"
    if isinstance(value, tuple):
        return "(" + ", ".join(f"{v:.3f}" for v in value) + ")"
    return str(value)


def fact_rows(facts: FishFacts) -> list[tuple[str, list[tuple[str, str]]]]:
    """The inspector's sections: (title, [(name, value text)])."""
    return [
        ("Fish", [("fish", f"#{facts.fish}"), ("species", facts.species), ("tree", facts.tree)]),
        (
            "Needs",
            [*((k, _fmt(v)) for k, v in facts.needs.items()), ("resting", str(facts.resting))]
            + [(k, _fmt(v)) for k, v in facts.thresholds.items()],
        ),
        (
            "Action",
            [
                ("running", facts.action or "—"),
                ("steering profile", facts.profile),
                ("speed (m/s)", _fmt(facts.speed)),
                ("depth (m)", _fmt(facts.depth)),
            ],
        ),
        (
            "Perception",
            [
                ("threat felt", _fmt(facts.threat)),
                ("threat from", _fmt(facts.threat_source)),
                ("food of interest", "—" if facts.food < 0 else f"pellet {facts.food}"),
                ("food at", _fmt(facts.food_position)),
                ("rival", "—" if facts.rival < 0 else f"#{facts.rival}"),
                ("rival distance (m)", _fmt(facts.rival_distance)),
                ("school mates in reach", str(facts.school_mates)),
            ],
        ),
        (
            "Intents",
            [
                ("seek", _fmt(facts.seek)),
                ("flee", _fmt(facts.flee)),
                ("pursue", "—" if facts.pursue < 0 else f"#{facts.pursue}"),
                ("evade", "—" if facts.evade < 0 else f"#{facts.evade}"),
                ("speed factor", _fmt(facts.speed_factor)),
            ],
        ),
        ("Forces this step (N)", [(k, f"{v:.2e}") for k, v in facts.forces.items()]),
        ("Traits", [(k, _fmt(v)) for k, v in facts.traits.items()]),
    ]


class FishInspector(QWidget):
    """The side-strip "Fish" tab (see the module docstring)."""

    def __init__(self, travel: TimeTravel) -> None:
        super().__init__()
        self.setObjectName("timetravel.fish_inspector")
        self.travel = travel
        self.tree = QTreeWidget()
        self.tree.setObjectName("timetravel.facts")
        self.tree.setColumnCount(2)
        self.tree.setHeaderLabels(["", "value"])
        self.tree.setRootIsDecorated(True)
        self.plots = pg.GraphicsLayoutWidget()
        self.plots.setObjectName("timetravel.plots")
        self.plots.setBackground("#1e2127")
        self.needs_plot = self._plot("needs", 0)
        self.motion_plot = self._plot("speed · depth", 1)
        self.force_plot = self._plot("forces |F|", 2)
        self.curves: dict[str, pg.PlotDataItem] = {}
        self.cursors = []
        for plot in (self.needs_plot, self.motion_plot, self.force_plot):
            line = pg.InfiniteLine(angle=90, movable=False, pen=pg.mkPen("#f0f0f0", width=1))
            plot.addItem(line)
            self.cursors.append(line)
            plot.scene().sigMouseClicked.connect(self._clicked)
        split = QSplitter(Qt.Orientation.Vertical)
        split.addWidget(self.tree)
        split.addWidget(self.plots)
        split.setSizes([320, 420])
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(split)
        self._sections: dict[str, QTreeWidgetItem] = {}
        self._fish: int | None = None
        travel.changed.connect(self.show_state)

    def _plot(self, title: str, row: int) -> pg.PlotItem:
        plot = self.plots.addPlot(row=row, col=0, title=title)
        plot.showGrid(x=True, y=True, alpha=0.2)
        plot.addLegend(offset=(4, 4), labelTextSize="7pt")
        plot.setLabel("bottom", "tick")
        for side in ("bottom", "left"):
            plot.getAxis(side).enableAutoSIPrefix(False)
        return plot

    def _clicked(self, event: Any) -> None:
        for plot in (self.needs_plot, self.motion_plot, self.force_plot):
            if plot.sceneBoundingRect().contains(event.scenePos()):
                x = plot.vb.mapSceneToView(event.scenePos()).x()
                self.travel.seek(int(round(x)))
                return

    def show_state(self, state: TravelState) -> None:
        for line in self.cursors:
            line.setValue(state.tick)
        facts = state.facts
        if facts is None:
            self.tree.clear()
            self._sections.clear()
            QTreeWidgetItem(self.tree, ["select a fish in the aquarium", ""])
            self._fish = None
            self._clear_curves()
            return
        self._show_facts(facts)
        if state.series:
            self._show_series(state.series)
        self._fish = facts.fish

    def _show_facts(self, facts: FishFacts) -> None:
        if not self._sections:
            self.tree.clear()
        for title, rows in fact_rows(facts):
            section = self._sections.get(title)
            if section is None:
                section = QTreeWidgetItem(self.tree, [title, ""])
                section.setExpanded(title != "Traits")
                self._sections[title] = section
            while section.childCount() > len(rows):
                section.takeChild(section.childCount() - 1)
            for i, (name, value) in enumerate(rows):
                item = section.child(i) if i < section.childCount() else None
                if item is None:
                    item = QTreeWidgetItem(section, [name, value])
                else:
                    item.setText(0, name)
                    item.setText(1, value)
        self.tree.resizeColumnToContents(0)

    def _clear_curves(self) -> None:
        for curve in self.curves.values():
            curve.setData([], [])

    def _curve(self, plot: pg.PlotItem, name: str, colour: str) -> pg.PlotDataItem:
        curve = self.curves.get(name)
        if curve is None:
            curve = plot.plot([], [], pen=pg.mkPen(colour, width=1.5), name=name)
            self.curves[name] = curve
        return curve

    def _show_series(self, series: dict[str, tuple[np.ndarray, np.ndarray]]) -> None:
        forces = [n for n in series if n not in NEED_COLOURS and n not in MOTION_COLOURS]
        for name, (ticks, values) in series.items():
            if name in NEED_COLOURS:
                curve = self._curve(self.needs_plot, name, NEED_COLOURS[name])
            elif name in MOTION_COLOURS:
                curve = self._curve(self.motion_plot, name, MOTION_COLOURS[name])
            else:
                colour = FORCE_COLOURS[forces.index(name) % len(FORCE_COLOURS)]
                curve = self._curve(self.force_plot, name, colour)
            curve.setData(ticks, values, connect="finite")
