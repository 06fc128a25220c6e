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

The radar runs once per step: each fish gets one neighbour list per flocking behaviour
of its profile, filtered by that behaviour's radius, field of view and species and
capped at its ``max_neighbours`` (fish without flocking get none), and candidate
obstacles are looked up once for the longest avoidance cylinder.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from weakref import WeakKeyDictionary

import numpy as np

from btstudio.sim.radar import NeighbourFilters, Radar
from btstudio.sim.vecmath import FloatArray, IntArray, einsum
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug
from btstudio.steering.profile import SteeringProfile
from btstudio.steering.run import run_kernels
from btstudio.steering.tables import ProfileTables, compiled


def neighbour_filters(tables: ProfileTables, profile_of: IntArray) -> NeighbourFilters:
    """Each fish's flocking filters (its profile's rows of the tables)."""
    return NeighbourFilters(
        tables.filter_radius[profile_of],
        tables.filter_cos_half[profile_of],
        tables.filter_kin[profile_of],
        tables.filter_cap[profile_of],
    )


_PROFILES: WeakKeyDictionary[
    SteeringSystem, tuple[ProfileTables, bytes, IntArray, list[int], NeighbourFilters]
]
_PROFILES = WeakKeyDictionary()
"""Per steering system, for its last tables and profile intents: each fish's profile,
the profiles in use and the neighbour filters (:meth:`SteeringSystem._profiles_of`)."""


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

    def _refresh(self, key: tuple[int, ...] | None = None) -> None:
        key = tuple(map(id, self.profiles)) if key is None else key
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

    def neighbour_radius(self, used: list[int]) -> float:
        """The largest flocking radius of the profiles ``used`` (0: none flocks): how far
        the numpy path's dense scan looks (:mod:`btstudio.steering.numpy_path`)."""
        facts = self.facts()
        return max(facts[u][0] for u in used)

    def obstacle_candidates(
        self, world: World, used: list[int], speed: FloatArray | None = None
    ) -> IntArray:
        """Candidate obstacle spheres per fish for the longest avoidance cylinder in use
        (``speed``: the fish's speeds, when the caller has them)."""
        facts = self.facts()
        reach = 0.0
        top_speed: float | None = None
        for u in used:
            cylinder = facts[u][1]
            if cylinder is not None:
                if top_speed is None:
                    top_speed = float((world.fish.speed if speed is None else speed).max())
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
        key = tuple(map(id, self.profiles))  # the profile objects in use, for both caches
        tables, draws = compiled(self.profiles, key)
        self._refresh(key)
        profile_of, used, filters = self._profiles_of(world, tables)
        f = world.fish
        lists = self.radar.flock_lists(f.position, f.forward, f.species, filters)
        velocity = np.ascontiguousarray(f.velocity, dtype=np.float64)
        speed = np.sqrt(einsum("ij,ij->i", velocity, velocity))
        candidates = self.obstacle_candidates(world, used, speed)
        out = run_kernels(
            world, tables, profile_of, lists, candidates, record, draws, (velocity, speed)
        )
        if record is not None:
            record.combined = out.copy()
            record.profile = profile_of.copy()
            record.corner_turn = world.fish.corner_turn.copy()
        return out, record

    def _profiles_of(
        self, world: World, tables: ProfileTables
    ) -> tuple[IntArray, list[int], NeighbourFilters]:
        """:meth:`profile_indices`, the profiles in use and :func:`neighbour_filters`,
        made again only when the tables or a fish's profile intent changed (most steps
        change neither). Kept outside the instance: snapshots and state hashes see none
        of it; do not write into the arrays."""
        intents = np.asarray(world.intents.profile, dtype=np.int64)
        raw = intents.tobytes()
        cached = _PROFILES.get(self)
        if cached is None or cached[0] is not tables or cached[1] != raw:
            profile_of = self.profile_indices(world)
            counts = np.bincount(profile_of, minlength=len(self.profiles))
            used = np.flatnonzero(counts).tolist()
            cached = (tables, raw, profile_of, used, neighbour_filters(tables, profile_of))
            _PROFILES[self] = cached
        return cached[2], cached[3], cached[4]

    def step(self, world: World, debug: bool = False) -> StepDebug | None:
        """One full step: steering forces, integration, food and clock."""
        force, record = self.forces(world, debug)
        world.integrate(force)
        world.advance()
        self.last_debug = record
        return record
