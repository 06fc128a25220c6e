"""Breakpoints as debugger state: markers on cards, a per-user sidecar file, stop points.

F9 toggles a breakpoint on the selected card *without changing the tree*: the document
stays clean and the tree file's bytes are unchanged. The breakpoints of a saved tree are
kept per user beside it, in ``<file>.btsession`` (YAML, ``format: btstudio-session/1``);
an unsaved tree keeps them in memory. A breakpoint may be limited to one fish ("only
when fish #N reaches it") and may carry a condition in the ``Breakpoint`` node's
language (:mod:`btstudio.bt.expression`), both set from the card's context menu.

The running session follows through :func:`btstudio.engine.stop_conditions.sync_stops`,
called on the simulation's thread whenever the breakpoints, the tree's runner (a hot
reload) or its fish (Run on) change. The ``Breakpoint`` node type stays for designers who
want a breakpoint in the file itself.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml
from PySide6.QtCore import QObject, QTimer, Signal

from btstudio.bt.expression import check_expression, constant_condition
from btstudio.engine.stop_conditions import StudioBreakpoint, sync_stops
from btstudio.yamlio import LoadError
from btstudio.yamlio.atomic import atomic_write_text
from btstudio.yamlio.located import MAX_BYTES
from btstudio.yamlio.regular import read_regular

SIDECAR_SUFFIX = ".btsession"
FORMAT = "btstudio-session/1"
SYNC_MS = 400


def sidecar_path(tree_path: str | Path) -> Path:
    """``trees/x.yaml`` → ``trees/x.yaml.btsession`` (not a ``.yaml``: folder scans of
    tree files never pick it up)."""
    path = Path(tree_path)
    return path.with_name(path.name + SIDECAR_SUFFIX)


def load_sidecar(tree_path: str | Path) -> dict[str, StudioBreakpoint]:
    """The breakpoints saved beside ``tree_path`` ({} when none or unreadable)."""
    path = sidecar_path(tree_path)
    try:
        data = yaml.safe_load(read_regular(path, MAX_BYTES).decode("utf-8"))
    except (LoadError, UnicodeDecodeError, yaml.YAMLError):  # a FIFO is refused, not read
        return {}
    out: dict[str, StudioBreakpoint] = {}
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        return out
    for entry in data.get("breakpoints") or []:
        if not isinstance(entry, dict) or not isinstance(entry.get("node"), str):
            continue
        fish = entry.get("fish")
        out[entry["node"]] = StudioBreakpoint(
            entry["node"],
            fish if isinstance(fish, int) and not isinstance(fish, bool) else None,
            str(entry.get("condition") or ""),
            bool(entry.get("enabled", True)),
        )
    return out


def save_sidecar(tree_path: str | Path, points: dict[str, StudioBreakpoint]) -> None:
    """Write (or, with no breakpoints left, remove) the sidecar of ``tree_path``."""
    path = sidecar_path(tree_path)
    if not points:
        path.unlink(missing_ok=True)
        return
    rows = []
    for bp in points.values():
        row: dict[str, Any] = {"node": bp.node_id}
        if bp.fish is not None:
            row["fish"] = bp.fish
        if bp.condition:
            row["condition"] = bp.condition
        if not bp.enabled:
            row["enabled"] = False
        rows.append(row)
    text = yaml.safe_dump({"format": FORMAT, "breakpoints": rows}, sort_keys=False)
    atomic_write_text(path, text)


def marker(bp: StudioBreakpoint | None) -> str | None:
    """How a card shows ``bp``."""
    if bp is None:
        return None
    if not bp.enabled:
        return "disabled"
    return "conditional" if bp.condition or bp.fish is not None else "plain"


class Breakpoints(QObject):
    """The studio window's breakpoints (see the module docstring)."""

    changed = Signal()
    problems = Signal(list)  # lines from the last sync (the Debugger tab shows them)

    def __init__(self, window: Any) -> None:
        super().__init__(window)
        self.window = window
        self._by_doc: dict[int, dict[str, StudioBreakpoint]] = {}
        self._source: Any = None
        self._run: Callable[[Callable[[], None]], None] = lambda call: call()
        self._synced: dict[str, tuple[Any, ...]] = {}
        self._problems: list[str] = []
        self.timer = QTimer(self)
        self.timer.setInterval(SYNC_MS)
        self.timer.timeout.connect(self.sync)

    # -- model --------------------------------------------------------------------------
    def of(self, doc: Any) -> dict[str, StudioBreakpoint]:
        """The breakpoints of ``doc`` (loaded from its sidecar the first time)."""
        key = id(doc)
        if key not in self._by_doc:
            self._by_doc[key] = load_sidecar(doc.path) if doc.path is not None else {}
        return self._by_doc[key]

    def _store(self, tab: Any, points: dict[str, StudioBreakpoint]) -> None:
        self._by_doc[id(tab.doc)] = points
        if tab.doc.path is not None:
            try:
                save_sidecar(tab.doc.path, points)
            except OSError as exc:
                self.window.notify(f"breakpoints:{tab.doc.path}", f"breakpoints not saved: {exc}")
        self.show(tab)
        self.changed.emit()
        self.sync()

    def toggle(self, tab: Any, node_id: str) -> bool:
        """F9 on a card: add a breakpoint, or remove the one it has. True when added."""
        points = dict(self.of(tab.doc))
        added = node_id not in points
        if added:
            points[node_id] = StudioBreakpoint(node_id)
        else:
            del points[node_id]
        self._store(tab, points)
        return added

    def update(self, tab: Any, node_id: str, **changes: Any) -> str | None:
        """Change a breakpoint (fish, condition, enabled); returns why not, or None."""
        points = dict(self.of(tab.doc))
        current = points.get(node_id) or StudioBreakpoint(node_id)
        condition = changes.get("condition")
        if condition:
            problem = check_expression(condition)
            if problem:
                return f"condition not set: {problem}"
        points[node_id] = dataclasses.replace(current, **changes)
        self._store(tab, points)
        constant = constant_condition(condition) if condition else None
        if constant:  # set as asked, but said: it would pause always (or never)
            self.window.show_message(f"breakpoint condition set — warning: {constant}")
        return None

    def remove(self, tab: Any, node_id: str) -> None:
        points = dict(self.of(tab.doc))
        if points.pop(node_id, None) is not None:
            self._store(tab, points)

    def show(self, tab: Any) -> None:
        """Put the markers on ``tab``'s cards."""
        points = self.of(tab.doc)
        for node_id, item in tab.scene.items_by_id.items():
            item.set_breakpoint(marker(points.get(node_id)))

    # -- the running session --------------------------------------------------------------
    def attach(self, source: Any, run_on_source: Callable[[Callable[[], None]], None]) -> None:
        """Keep ``source.session``'s stop points in step with the open trees."""
        self._source, self._run = source, run_on_source
        self.timer.start()
        self.sync()

    def sync(self) -> None:
        """Send every open tree's breakpoints to its debugger (when something changed)."""
        session = getattr(self._source, "session", None)
        if session is None:
            return
        wanted = {
            tab.doc.tree.name: tuple(self.of(tab.doc).values()) for tab in self.window.all_tabs()
        }

        def call() -> None:
            lines: list[str] = []
            for tree in list(session.trees):
                slot = session.trees[tree]
                points = wanted.get(tree, ())
                key = (id(slot.runner), slot.fish.tobytes(), points, session.debugger is None)
                if self._synced.get(tree) == key:
                    continue
                self._synced[tree] = key
                lines += sync_stops(session, tree, points)
            if lines != self._problems:
                self._problems = lines
                self.problems.emit(lines)

        self._run(call)
