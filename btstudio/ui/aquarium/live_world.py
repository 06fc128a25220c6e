"""A live aquarium run (Qt-free): world, steering and per-species animation at a fixed step.

:class:`LiveAquarium` is what the aquarium view and ``btstudio shot`` drive when no
engine session is given: it loads an aquarium file and the species files, swims every
fish under its species' default steering profile, animates the spines every step, and
implements the user tools (food drops, glass taps) as recorded events, so a run is
reproducible from its seed and its event list (:meth:`replay`). An engine session that
ticks the behaviour trees plugs in through the same small protocol (``dt``, ``step``,
``frame``, ``drop_food``, ``tap_glass``, ``fish_radii``).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from btstudio.anim.fins import FinParams
from btstudio.anim.locomotion import Locomotion, LocomotionDebug, Pose
from btstudio.anim.spine_params import SpineParams
from btstudio.fish.species import Species, load_species_dir
from btstudio.project_files import DEFAULT_AQUARIUM, SPECIES_DIR
from btstudio.render.frame import FrameInput
from btstudio.render.from_world import decorations as world_decorations
from btstudio.render.from_world import frame_input, overlay_data, species_looks
from btstudio.render.from_world import rest_places as world_rest_places
from btstudio.render.from_world import tank_view as world_tank_view
from btstudio.render.overlays import OverlaySelection
from btstudio.sim.aquarium_file import load_aquarium
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug
from btstudio.steering.defaults import default_profiles
from btstudio.steering.system import SteeringSystem

TAP_SECONDS = 2.5


@dataclass(frozen=True)
class UserEvent:
    """A recorded user action: applied before simulation step ``step``."""

    step: int
    kind: str  # "food" | "tap"
    point: tuple[float, float, float]
    strength: float = 1.0


class LiveAquarium:
    """World + steering + animation of one aquarium, stepped at ``dt`` (see module doc)."""

    def __init__(
        self,
        aquarium: str | Path | None = None,
        seed: int | None = None,
        fish_count: int | None = None,
        species_dir: str | Path | None = None,
    ) -> None:
        spec = load_aquarium(Path(aquarium) if aquarium else DEFAULT_AQUARIUM)
        self.world = World.from_aquarium(spec, seed=seed, fish_count=fish_count)
        self.species: dict[str, Species] = {}
        folder = Path(species_dir) if species_dir else SPECIES_DIR
        if folder.is_dir():
            self.species = load_species_dir(folder)
        names = self.world.species_names()
        self.looks = species_looks(names, {n: s.appearance for n, s in self.species.items()})
        self.steering = SteeringSystem(default_profiles())
        self.default_profile = self._default_profiles(names)
        self.world.intents.profile[:] = self.default_profile
        self.locomotion: list[tuple[int, np.ndarray, Locomotion]] = []
        f = self.world.fish
        for s, name in enumerate(names):
            idx = np.nonzero(f.species == s)[0]
            sp = self.species.get(name)
            spine = sp.spine if sp is not None else SpineParams()
            fins = sp.fins if sp is not None else FinParams()
            anim_seed = [int(self.world.rng.integers(1 << 30)), s]
            loco = Locomotion(
                spine,
                fins,
                np.random.default_rng(anim_seed),
                body_lengths=f.body_length[idx],
                positions=f.position[idx],
                forwards=f.forward[idx],
            )
            self.locomotion.append((s, idx, loco))
        self.poses: list[tuple[int, np.ndarray, Pose]] = []
        self.step_index = 0
        self.events: list[UserEvent] = []
        self._pending: list[UserEvent] = []
        self._flee_until = np.zeros(f.n)
        self._scenery = (
            world_tank_view(self.world),
            world_decorations(self.world),
            world_rest_places(self.world),
        )
        self.last_debug: StepDebug | None = None
        self._animate()

    # -- set-up -------------------------------------------------------------------
    def _default_profiles(self, names: list[str]) -> np.ndarray:
        index = {n: self.steering.index_of(n) for n in self.steering.names()}
        per_species = []
        for name in names:
            sp = self.species.get(name)
            profile = "roam"
            if sp is not None:
                if sp.schooling.get("schools"):
                    profile = "school"
                elif sp.depth_band[1] <= 0.35:
                    profile = "bottom"
                elif sp.rivalry.get("territorial"):
                    profile = "territorial"
            per_species.append(index.get(profile, 0))
        return np.asarray(per_species, np.int64)[self.world.fish.species]

    @property
    def dt(self) -> float:
        return self.world.dt

    @property
    def time(self) -> float:
        return self.world.time

    @property
    def tank_size(self) -> np.ndarray:
        return self.world.tank.size

    def fish_radii(self) -> np.ndarray:
        return self.world.fish.radius

    # -- user tools (recorded) ---------------------------------------------------------
    def drop_food(self, point: np.ndarray, count: int = 6) -> None:
        """Drop food at ``point`` before the next step (recorded)."""
        self._pending.append(UserEvent(self.step_index, "food", _point(point), float(count)))

    def tap_glass(self, point: np.ndarray, strength: float = 1.0) -> None:
        """Knock on the glass at ``point`` before the next step (recorded)."""
        self._pending.append(UserEvent(self.step_index, "tap", _point(point), float(strength)))

    def _apply(self, event: UserEvent) -> None:
        self.events.append(UserEvent(self.step_index, event.kind, event.point, event.strength))
        point = np.asarray(event.point, float)
        if event.kind == "food":
            self.world.drop_food(point, int(event.strength))
            return
        f = self.world.fish
        reach = 0.2 + 0.25 * event.strength
        near = np.linalg.norm(f.position - point, axis=1) < reach
        self.world.intents.flee_target[near] = point
        self.world.intents.profile[near] = self.steering.index_of("flee")
        self.world.intents.speed_factor[near] = 1.0 + 0.6 * min(event.strength, 2.0)
        self._flee_until[near] = self.world.time + TAP_SECONDS * max(event.strength, 0.5)

    def replay(self, events: list[UserEvent], steps: int) -> None:
        """Run ``steps`` steps applying ``events`` at their recorded step numbers."""
        queue = sorted(events, key=lambda e: e.step)
        for _ in range(steps):
            while queue and queue[0].step <= self.step_index:
                self._pending.append(queue.pop(0))
            self.step()

    # -- stepping ---------------------------------------------------------------------
    def step(self, debug: bool = False) -> None:
        """One fixed simulation step (events, steering, integration, animation)."""
        for event in self._pending:
            self._apply(event)
        self._pending.clear()
        calm = (self._flee_until > 0) & (self._flee_until <= self.world.time)
        if calm.any():
            intents = self.world.intents
            intents.flee_target[calm] = np.nan
            intents.profile[calm] = self.default_profile[calm]
            intents.speed_factor[calm] = 1.0
            self._flee_until[calm] = 0.0
        self.last_debug = self.steering.step(self.world, debug=debug)
        self._animate()
        self.step_index += 1

    def _animate(self) -> None:
        f = self.world.fish
        self.poses = []
        for s, idx, loco in self.locomotion:
            if len(idx):
                pose = loco.update(f.position[idx], f.velocity[idx], f.forward[idx], self.world.dt)
                self.poses.append((s, idx, pose))

    def run(self, seconds: float) -> None:
        for _ in range(int(round(seconds / self.dt))):
            self.step()

    # -- frames -------------------------------------------------------------------------
    def frame(
        self, selection: OverlaySelection | None = None, selected: int | None = None
    ) -> FrameInput:
        """The frame to draw; overlay data only when ``selection`` enables overlays."""
        overlays = None
        if selection is not None and selection.enabled:
            if self.last_debug is None or self.last_debug.n != self.world.fish.n:
                self.last_debug = self._debug_without_side_effects()
            species = self.world.fish.species
            wanted = selection.fish_indices(species, selected)
            bender = self._bender(wanted) if "bender" in selection.enabled else None
            labels = self._labels(wanted) if "labels" in selection.enabled else None
            overlays = overlay_data(self.world, self.last_debug, bender, labels)
        return frame_input(self.world, self.looks, self.poses, overlays, selected, self._scenery)

    def _debug_without_side_effects(self) -> StepDebug | None:
        """The debug record of the current state, leaving the run exactly as it was."""
        fish = self.world.fish.copy()
        rng_state = self.world.rng.bit_generator.state
        record = self.steering.forces(self.world, debug=True)[1]
        self.world.fish = fish
        self.world.rng.bit_generator.state = rng_state
        return record

    def _bender(self, wanted: np.ndarray) -> dict[int, LocomotionDebug]:
        out = {}
        for _, idx, loco in self.locomotion:
            local = {int(g): i for i, g in enumerate(idx)}
            for g in wanted:
                if int(g) in local:
                    out[int(g)] = loco.debug(local[int(g)])
        return out

    def _labels(self, wanted: np.ndarray) -> list[str]:
        """Label text per fish (its steering profile); only the ``wanted`` fish, whose
        labels are drawn, are formatted — the rest stay empty."""
        names = self.steering.names()
        f = self.world.fish
        sp = self.world.species_names()
        out = [""] * f.n
        for i in wanted.tolist():
            out[i] = f"{sp[f.species[i]]} #{i}: {names[int(self.world.intents.profile[i])]}"
        return out


def _point(p: np.ndarray) -> tuple[float, float, float]:
    a = np.asarray(p, float).reshape(3)
    return (float(a[0]), float(a[1]), float(a[2]))
