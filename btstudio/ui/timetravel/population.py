"""The population view: on every card, how many fish of the tree's population are in
that node this tick, and how often over the last ticks.

A canvas mode (View > Population View, or the box on the Time travel tab). Its numbers
come from the time machine's history on the simulation thread
(:func:`population_of`): per node of the runtime tree, the fish that visited it in the
tick shown (count and the list) and the share of (tick, fish) pairs of the last
:data:`HEAT_TICKS` ticks. :class:`PopulationBadge` items are children of the cards, so
they move with them: a count with a small bar (its share of the population) under the
card, and a heat tint over it. Clicking the count lists those fish; choosing one selects
it in the aquarium.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from PySide6.QtCore import QPoint, QRectF, Qt
from PySide6.QtGui import QColor, QFont, QPainter, QPen
from PySide6.QtWidgets import QGraphicsItem, QGraphicsSceneMouseEvent, QMenu, QWidget

from btstudio.engine.time_machine import TimeMachine

HEAT_TICKS = 90  # the heat tint: share of the last 3 s at 30 steps/s
BADGE_H = 14.0


@dataclass
class Population:
    """Who is where in one tree at one tick (see the module docstring)."""

    tree: str
    tick: int
    total: int
    counts: dict[str, int] = field(default_factory=dict)
    members: dict[str, list[int]] = field(default_factory=dict)
    heat: dict[str, float] = field(default_factory=dict)


def population_of(machine: TimeMachine, tree: str) -> Population | None:
    """The population of ``tree`` at the session's tick (``None`` if it does not run)."""
    s = machine.session
    slot = s.trees.get(tree)
    if slot is None:
        return None
    out = Population(tree, s.tick, len(slot.fish))
    history = machine.branch.history
    record = history.get(s.tick)
    status = record.statuses.get(tree) if record is not None else None
    nodes = slot.tree.nodes
    if status is None or status.shape[0] != len(nodes):
        return out
    fish = slot.fish
    share = history.node_share(tree, range(len(fish)), s.tick, HEAT_TICKS)
    for node in nodes:
        agents = np.flatnonzero(status[node.index] != 0)
        out.counts[node.id] = int(agents.size)
        out.members[node.id] = [int(f) for f in fish[agents]]
        out.heat[node.id] = float(share[node.index]) if node.index < share.size else 0.0
    return out


class PopulationBadge(QGraphicsItem):
    """The count, bar and heat tint drawn on one card (a child of its NodeItem)."""

    def __init__(self, card: QGraphicsItem, choose: Callable[[int], None]) -> None:
        super().__init__(card)
        self.card = card
        self.choose = choose
        self.count = 0
        self.total = 0
        self.heat = 0.0
        self.members: list[int] = []
        self.setZValue(5)
        self.setAcceptedMouseButtons(Qt.MouseButton.LeftButton)

    def set_numbers(self, count: int, total: int, heat: float, members: list[int]) -> None:
        if (count, total, heat, members) != (self.count, self.total, self.heat, self.members):
            self.count, self.total, self.heat, self.members = count, total, heat, members
            self.update()

    def _card(self) -> QRectF:
        w, h = getattr(self.card, "size", (120.0, 40.0))
        return QRectF(0, 0, float(w), float(h))

    def label_rect(self) -> QRectF:
        card = self._card()
        return QRectF(card.left(), card.bottom() + 2, card.width(), BADGE_H)

    def boundingRect(self) -> QRectF:
        return self._card().united(self.label_rect()).adjusted(-1, -1, 1, 1)

    def paint(self, painter: QPainter, option: Any, widget: QWidget | None = None) -> None:
        card, label = self._card(), self.label_rect()
        if self.heat > 0:
            tint = QColor(255, 140, 40, int(12 + 60 * min(1.0, self.heat)))
            painter.fillRect(card, tint)
        painter.fillRect(label, QColor(20, 22, 26, 220))
        share = self.count / self.total if self.total else 0.0
        bar = QRectF(label.left() + 34, label.top() + 4, (label.width() - 38) * share, 6)
        painter.fillRect(bar, QColor("#e8a33d"))
        painter.setPen(QPen(QColor("#f0f0f0")))
        font = QFont(painter.font())
        font.setPointSizeF(7.5)
        font.setBold(True)
        painter.setFont(font)
        painter.drawText(
            QRectF(label.left() + 3, label.top(), 30, label.height()),
            int(Qt.AlignmentFlag.AlignVCenter | Qt.AlignmentFlag.AlignLeft),
            str(self.count),
        )

    def mousePressEvent(self, event: QGraphicsSceneMouseEvent) -> None:
        if not self.label_rect().contains(event.pos()) or not self.members:
            event.ignore()
            return
        event.accept()
        menu = self.fish_menu()
        views = self.scene().views() if self.scene() is not None else []
        where = QPoint(0, 0)
        if views:
            where = views[0].mapToGlobal(views[0].mapFromScene(event.scenePos()))
        chosen = menu.exec(where)
        if chosen is not None and chosen.data() is not None:
            self.choose(int(chosen.data()))

    def fish_menu(self) -> QMenu:
        """The fish in this node now, one entry each (its data: the fish index)."""
        menu = QMenu()
        for fish in self.members[:200]:
            action = menu.addAction(f"fish #{fish}")
            action.setData(fish)
        if len(self.members) > 200:
            menu.addAction(f"… {len(self.members) - 200} more").setEnabled(False)
        return menu


class PopulationView:
    """Keeps the badges of the front tab's cards in step with the time machine."""

    def __init__(self, window: Any, choose: Callable[[int], None]) -> None:
        self.window = window
        self.choose = choose
        self.enabled = False
        self.badges: dict[str, PopulationBadge] = {}
        self.scene: Any = None

    def tree_name(self) -> str | None:
        tab = self.window.tab() if hasattr(self.window, "tab") else None
        doc = getattr(tab, "doc", None)
        return getattr(getattr(doc, "tree", None), "name", None)

    def set_enabled(self, on: bool) -> None:
        self.enabled = on
        if not on:
            self.clear()

    def clear(self) -> None:
        for badge in self.badges.values():
            scene = badge.scene()
            if scene is not None:
                scene.removeItem(badge)
        self.badges.clear()

    def show(self, population: Population | None) -> None:
        if not self.enabled or population is None:
            self.clear()
            return
        tab = self.window.tab()
        scene = getattr(tab, "scene", None)
        items = getattr(scene, "items_by_id", {})
        if scene is not self.scene:
            self.clear()
            self.scene = scene
        for node_id, card in items.items():
            badge = self.badges.get(node_id)
            if badge is None or badge.parentItem() is not card:
                if badge is not None and badge.scene() is not None:
                    badge.scene().removeItem(badge)
                badge = PopulationBadge(card, self.choose)
                self.badges[node_id] = badge
            badge.set_numbers(
                population.counts.get(node_id, 0),
                population.total,
                population.heat.get(node_id, 0.0),
                population.members.get(node_id, []),
            )
        for gone in [n for n in self.badges if n not in items]:
            badge = self.badges.pop(gone)
            if badge.scene() is not None:
                badge.scene().removeItem(badge)
