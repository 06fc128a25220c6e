"""The fish's world as the behaviour-tree leaves see it (``ctx.world``).

:class:`FishWorld` wraps the simulation :class:`~btstudio.sim.world.World` (positions,
food, rest places, clock, steering intents) and adds what the fish layer owns: needs,
perceived threats, per-fish traits from the species files, the navigator, per-step
perception caches, and the fish's "brain" arrays — current food target, rival, rest
place, partner and home (:mod:`btstudio.fish.territory`), display intensity — plus
event counters (food eaten, flee events, chases, feints, displays, courtships).

A tree is shared by the fish of one or more species; its agents are numbered 0..k-1.
:class:`TreeView` is what the engine passes as ``ctx.world`` when ticking one tree: it
maps the tree's agent indices to world fish indices (``view.fish[agents]``) and the
tree's steering profile names to the steering system's profile indices.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from btstudio.fish.navigation import FlowField, Navigator
from btstudio.fish.needs import Needs
from btstudio.fish.perception import Perception
from btstudio.fish.species import Species
from btstudio.fish.territory import assign_homes, assign_partners
from btstudio.fish.threat import Threats
from btstudio.fish.traits import Traits
from btstudio.sim.world import World

IntArray = np.ndarray
CHASER_THREAT = 0.15  # threat a chased fish feels from its chaser (raises stress, no panic)
DISPLAY_EASE = 0.3  # seconds: fins spread and fold over about this time


class FishWorld:
    """Simulation world plus the fish layer's per-fish state (see the module docstring)."""

    def __init__(
        self,
        sim: World,
        species: Sequence[Species],
        rng: np.random.Generator,
        navigator: Navigator | None = None,
    ) -> None:
        self.sim = sim
        n = sim.fish.n
        self.species = tuple(species)
        self.traits = Traits(self.species, sim.fish.species)
        self.needs = Needs(n, rng)
        self.threats = Threats(n)
        self.navigator = navigator or Navigator(clearance=0.02)
        social = [bool(sp.schooling["schools"] or sp.rivalry["territorial"]) for sp in species]
        self.perception = Perception(sim.fish.species, np.asarray(social, dtype=bool))
        spread = self.traits["rivalry.strength_spread"]
        self.strength = self.traits["rivalry.strength"] * (1.0 + spread * rng.uniform(-1, 1, n))
        self.food_target = np.full(n, -1, dtype=np.int64)  # a food item's ident
        self.rival = np.full(n, -1, dtype=np.int64)
        self.rest_place = np.full(n, -1, dtype=np.int64)
        self.rest_point = np.full((n, 3), np.nan)
        self.chasing = np.zeros(n, dtype=bool)
        self.partner = assign_partners(
            sim.fish.species, self.traits.of_species("rivalry.pairs") > 0.5
        )
        territorial = self.traits.of_species("rivalry.territorial") > 0.5
        self.home = assign_homes(
            sim.fish.position,
            sim.fish.species,
            territorial,
            self.partner,
            sim.rest_places,
            sim.tank.height,
        )
        self.display = np.zeros(n)  # fins spread, broadside: 0..1, eased toward the target
        self.display_target = np.zeros(n)  # set by the display and courtship actions
        self.counters = {
            name: np.zeros(n, dtype=np.int64)
            for name in ("food_eaten", "flee_events", "chases", "feints", "displays", "courtships")
        }
        self._rest_kind = np.array([p.kind for p in sim.rest_places], dtype=object)
        self._rest_pos = np.array([p.position for p in sim.rest_places], dtype=float).reshape(-1, 3)
        self._rest_radius = np.array([p.radius for p in sim.rest_places], dtype=float)
        self._layout_ready = False
        self.begin_step()

    # -- per step ------------------------------------------------------------------

    @property
    def n(self) -> int:
        return self.sim.fish.n

    @property
    def time(self) -> float:
        return self.sim.clock.time

    @property
    def hour(self) -> float:
        return self.sim.clock.hour

    def begin_step(self) -> None:
        """Refresh perception for a new step: threats felt now, fresh spatial caches."""
        f = self.sim.fish
        self.perception.invalidate(f.position)
        self.threats.perceive(self.time, f.position, self.traits["panic.reach"])
        chasers = np.flatnonzero(self.chasing & (self.rival >= 0))
        if chasers.size:
            victims = self.rival[chasers]
            d = np.linalg.norm(f.position[victims] - f.position[chasers], axis=1)
            reach = 2.0 * self.traits["rivalry.rival_radius"][chasers]
            near = d < reach
            self.threats.add(
                victims[near], np.full(int(near.sum()), CHASER_THREAT), f.position[chasers][near]
            )
        self._layout_ready = False  # re-check the layout digest at the first field use

    def end_step(self) -> None:
        """Advance the needs by one step (after the fish moved)."""
        f = self.sim.fish
        active = self.traits.active_hours(self.hour)
        speed_fraction = f.speed / np.maximum(f.max_speed, 1e-9)
        self.needs.step(self.sim.dt, self.traits, active, self.threats.level, speed_fraction)
        ease = min(1.0, self.sim.dt / DISPLAY_EASE)
        self.display += (self.display_target - self.display) * ease

    # -- questions leaves ask --------------------------------------------------------

    def active(self, fish: IntArray) -> np.ndarray:
        """True where the fish's species is inside its active hours now."""
        return self.traits.active_hours(self.hour)[fish]

    def interest_radius(self, fish: IntArray) -> np.ndarray:
        """How far each fish will go for food now: shrinks as the fish is sated."""
        t = self.traits
        hunger = self.needs.hunger[fish]
        sated = t["feeding.min_hunger"][fish]
        span = np.clip((hunger - sated) / np.maximum(1.0 - sated, 1e-9), 0.0, 1.0)
        radius = t["feeding.interest_radius"][fish] * span ** t["feeding.radius_exponent"][fish]
        schooled = self.traits.flag("schooling.schools")[fish] & (
            hunger < t["feeding.school_leave_hunger"][fish]
        )
        return np.where(schooled, np.minimum(radius, t["schooling.lost_radius"][fish]), radius)

    def rest_places_of(self, kind: str) -> np.ndarray:
        """Indices of rest places of ``kind``."""
        return (
            np.flatnonzero(self._rest_kind == kind)
            if self._rest_kind.size
            else np.zeros(0, dtype=np.int64)
        )

    def rest_place_position(self, index: IntArray) -> np.ndarray:
        return self._rest_pos[index]

    def rest_place_radius(self, index: IntArray) -> np.ndarray:
        return self._rest_radius[index]

    @property
    def rest_place_radii(self) -> np.ndarray:
        """The radius of every rest place (do not write into it)."""
        return self._rest_radius

    def flow_field(self, place: int) -> FlowField:
        """The navigation field toward rest place ``place``.

        Once per step (at the first use) the layout digest is compared with the grid's;
        when decoration moved, grid and fields are rebuilt.
        """
        if not self._layout_ready:
            obs = self.sim.obstacles
            size = self.sim.tank.size
            if not self.navigator.same_layout(size, obs.centres, obs.radii):  # else no digest
                # cells of 2.5 cm, coarser in huge tanks so the grid stays under ~60k cells
                self.navigator.cell = max(0.025, float(np.prod(size) / 60000.0) ** (1.0 / 3.0))
                self.navigator.update_layout(size, obs.centres, obs.radii)
            self._layout_ready = True
        return self.navigator.field_to(self._rest_pos[place])

    def flow_tables(self) -> tuple[np.ndarray, np.ndarray]:
        """The ``next_cell`` grids of every rest place's flow field stacked (shape
        (places, nx, ny, nz, 3)) and the grid's cell size, for the compiled
        GoToRestPlace (the navigator keeps them until the layout changes)."""
        if not len(self._rest_radius):
            return np.zeros((1, 1, 1, 1, 3), dtype=np.int64), np.ones(3)
        grid = self.flow_field(0).grid  # the step's layout check
        return self.navigator.stacked_next_cells(self._rest_pos), grid.cell_size

    def prepare_navigation(self) -> None:
        """Build the flow fields of every rest place now (instead of at first use)."""
        for place in range(len(self._rest_radius)):
            self.flow_field(place)

    def layout_changed(self) -> None:
        """Decoration moved: the navigator re-checks the layout at next use."""
        self._layout_ready = False

    def tree_view(self, fish: IntArray, profiles: Mapping[str, int]) -> TreeView:
        return TreeView(self, np.asarray(fish, dtype=np.int64), dict(profiles))


class TreeView:
    """``ctx.world`` for one tree: agent index → fish index, profile name → index."""

    def __init__(self, base: FishWorld, fish: IntArray, profiles: dict[str, int]) -> None:
        self.base = base
        self.fish = fish
        self.profiles = profiles

    def profile(self, name: str) -> int:
        """The steering profile index of ``name``; KeyError names the missing profile."""
        try:
            return self.profiles[name]
        except KeyError:
            raise KeyError(f"steering profile '{name}' is not defined in the tree") from None
