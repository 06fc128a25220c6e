"""The steering system: profiles, the per-step radar pass, combining, integration.

Each fish swims under the profile ``world.intents.profile[i]`` (an index into
:attr:`SteeringSystem.profiles`; use :meth:`SteeringSystem.index_of` to map names). A
step groups the fish by profile and evaluates each group's priority table vectorised, so
different profiles for different fish cost one pass per profile, not per fish::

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
from btstudio.sim.vecmath import FloatArray
from btstudio.sim.world import World
from btstudio.steering.combiners import combine_profiles
from btstudio.steering.context import SteerContext
from btstudio.steering.debug import StepDebug
from btstudio.steering.profile import SteeringProfile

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

    def _facts(self) -> list[tuple[float, tuple[float, float] | None]]:
        """Per profile: neighbour radius and ``(min_length, look_ahead)`` of its obstacle
        avoidance (``None`` without one); recomputed when the profile list changes."""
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
        return self._facts_cache

    def names(self) -> list[str]:
        return [p.name for p in self.profiles]

    def index_of(self, name: str) -> int:
        """Index of profile ``name`` (raises ``KeyError`` naming the known profiles)."""
        for i, p in enumerate(self.profiles):
            if p.name == name:
                return i
        raise KeyError(f"unknown steering profile '{name}' (known: {', '.join(self.names())})")

    def forces(self, world: World, debug: bool = False) -> tuple[FloatArray, StepDebug | None]:
        """The combined steering force of every fish, and the debug record if asked."""
        n = world.fish.n
        record = StepDebug.empty(n) if debug else None
        out = np.zeros((n, 3))
        if n == 0:
            return out, record
        profile_of = np.asarray(world.intents.profile, dtype=np.int64)
        profile_of = np.where((profile_of >= 0) & (profile_of < len(self.profiles)), profile_of, 0)
        used = np.unique(profile_of).tolist()
        facts = self._facts()
        radii = [facts[u][0] for u in used]
        radius = max(radii)
        scan = None
        if radius > 0:
            # each fish looks as far as its own profile needs (see Radar.neighbours);
            # the answers are the same, so small populations keep the one query
            per_fish: float | FloatArray = radius
            if min(radii) < radius and n >= PER_FISH_RADIUS_FROM:
                per_fish = np.array([f[0] for f in facts])[profile_of]
            scan = self.radar.neighbours(world.fish.position, per_fish)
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
            obstacle_index, _ = self.radar.obstacles_near(
                world.fish.position, world.obstacles, reach
            )
        else:
            obstacle_index = np.zeros((n, 0), dtype=np.int64)
        ctx = SteerContext.build(world, scan, obstacle_index, record)
        out[:] = combine_profiles(ctx, np.arange(n), profile_of, self.profiles)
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
