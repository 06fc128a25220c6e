"""What an aquarium view reads and drives: the typed boundary between engine and view.

The studio's aquarium view, its simulation thread, the debugger dock, the editor link and
``btstudio shot`` see the running aquarium only through :class:`AquariumSource`. Its one
implementation wraps an :class:`~btstudio.engine.session.Session`
(``btstudio.ui.aquarium.session_source.SessionSource``); tests may pass their own. All
calls that change the run (``step``, ``run``, tools, ``set_time_of_day``) must come from
one thread at a time (the simulation thread when the view has one).
"""

from __future__ import annotations

from typing import Protocol

import numpy as np

from btstudio.engine.session import Session
from btstudio.render.frame import FrameInput
from btstudio.render.overlays import OverlaySelection


class AquariumSource(Protocol):
    """A running aquarium as a view sees it (see the module docstring)."""

    @property
    def session(self) -> Session:
        """The engine session behind the view (hot reload and the debugger use it)."""
        ...

    @property
    def problem(self) -> str | None:
        """Why the aquarium runs without its behaviour trees (``None``: it runs them)."""
        ...

    @property
    def dt(self) -> float:
        """The fixed simulation step in seconds."""
        ...

    @property
    def time(self) -> float:
        """Simulated seconds since the start."""
        ...

    @property
    def tick(self) -> int:
        """Steps done so far."""
        ...

    @property
    def hour(self) -> float:
        """Time of day in hours (0 <= hour < 24)."""
        ...

    @property
    def tank_size(self) -> np.ndarray:
        """Tank width, height, depth in metres."""
        ...

    @property
    def paused(self) -> bool:
        """Whether a debugger holds the run (the view then does not step it)."""
        ...

    def step(self, debug: bool = False) -> None:
        """One fixed step (``debug``: keep the steering record the overlays draw)."""
        ...

    def run(self, seconds: float) -> None:
        """Step for ``seconds`` of simulated time, as fast as possible."""
        ...

    def frame(
        self, selection: OverlaySelection | None = None, selected: int | None = None
    ) -> FrameInput:
        """The current state to draw; overlay data when ``selection`` enables some."""
        ...

    def drop_food(self, point: np.ndarray, count: int = 5, kind: str = "pellets") -> None:
        """Drop ``count`` items of food ``kind`` (flakes, pellets) at ``point`` (a recorded
        user event; refused silently past the live-food limit — ask :meth:`food_refusal`)."""
        ...

    def food_refusal(self, count: int) -> str | None:
        """Why a drop of ``count`` items would be refused now (None: it fits)."""
        ...

    def tap_glass(self, point: np.ndarray, strength: float = 1.0) -> None:
        """Knock on the glass at ``point`` (a recorded user event)."""
        ...

    def set_time_of_day(self, hour: float) -> None:
        """Make it ``hour`` o'clock now."""
        ...

    def fish_radii(self) -> np.ndarray:
        """Body-sphere radius per fish (for picking)."""
        ...

    def describe_fish(self, fish: int) -> str:
        """``#3 neon_tetra`` — a short name for a fish."""
        ...

    def running_path(self, fish: int) -> list[str]:
        """Ids of the tree nodes the fish is running, root first (``[]``: no tree)."""
        ...


__all__ = ["AquariumSource"]
