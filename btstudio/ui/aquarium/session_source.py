"""The aquarium view's source: the engine session (trees, needs, user events) to draw.

:class:`SessionSource` implements :class:`~btstudio.engine.aquarium_source.AquariumSource`
for a :class:`btstudio.engine.session.Session`: the frames the view and ``btstudio shot``
draw, the user tools, and ``running_path(fish)`` so the studio's tree canvas can
highlight the nodes a selected fish is running. Food and taps go through the session's
user-event API, so they are recorded (``session.events``) and replayable.

:meth:`SessionSource.from_files` with ``fallback=True`` (the studio) starts a
steering-only session when the trees cannot be loaded, and keeps the reason in
:attr:`SessionSource.problem` for the view to show.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from btstudio.anim.pose import LocomotionDebug, Pose
from btstudio.engine.session import Session
from btstudio.engine.user_events import UserEvent
from btstudio.render.feedback import RIPPLE_SECONDS
from btstudio.render.frame import FishGroup, FrameInput
from btstudio.render.from_world import decorations as world_decorations
from btstudio.render.from_world import frame_input, overlay_data, species_looks
from btstudio.render.from_world import rest_places as world_rest_places
from btstudio.render.from_world import tank_view as world_tank_view
from btstudio.render.overlays import OverlaySelection
from btstudio.steering.debug import StepDebug
from btstudio.yamlio import LoadError

if TYPE_CHECKING:  # the view reads the world; only the engine builds or steps one
    from btstudio.sim import World


class SessionSource:
    """A running engine session seen by the aquarium view (see the module docstring)."""

    def __init__(self, session: Session, problem: str | None = None) -> None:
        self._session = session
        self._problem = problem
        # the (aquarium, tree) files it was made from: what a recording of it must hold
        self.input_files: tuple[str | Path | None, str | Path | None] = (None, None)
        # called with the session before each step the view's loop runs (a playing demo)
        self.before_step: Callable[[Session], object] | None = None
        names = self.world.species_names()
        self.looks = species_looks(names, {sp.name: sp.appearance for sp in session.species})
        self._scenery = (
            world_tank_view(self.world),
            world_decorations(self.world),
            world_rest_places(self.world),
        )

    @classmethod
    def from_files(
        cls,
        aquarium: str | Path | None = None,
        tree: str | Path | None = None,
        seed: int | None = None,
        fish_count: int | None = None,
        steering_only: bool = False,
        fallback: bool = False,
    ) -> SessionSource:
        """The project's aquarium/species/trees (or the given files) as a live source.

        With ``fallback``, trees that cannot be loaded or built give a steering-only
        session whose :attr:`problem` says why (errors in the aquarium or species files
        still raise: without them there is nothing to show).
        """
        kwargs: dict[str, object] = {"steering_only": steering_only}
        if seed is not None:
            kwargs["seed"] = seed
        if fish_count is not None:
            kwargs["fish_count"] = fish_count
        try:
            source = cls(Session.from_files(aquarium, tree_path=tree, **kwargs))  # type: ignore[arg-type]
            source.input_files = (aquarium, tree)  # what a recording of it must hold
            return source
        except (LoadError, KeyError, ValueError) as exc:
            if not fallback or steering_only:
                raise
            problem = _describe(exc)
        kwargs["steering_only"] = True
        session = Session.from_files(aquarium, **kwargs)  # type: ignore[arg-type]
        return cls(session, f"behaviour trees not running: {problem}")

    # -- AquariumSource ---------------------------------------------------------------
    @property
    def session(self) -> Session:
        return self._session

    @property
    def problem(self) -> str | None:
        return self._problem

    @property
    def world(self) -> World:
        return self.session.world

    @property
    def tick(self) -> int:
        return self.session.tick

    @property
    def hour(self) -> float:
        return float(self.world.clock.hour)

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

    def drop_food(self, point: np.ndarray, count: int = 5, kind: str = "pellets") -> None:
        self.session.drop_food(np.asarray(point, float), count, kind)

    def food_refusal(self, count: int) -> str | None:
        return self.session.world.food.refusal(count)

    def tap_glass(self, point: np.ndarray, strength: float = 1.0) -> None:
        self.session.tap_glass(np.asarray(point, float), strength)

    def set_time_of_day(self, hour: float) -> None:
        self.session.set_time_of_day(hour)

    def describe_fish(self, fish: int) -> str:
        names = self.world.species_names()
        return f"#{fish} {names[int(self.world.fish.species[fish])]}"

    @property
    def paused(self) -> bool:
        """Whether an attached debugger holds the run (the view then stops stepping)."""
        debugger = self.session.debugger
        return debugger is not None and debugger.paused

    def step(self, debug: bool = False) -> None:
        if not self.paused:  # while paused only the debugger advances the run
            if self.before_step is not None:
                self.before_step(self.session)
            self.session.step(debug=debug)

    def run(self, seconds: float) -> None:
        if self.before_step is None:
            self.session.run(seconds)
            return
        for _ in range(int(round(seconds / self.world.dt))):
            self.step()

    def running_path(self, fish: int) -> list[str]:
        """Ids of the nodes the fish is running (root first), for the tree canvas."""
        if self.session.steering_only:
            return []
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
            action = "steering only" if self.session.steering_only else self.session.action_of(i)
            out[i] = (
                f"{names[int(species[i])]} #{i}: {action or '-'}\n"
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
            overlays = overlay_data(self.world, self.session.steering_debug(), bender, labels)
        frame = frame_input(
            self.world, self.looks, self._groups(), overlays, selected, self._scenery
        )
        frame.fish.groups.extend(self._unposed())
        frame.taps = self._recent_taps()
        return frame

    def _recent_taps(self) -> np.ndarray:
        """Taps on the glass still rippling: rows of x, y, z and age in seconds."""
        now, dt = self.session.time, self.world.dt
        rows = []
        for event in reversed(self.session.events):
            age = now - event.tick * dt
            if age >= RIPPLE_SECONDS:
                break
            if event.type == "tap":
                rows.append((*event.point, max(age, 0.0)))
        return np.array(rows, float).reshape(-1, 4)

    def _unposed(self) -> list[FishGroup]:
        """Fish of species without an animation pose yet (before the first step, or with
        animation off) drawn as straight spines along their heading."""
        f = self.world.fish
        out = []
        for s, sp in enumerate(self.session.species):
            rows = np.flatnonzero(f.species == s)
            if not rows.size or self.session.pose_of_species(s) is not None:
                continue
            along = np.linspace(0.0, 1.0, sp.spine.segments + 1)
            snouts = self.session.snouts(rows)
            back = f.forward[rows] * f.body_length[rows][:, None]
            joints = snouts[:, None, :] - along[None, :, None] * back[:, None, :]
            out.append(FishGroup(s, rows, joints))
        return out


def _describe(exc: BaseException) -> str:
    """The first located line of a load error, else the exception's message."""
    if isinstance(exc, LoadError):
        lines = exc.lines()
        more = f" (and {len(lines) - 1} more)" if len(lines) > 1 else ""
        return (lines[0] + more) if lines else str(exc)
    if isinstance(exc, KeyError) and exc.args:
        return str(exc.args[0])
    return str(exc) or type(exc).__name__
