"""What steers the selected fish this step: per priority row, force and budget cut-off.

:func:`steering_live` reads the session's steering debug record for one fish and returns
one :class:`LiveRow` per row of the profile the fish is using: the magnitude of the row's
weighted force this step and whether the combiner's budget cut it off. The steering-table
editor shows them as its live column (cut rows greyed), so a designer sees which
behaviour is actually steering.

The record comes from the last step when it was run with ``debug`` (the aquarium does so
while overlays are on); otherwise the forces of the current state are computed on a copy
of the fish arrays with the random generator restored, so the run is never changed.
When the step record carries ``row_force`` / ``row_cut`` (per fish, per priority slot) they
are used as they are; older records are read through ``forces`` / ``computed``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np
from PySide6.QtCore import QObject, QTimer

from btstudio.steering.debug import StepDebug

POLL_MS = 200


@dataclass(frozen=True)
class LiveRow:
    """One priority row of the fish's profile this step."""

    behaviour: str
    force: float  # |weight * accumulated force|, newtons; 0 when not computed
    cut: bool  # the budget (or a failed dithering roll) kept it from steering


@dataclass(frozen=True)
class SteeringLive:
    """The selected fish's steering this step."""

    fish: int
    tick: int
    profile: str  # as its tree names it (the session's "<tree>/" prefix removed)
    rows: tuple[LiveRow, ...]

    def by_behaviour(self) -> dict[str, LiveRow]:
        return {r.behaviour: r for r in self.rows}


def _record(session: Any) -> StepDebug:
    record: StepDebug = session.steering_debug()  # leaves the run untouched
    return record


def steering_live(session: Any, fish: int) -> SteeringLive | None:
    """The live rows of ``fish`` (see the module docstring); None for an unknown fish."""
    if not 0 <= fish < session.world.fish.n:
        return None
    record = _record(session)
    profiles = session.steering.profiles
    index = int(record.profile[fish]) if record.profile.size > fish else 0
    profile = profiles[index if 0 <= index < len(profiles) else 0]
    row_force = getattr(record, "row_force", None)
    row_cut = getattr(record, "row_cut", None)
    slots = (
        isinstance(row_force, np.ndarray)
        and isinstance(row_cut, np.ndarray)
        and row_force.ndim == 2
        and row_force.shape[0] == record.n
    )
    rows: list[LiveRow] = []
    for j, entry in enumerate(profile.behaviours):
        if slots and j < row_force.shape[1]:  # type: ignore[union-attr]
            value = float(row_force[fish, j])  # type: ignore[index]
            cut = bool(row_cut[fish, j]) or not np.isfinite(value)  # type: ignore[index]
            rows.append(LiveRow(entry.type, value if np.isfinite(value) else 0.0, cut))
            continue
        computed = record.computed.get(entry.type)
        ran = bool(computed[fish]) if computed is not None else False
        force = record.forces.get(entry.type)
        magnitude = (
            float(np.linalg.norm(force[fish])) * entry.weight if ran and force is not None else 0.0
        )
        rows.append(LiveRow(entry.type, magnitude, not ran))
    name = profile.name.split("/", 1)[1] if "/" in profile.name else profile.name
    return SteeringLive(int(fish), int(session.tick), name, tuple(rows))


class LiveFeed(QObject):
    """Polls :func:`steering_live` for the window's selected fish on the source's thread
    while the steering editor is on screen, and hands each result to ``show``."""

    def __init__(
        self,
        window: Any,
        source: Any,
        run_on_source: Callable[[Callable[[], None]], None],
        show: Callable[[SteeringLive | None], None],
        visible: Callable[[], bool],
    ) -> None:
        super().__init__(window)
        self.window, self.source, self._run, self._show = window, source, run_on_source, show
        self._visible = visible
        self._incoming: list[SteeringLive | None] = []
        self.timer = QTimer(self)
        self.timer.setInterval(POLL_MS)
        self.timer.timeout.connect(self.poll)
        self.timer.start()

    def poll(self) -> None:
        """Show the newest result and ask for the next one."""
        if self._incoming:
            self._show(self._incoming.pop())
            self._incoming.clear()
        fish = getattr(self.window, "selected_fish", None)
        session = getattr(self.source, "session", None)
        if session is None or not self._visible():
            return
        if not isinstance(fish, int):
            self._show(None)
            return
        self._run(lambda: self._incoming.append(steering_live(session, fish)))
