"""Run on: which species or fish run each open tree in the aquarium, and saying so.

A "Run on ▾" button beside the tree tabs opens, for the tree in front, a menu of the
aquarium's species (checkable, with their fish counts), the selected fish, and "Species'
own trees" (give the fish back). A choice goes to the session through
:meth:`btstudio.engine.session.Session.assign_tree` on the simulation's thread.

The default mapping is the species files' (each species runs the tree its file names).
The window always shows what runs where: the aquarium header lists each species' tree,
a tab's tooltip says which species / fish run it, and a tree that runs nowhere says so
on its tab (and as a notice while it is in front).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, QTimer, Signal
from PySide6.QtWidgets import QLabel, QMenu, QToolButton

from btstudio.engine.tree_assignment import release_tree

POLL_MS = 700


class RunOn(QObject):
    """The Run-on control and the what-runs-where display of one studio window."""

    failed = Signal(str, str)  # notice key, message (from the simulation thread)
    assigned = Signal()

    def __init__(
        self,
        window: Any,
        source: Any,
        run_on_source: Callable[[Callable[[], None]], None],
        header: QLabel,
    ) -> None:
        super().__init__(window)
        self.window = window
        self.session = source.session
        self._run = run_on_source
        self.header = header
        world = self.session.world
        self.species = world.species_names()
        self.species_of = world.fish.species.copy()
        self.by_tree: dict[str, list[int]] = {}
        self.button = QToolButton()
        self.button.setObjectName("runOn")
        self.button.setText("Run on \u25be")
        self.button.setToolTip("which species or fish run this tree in the aquarium")
        self.button.setPopupMode(QToolButton.ToolButtonPopupMode.InstantPopup)
        self.menu = QMenu(self.button)
        self.menu.aboutToShow.connect(self._fill_menu)
        self.button.setMenu(self.menu)
        window.tabs.setCornerWidget(self.button)
        self.button.show()
        self.failed.connect(self._failed)
        self.assigned.connect(self.refresh)
        window.current_tab_changed.connect(lambda _tab: self.refresh())
        self.timer = QTimer(self)  # edits (e.g. a rename) and reloads change the picture
        self.timer.setInterval(POLL_MS)
        self.timer.timeout.connect(self.poll)
        self.timer.start()
        window.run_on = self  # the window's tabs ask it what runs where
        self.poll()

    # -- reading the session (on its thread) -------------------------------------------
    def poll(self) -> None:
        """Ask the session which fish run which tree; the display follows."""

        def read() -> None:
            self.by_tree = {n: s.fish.tolist() for n, s in self.session.trees.items()}
            self.assigned.emit()

        self._run(read)

    def fish_of(self, tree: str) -> list[int]:
        return list(self.by_tree.get(tree, []))

    def species_running(self, tree: str) -> tuple[list[str], list[int]]:
        """(species all of whose fish run ``tree``, other single fish that run it)."""
        fish = set(self.fish_of(tree))
        whole, single = [], set(fish)
        for s, name in enumerate(self.species):
            members = set(np.flatnonzero(self.species_of == s).tolist())
            if members and members <= fish:
                whole.append(name)
                single -= members
        return whole, sorted(single)

    def describe(self, tree: str) -> str:
        species, fish = self.species_running(tree)
        parts = list(species) + [f"fish #{f}" for f in fish]
        if not parts:
            return f"'{tree}' runs nowhere in the aquarium — choose Run on ▾ to run it"
        count = len(self.fish_of(tree))
        return f"'{tree}' runs on {', '.join(parts)} ({count} fish)"

    # -- changing it -------------------------------------------------------------------
    def set_run_on(self, tab: Any, species: list[str], fish: list[int]) -> None:
        """Run ``tab``'s tree on ``species`` and ``fish`` (none: give them back)."""
        data = tab.doc.tree.clone()
        key = f"runon:{data.name}"
        session = self.session

        def call() -> None:
            try:
                if species or fish:
                    session.assign_tree(data, fish=fish, species=species)
                else:
                    release_tree(session, data.name)
            except Exception as exc:  # noqa: BLE001 - an invalid tree must not stop the run
                self.failed.emit(key, f"'{data.name}' cannot run in the aquarium: {exc}")
                return
            self.failed.emit(key, "")
            self.by_tree = {n: s.fish.tolist() for n, s in session.trees.items()}
            self.assigned.emit()

        self._run(call)

    def _failed(self, key: str, text: str) -> None:
        if text:
            self.window.notify(key, text)
        else:
            self.window.resolve(key)

    def _fill_menu(self) -> None:
        self.menu.clear()
        tab = self.window.tab()
        if tab is None:
            self.menu.addAction("no tree open").setEnabled(False)
            return
        name = tab.doc.tree.name
        species, fish = self.species_running(name)
        title = self.menu.addAction(f"Run '{name}' on:")
        title.setEnabled(False)
        for s, sp in enumerate(self.species):
            count = int(np.count_nonzero(self.species_of == s))
            action = self.menu.addAction(f"{sp} ({count} fish)")
            action.setObjectName(f"runOn.{sp}")
            action.setCheckable(True)
            action.setChecked(sp in species)
            action.toggled.connect(lambda on, sp=sp: self._toggle_species(tab, sp, on))
        selected = getattr(self.window, "selected_fish", None)
        if isinstance(selected, int):
            self.menu.addSeparator()
            action = self.menu.addAction(f"the selected fish #{selected}")
            action.setObjectName("runOn.selected")
            action.setCheckable(True)
            action.setChecked(selected in self.fish_of(name))
            action.toggled.connect(lambda on: self._toggle_fish(tab, selected, on))
        self.menu.addSeparator()
        back = self.menu.addAction("nothing (fish run their species' own trees)")
        back.setObjectName("runOn.release")
        back.triggered.connect(lambda: self.set_run_on(tab, [], []))

    def _toggle_species(self, tab: Any, name: str, on: bool) -> None:
        species, fish = self.species_running(tab.doc.tree.name)
        species = [s for s in species if s != name] + ([name] if on else [])
        self.set_run_on(tab, species, fish)

    def _toggle_fish(self, tab: Any, index: int, on: bool) -> None:
        species, fish = self.species_running(tab.doc.tree.name)
        fish = [f for f in fish if f != index] + ([index] if on else [])
        self.set_run_on(tab, species, fish)

    # -- showing it ----------------------------------------------------------------------
    def header_text(self) -> str:
        """One line per running tree: ``tree ← species, fish #n`` (``all species``)."""
        present = [s for s in range(len(self.species)) if np.any(self.species_of == s)]
        parts = []
        for tree in self.by_tree:
            species, fish = self.species_running(tree)
            if len(species) == len(present) and not fish:
                who = "all species"
            else:
                who = ", ".join(species + [f"fish #{f}" for f in fish])
            parts.append(f"<b>{tree}</b> ← {who}")
        return "runs: " + " · ".join(parts) if parts else "no tree runs"

    def refresh(self) -> None:
        """Tabs, their tooltips, the aquarium header and the front tree's notice."""
        window = self.window
        window.refresh_tabs()
        self.header.setText(self.header_text())
        front = window.tab()
        key = "runs-nowhere"
        if front is not None and not self.fish_of(front.doc.tree.name):
            window.notify(key, self.describe(front.doc.tree.name), "warning")
        else:
            window.resolve(key)
