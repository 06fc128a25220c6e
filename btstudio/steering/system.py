"""The steering system: profiles, the per-step radar pass, combining, integration.

Each fish swims under the profile ``world.intents.profile[i]`` (an index into
:attr:`SteeringSystem.profiles`; use :meth:`SteeringSystem.index_of` to map names). The
profiles are compiled into flat tables (:mod:`steering.tables`) and one compiled pass
(:mod:`steering.kernels`) computes every fish under its own profile, so a step is a
handful of kernel calls whatever the mix of profiles::

    system = SteeringSystem(default_profiles())
    world.intents.profile[:] = system.index_of("school")
    system.step(world)              # radar -> behaviours -> combiner -> integrate -> food/clock
    dbg = system.step(world, debug=True)   # the same, plus a StepDebug for overlays

The radar runs once per step, each fish looking as far as its own profile's flocking
behaviours need (fish without flocking get no neighbours), and candidate obstacles are
looked up once for the longest avoidance cylinder.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from btstudio.sim.radar import Radar
from btstudio.sim.vecmath import FloatArray, IntArray
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug
from btstudio.steering.profile import SteeringProfile
from btstudio.steering.run import run_kernels
from btstudio.steering.tables import ProfileTables, compiled

PER_FISH_RADIUS_FROM = 300  # fish; below, one radar query per radius costs more than it saves


class SteeringSystem:
    """Computes every fish's steering force from its profile and moves the world."""

    def __init__(
        self,
        profiles: Mapping[str, SteeringProfile] | Iterable[SteeringProfile],
        radar: Radar | None = None,
    ) -> None:
        self.profiles: list[SteeringProfile] = []
        self.radar = radar or Radar()
        self.last_debug: StepDebug | None = None
        self._facts_key: tuple[int, ...] | None = None
        self._facts_cache: list[tuple[float, tuple[float, float] | None]] = []
        self.set_profiles(profiles)

    def set_profiles(
        self, profiles: Mapping[str, SteeringProfile] | Iterable[SteeringProfile]
    ) -> None:
        """Replace profiles by name (hot reload); existing names keep their index.

        New names are appended; a profile missing from ``profiles`` keeps its slot and old
        definition, so the indices intents hold stay valid.
        """
        items = list(profiles.values()) if isinstance(profiles, Mapping) else list(profiles)
        if not items:
            raise ValueError("a steering system needs at least one profile")
        by_name = {p.name: p for p in items}
        merged = [by_name.pop(p.name, p) for p in self.profiles]
        merged.extend(by_name.values())
        self.profiles = merged

    def facts(self) -> list[tuple[float, tuple[float, float] | None]]:
        """Per profile: neighbour radius and ``(min_length, look_ahead)`` of its obstacle
        avoidance (``None`` without one); recomputed when the profile list changes."""
        self._refresh()
        return self._facts_cache

    def tables(self) -> ProfileTables:
        """The compiled tables of the current profile list (see :mod:`steering.tables`)."""
        return compiled(self.profiles)[0]

    def _refresh(self) -> None:
        key = tuple(id(p) for p in self.profiles)
        if self._facts_key != key:
            facts: list[tuple[float, tuple[float, float] | None]] = []
            for p in self.profiles:
                entry = p.entry("obstacle_avoidance")
                cylinder = (
                    None
                    if entry is None
                    else (float(entry.param("min_length")), float(entry.param("look_ahead")))
                )
                facts.append((p.neighbour_radius(), cylinder))
            self._facts_cache, self._facts_key = facts, key

    def names(self) -> list[str]:
        return [p.name for p in self.profiles]

    def index_of(self, name: str) -> int:
        """Index of profile ``name`` (raises ``KeyError`` naming the known profiles)."""
        for i, p in enumerate(self.profiles):
            if p.name == name:
                return i
        raise KeyError(f"unknown steering profile '{name}' (known: {', '.join(self.names())})")

    def profile_indices(self, world: World) -> IntArray:
        """Each fish's profile index (out-of-range intents fall back to profile 0)."""
        profile_of = np.asarray(world.intents.profile, dtype=np.int64)
        return np.where((profile_of >= 0) & (profile_of < len(self.profiles)), profile_of, 0)

    def neighbour_radius(
        self, world: World, profile_of: IntArray, used: list[int]
    ) -> float | FloatArray:
        """How far each fish looks for neighbours this step (0: no profile in use flocks).

        Each fish looks as far as its own profile needs (see :meth:`Radar.neighbours`);
        the answers are the same, so small populations keep one radius for everyone.
        """
        facts = self.facts()
        radii = [facts[u][0] for u in used]
        radius = max(radii)
        if radius > 0 and min(radii) < radius and world.fish.n >= PER_FISH_RADIUS_FROM:
            return self.tables().radius[profile_of]
        return radius

    def obstacle_candidates(self, world: World, used: list[int]) -> IntArray:
        """Candidate obstacle spheres per fish for the longest avoidance cylinder in use."""
        facts = self.facts()
        reach = 0.0
        top_speed: float | None = None
        for u in used:
            cylinder = facts[u][1]
            if cylinder is not None:
                if top_speed is None:
                    top_speed = float(world.fish.speed.max())
                reach = max(reach, cylinder[0] + cylinder[1] * top_speed)
        if reach > 0 and len(world.obstacles):
            reach += float(world.fish.radius.max())
            return self.radar.spheres_near(world.fish.position, world.obstacles, reach)
        return np.zeros((world.fish.n, 0), dtype=np.int64)

    def forces(self, world: World, debug: bool = False) -> tuple[FloatArray, StepDebug | None]:
        """The combined steering force of every fish, and the debug record if asked."""
        n = world.fish.n
        record = StepDebug.empty(n) if debug else None
        if n == 0:
            return np.zeros((0, 3)), record
        profile_of = self.profile_indices(world)
        used = np.flatnonzero(np.bincount(profile_of, minlength=len(self.profiles))).tolist()
        radius = self.neighbour_radius(world, profile_of, used)
        lists = None
        if (radius > 0) if isinstance(radius, float) else radius.max() > 0:
            lists = self.radar.neighbour_lists(world.fish.position, radius)
        candidates = self.obstacle_candidates(world, used)
        tables, draws = compiled(self.profiles)
        out = run_kernels(world, tables, profile_of, lists, candidates, record, draws)
        if record is not None:
            record.combined = out.copy()
            record.profile = profile_of.copy()
            record.corner_turn = world.fish.corner_turn.copy()
        return out, record

    def step(self, world: World, debug: bool = False) -> StepDebug | None:
        """One full step: steering forces, integration, food and clock."""
        force, record = self.forces(world, debug)
        world.integrate(force)
        world.advance()
        self.last_debug = record
        return record
