"""The aquarium view's source backed by the engine session (trees, needs, user events).

:class:`SessionSource` adapts :class:`btstudio.engine.session.Session` to the small
protocol the view and ``btstudio shot`` drive (``dt``, ``time``, ``tank_size``,
``world``, ``step``, ``run``, ``frame``, ``drop_food``, ``tap_glass``, ``fish_radii``),
and offers ``running_path(fish)`` so the studio's tree canvas can highlight the nodes a
selected fish is running. Food and taps go through the session's user-event API, so they
are recorded (``session.events``) and replayable.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from btstudio.anim.locomotion import LocomotionDebug, Pose
from btstudio.engine.session import Session
from btstudio.engine.user_events import UserEvent
from btstudio.render.frame import FrameInput
from btstudio.render.from_world import decorations as world_decorations
from btstudio.render.from_world import frame_input, overlay_data, species_looks
from btstudio.render.from_world import rest_places as world_rest_places
from btstudio.render.from_world import tank_view as world_tank_view
from btstudio.render.overlays import OverlaySelection
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug


class SessionSource:
    """A running engine session seen by the aquarium view (see the module docstring)."""

    def __init__(self, session: Session) -> None:
        self.session = session
        names = self.world.species_names()
        self.looks = species_looks(names, {sp.name: sp.appearance for sp in session.species})
        self._scenery = (
            world_tank_view(self.world),
            world_decorations(self.world),
            world_rest_places(self.world),
        )
        self._debug: StepDebug | None = None
        self._debug_tick = -1

    @classmethod
    def from_files(
        cls,
        aquarium: str | Path | None = None,
        tree: str | Path | None = None,
        seed: int | None = None,
        fish_count: int | None = None,
    ) -> SessionSource:
        """The project's aquarium/species/trees (or the given files) as a live source."""
        kwargs: dict[str, object] = {}
        if seed is not None:
            kwargs["seed"] = seed
        if fish_count is not None:
            kwargs["fish_count"] = fish_count
        return cls(Session.from_files(aquarium, tree_path=tree, **kwargs))  # type: ignore[arg-type]

    # -- protocol ---------------------------------------------------------------------
    @property
    def world(self) -> World:
        return self.session.world

    @property
    def dt(self) -> float:
        return self.world.dt

    @property
    def time(self) -> float:
        return self.session.time

    @property
    def tank_size(self) -> np.ndarray:
        return self.world.tank.size

    @property
    def events(self) -> list[UserEvent]:
        return self.session.events

    @property
    def last_debug(self) -> StepDebug | None:
        return self.session.last_debug

    def fish_radii(self) -> np.ndarray:
        return self.world.fish.radius

    def drop_food(self, point: np.ndarray, count: int = 6) -> None:
        self.session.drop_food(np.asarray(point, float), count)

    def tap_glass(self, point: np.ndarray, strength: float = 1.0) -> None:
        self.session.tap_glass(np.asarray(point, float), strength)

    @property
    def paused(self) -> bool:
        """Whether an attached debugger holds the run (the view then stops stepping)."""
        debugger = self.session.debugger
        return debugger is not None and debugger.paused

    def step(self, debug: bool = False) -> None:
        if not self.paused:  # while paused only the debugger advances the run
            self.session.step(debug=debug)

    def run(self, seconds: float) -> None:
        self.session.run(seconds)

    def running_path(self, fish: int) -> list[str]:
        """Ids of the nodes the fish is running (root first), for the tree canvas."""
        slot, agent = self.session.slot_of_fish(fish)
        return slot.runner.running_path(agent)

    # -- frames -------------------------------------------------------------------------
    def _groups(self) -> list[tuple[int, np.ndarray, Pose]]:
        species = self.world.fish.species
        out = []
        for s in range(len(self.world.species)):
            pose = self.session.pose_of_species(s)
            rows = np.flatnonzero(species == s)
            if pose is not None and rows.size:
                out.append((s, rows, pose))
        return out

    def _step_debug(self) -> StepDebug | None:
        record = self.session.last_debug
        if record is not None and record.n == self.world.fish.n:
            return record
        if self._debug_tick == self.session.tick and self._debug is not None:
            return self._debug
        world = self.world
        fish, rng_state = world.fish.copy(), world.rng.bit_generator.state
        self._debug = self.session.steering.forces(world, debug=True)[1]
        world.fish, world.rng.bit_generator.state = fish, rng_state  # leave the run untouched
        self._debug_tick = self.session.tick
        return self._debug

    def _bender(self, wanted: np.ndarray) -> dict[int, LocomotionDebug]:
        species = self.world.fish.species
        out: dict[int, LocomotionDebug] = {}
        for fish in wanted.tolist():
            s = int(species[fish])
            rows = np.flatnonzero(species == s)
            local = int(np.searchsorted(rows, fish))
            try:
                out[fish] = self.session.locomotion[s].debug(local)
            except (IndexError, ValueError, KeyError, RuntimeError):  # no pose yet
                continue
        return out

    def _labels(self, wanted: np.ndarray) -> list[str]:
        """Label text per fish (running action and needs); only the ``wanted`` fish, whose
        labels are drawn, are formatted — the rest stay empty."""
        names = self.world.species_names()
        species = self.world.fish.species
        needs = self.session.fish_world.needs
        out = [""] * self.world.fish.n
        for i in wanted.tolist():
            out[i] = (
                f"{names[int(species[i])]} #{i}: {self.session.action_of(i) or '-'}\n"
                f"hunger {needs.hunger[i]:.2f}  stress {needs.stress[i]:.2f}  "
                f"fatigue {needs.fatigue[i]:.2f}"
            )
        return out

    def frame(
        self, selection: OverlaySelection | None = None, selected: int | None = None
    ) -> FrameInput:
        """The frame to draw; overlay data only when ``selection`` enables overlays."""
        overlays = None
        if selection is not None and selection.enabled:
            wanted = selection.fish_indices(self.world.fish.species, selected)
            bender = self._bender(wanted) if "bender" in selection.enabled and len(wanted) else None
            labels = self._labels(wanted) if "labels" in selection.enabled else None
            overlays = overlay_data(self.world, self._step_debug(), bender, labels)
        return frame_input(
            self.world, self.looks, self._groups(), overlays, selected, self._scenery
        )
