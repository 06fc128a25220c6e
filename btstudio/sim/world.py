"""The world: tank, obstacles, rest places, food, clock, fish arrays, intents, one RNG.

A :class:`World` is advanced in fixed steps of ``dt`` seconds. Steering (a layer above)
computes one force per fish; :meth:`World.integrate` applies it with water drag and
moves the fish; :meth:`World.advance` then moves the food and the clock. All randomness
comes from ``world.rng`` (one seeded ``numpy.random.Generator``), so the same seed and
the same inputs give the same run.

Motion model (thesis 5.1, 5.5.1): ``m dv/dt = F - k v`` with ``k = max_force / v_max``,
``v_max = max_speed * speed_factor`` - drag instead of a speed clamp, so under
``max_force`` the terminal speed is ``v_max``. The drag term is integrated implicitly
(``v' = (v + F dt / m) / (1 + k dt / m)``), which is stable for any step, then the
position by semi-implicit Euler. The fish faces its velocity (no turn-rate clamp); a fish
that stops keeps its last heading.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from btstudio.sim.aquarium import Aquarium, scaled_counts
from btstudio.sim.clock import Clock
from btstudio.sim.decoration import Decoration, Obstacles, RestPlace
from btstudio.sim.fish_state import FishState
from btstudio.sim.food import FoodPellets
from btstudio.sim.intents import Intents
from btstudio.sim.motion_kernels import integrate_fish, project_out
from btstudio.sim.radar_kernels import nearest_spheres
from btstudio.sim.species_params import BUILTIN_SPECIES, SpeciesPhysics
from btstudio.sim.tank import Tank
from btstudio.sim.vecmath import FloatArray, IntArray, einsum

PROVENANCE_WINDOW_S = 3.0  # time window of the provenance vector's moving average


class World:
    """The simulated aquarium (see the module docstring)."""

    def __init__(
        self,
        tank: Tank,
        obstacles: Obstacles,
        fish: FishState,
        species: Sequence[SpeciesPhysics],
        rng: np.random.Generator,
        dt: float = 1.0 / 30.0,
        rest_places: Sequence[RestPlace] = (),
        clock: Clock | None = None,
        food: FoodPellets | None = None,
        intents: Intents | None = None,
        provenance_window: float = PROVENANCE_WINDOW_S,
    ) -> None:
        if not dt > 0:
            raise ValueError("dt must be > 0")
        self.tank = tank
        self.obstacles = obstacles
        self.fish = fish
        self.species = list(species)
        self.rng = rng
        self.dt = float(dt)
        self.rest_places = tuple(rest_places)
        self.clock = clock or Clock()
        self.food = food or FoodPellets()
        self.intents = intents or Intents.empty(fish.n)
        self.provenance_a = min(1.0, self.dt / max(provenance_window, self.dt))
        self.projections = 0  # fish-steps the last line moved (see :meth:`integrate`)
        self._last_line: tuple[object, ...] | None = None  # _project's static arrays (a cache)

    # --- construction -------------------------------------------------------------

    @classmethod
    def from_aquarium(
        cls,
        aquarium: Aquarium,
        seed: int | None = None,
        fish_count: int | None = None,
        species_table: Mapping[str, SpeciesPhysics] | None = None,
    ) -> World:
        """A world for ``aquarium``; ``fish_count`` rescales the population.

        Species are looked up in ``species_table`` (default: the built-in table).
        Fish start at random free spots inside their depth band, swimming slowly in a
        random horizontal direction. Raises ``KeyError`` for an unknown species name.
        """
        table = dict(species_table or BUILTIN_SPECIES)
        rng = np.random.default_rng(aquarium.seed if seed is None else seed)
        total = aquarium.fish_count if fish_count is None else fish_count
        counts = scaled_counts(aquarium.population, total)
        names: list[str] = []
        for entry in aquarium.population:
            if entry.species not in table:
                raise KeyError(f"unknown species '{entry.species}'")
            if entry.species not in names:
                names.append(entry.species)
        species = [table[n] for n in names]
        index = np.concatenate(
            [
                np.full(c, names.index(e.species), dtype=np.int64)
                for e, c in zip(aquarium.population, counts, strict=True)
            ]
            or [np.zeros(0, dtype=np.int64)]
        )
        obstacles = Obstacles.from_decorations(aquarium.decorations)
        position = spawn_positions(aquarium.tank, obstacles, species, index, rng)
        heading = rng.uniform(0.0, 2.0 * np.pi, size=len(index))
        speed = np.array([s.max_speed for s in species])[index] * 0.3 if len(index) else 0.0
        velocity = np.stack([np.cos(heading), np.zeros_like(heading), np.sin(heading)], axis=1)
        velocity = velocity * np.reshape(speed, (-1, 1))
        wander = rng.normal(size=(len(index), 3))
        wander /= np.maximum(np.linalg.norm(wander, axis=1, keepdims=True), 1e-12)
        fish = FishState.create(index, species, position, velocity, wander)
        clock = Clock(day_length=aquarium.clock.day_length, start_hour=aquarium.clock.start_hour)
        return cls(
            aquarium.tank,
            obstacles,
            fish,
            species,
            rng,
            aquarium.dt,
            rest_places=aquarium.rest_places,
            clock=clock,
        )

    @classmethod
    def from_arrays(
        cls,
        positions: FloatArray | list[list[float]],
        velocities: FloatArray | list[list[float]] | None = None,
        species: SpeciesPhysics | Sequence[SpeciesPhysics] | None = None,
        species_index: IntArray | list[int] | None = None,
        tank: Tank | None = None,
        decorations: Sequence[Decoration] = (),
        seed: int = 0,
        dt: float = 1.0 / 30.0,
    ) -> World:
        """A world with fish exactly where given (tests, tools, scripted scenes).

        ``species`` defaults to the built-in neon tetra; ``species_index`` picks one per fish.
        Wander points start along each fish's heading.
        """
        pos = np.asarray(positions, dtype=float).reshape(-1, 3)
        n = len(pos)
        vel = np.zeros((n, 3)) if velocities is None else np.asarray(velocities, float)
        vel = vel.reshape(n, 3)
        if species is None:
            table: list[SpeciesPhysics] = [BUILTIN_SPECIES["neon_tetra"]]
        elif isinstance(species, SpeciesPhysics):
            table = [species]
        else:
            table = list(species)
        index = (
            np.zeros(n, dtype=np.int64)
            if species_index is None
            else np.asarray(species_index, dtype=np.int64)
        )
        fish = FishState.create(index, table, pos, vel, np.zeros((n, 3)))
        fish.wander = fish.forward.copy()
        return cls(
            tank or Tank(),
            Obstacles.from_decorations(decorations),
            fish,
            table,
            np.random.default_rng(seed),
            dt,
        )

    # --- stepping ------------------------------------------------------------------

    @property
    def time(self) -> float:
        return self.clock.time

    def max_speed_now(self) -> FloatArray:
        """Each fish's effective max speed this step (``max_speed * speed_factor``)."""
        return self.fish.max_speed * np.maximum(self.intents.speed_factor, 1e-3)

    def integrate(self, force: FloatArray) -> None:
        """Apply one steering force per fish for one step (drag, move, face, provenance).

        Compiled (:func:`btstudio.sim.motion_kernels.integrate_fish`); the fish get new
        arrays (nothing that holds the previous step's arrays sees them change).
        """
        f = self.fish
        force = np.ascontiguousarray(force, dtype=np.float64)
        velocity, position = np.empty_like(f.velocity), np.empty_like(f.position)
        forward, provenance = np.empty_like(f.forward), np.empty_like(f.provenance)
        integrate_fish(
            force,
            np.ascontiguousarray(f.velocity),
            np.ascontiguousarray(f.position),
            np.ascontiguousarray(f.forward),
            np.ascontiguousarray(f.provenance),
            f.mass,
            f.max_speed,
            f.max_force,
            np.ascontiguousarray(self.intents.speed_factor, dtype=np.float64),
            self.dt,
            self.provenance_a,
            velocity,
            position,
            forward,
            provenance,
        )
        self.projections += self._project(f.position, position, velocity)
        f.velocity, f.position, f.forward, f.provenance = velocity, position, forward, provenance

    def _project(self, before: FloatArray, position: FloatArray, velocity: FloatArray) -> int:
        """The last line (:func:`~btstudio.sim.motion_kernels.project_out`): a step that
        runs a fish into decoration or through the tank's walls stops at the surface,
        in place; returns how many fish it moved."""
        f, ob = self.fish, self.obstacles
        n, m = f.n, len(ob)
        if n == 0:
            return 0
        centres, radii, size, reach = self._last_line_arrays()
        if m:  # the spheres near each step's path: around its middle
            middle = (before + position) * 0.5
            moved = position - before
            step = float(np.sqrt(einsum("ij,ij->i", moved, moved).max()))
            bound = float(f.radius.max()) + reach + 0.5 * step
            near, _ = nearest_spheres(middle, centres, bound, min(8, m))
        else:
            near = np.zeros((n, 0), dtype=np.int64)
        before = np.ascontiguousarray(before, dtype=np.float64)
        return int(project_out(before, position, velocity, f.radius, near, centres, radii, size))

    def _last_line_arrays(self) -> tuple[FloatArray, FloatArray, FloatArray, float]:
        """The obstacles' centres and radii, the tank's size and the largest radius as
        :func:`project_out` takes them: static configuration, made again only when the
        obstacles or the tank are other objects."""
        ob, tank = self.obstacles, self.tank
        cached = self._last_line
        if cached is None or cached[0] is not ob or cached[1] is not tank:
            m = len(ob)
            if m:
                centres = np.ascontiguousarray(ob.centres, dtype=np.float64).reshape(m, 3)
                radii = np.ascontiguousarray(ob.radii, dtype=np.float64)
            else:
                centres, radii = np.zeros((0, 3)), np.zeros(0)
            cached = (ob, tank, centres, radii, tank.size, ob.max_radius)
            self._last_line = cached
        return cached[2], cached[3], cached[4], cached[5]  # type: ignore[return-value]

    def integrate_numpy(self, force: FloatArray) -> None:
        """:meth:`integrate` as array expressions (the kernel's test oracle)."""
        f = self.fish
        dt = self.dt
        k = f.max_force / self.max_speed_now()
        inv_m = 1.0 / f.mass
        v = (f.velocity + force * (dt * inv_m)[:, None]) / (1.0 + k * dt * inv_m)[:, None]
        displacement = v * dt
        before = f.position
        f.velocity = v
        f.position = f.position + displacement
        speed = np.sqrt(einsum("ij,ij->i", v, v))
        moving = speed > 1e-4 * f.max_speed
        f.forward = np.where(moving[:, None], v / np.maximum(speed, 1e-12)[:, None], f.forward)
        a = self.provenance_a
        f.provenance = displacement * a + f.provenance * (1.0 - a)
        # last, as in integrate: heading and provenance are the step's own
        self.projections += self._project(before, f.position, f.velocity)

    def advance(self) -> None:
        """Move the food and the clock on by one step (after :meth:`integrate`)."""
        if len(self.food):
            self.food.step(self.dt, self.tank, self.obstacles, self.rng)
        self.clock.advance(self.dt)

    def drop_food(
        self, point: FloatArray | list[float], count: int = 5, kind: str = "pellets"
    ) -> IntArray:
        """Drop ``count`` items of food ``kind`` at ``point`` (the feed tool); their idents.

        Raises :class:`~btstudio.sim.food.FoodLimitError` past the live-food limit."""
        return self.food.drop(point, count, self.rng, self.tank, kind)

    def species_names(self) -> list[str]:
        return [s.name for s in self.species]


def spawn_positions(
    tank: Tank,
    obstacles: Obstacles,
    species: Sequence[SpeciesPhysics],
    index: IntArray,
    rng: np.random.Generator,
    tries: int = 200,
) -> FloatArray:
    """Random positions inside each fish's depth band, clear of walls and obstacles."""
    n = len(index)
    if n == 0:
        return np.zeros((0, 3))
    radius = np.array([s.radius for s in species])[index]
    low = np.array([s.band_low for s in species])[index] * tank.height
    high = np.array([s.band_high for s in species])[index] * tank.height
    margin = radius * 2.0 + 0.01
    size = tank.size
    pos = np.zeros((n, 3))
    todo = np.arange(n)
    for _ in range(tries):
        m = margin[todo]
        lo_y = np.clip(low[todo], m, size[1] - m)
        hi_y = np.clip(high[todo], lo_y, size[1] - m)
        u = rng.random((todo.size, 3))
        pos[todo, 0] = m + u[:, 0] * np.maximum(size[0] - 2 * m, 0.0)
        pos[todo, 1] = lo_y + u[:, 1] * (hi_y - lo_y)
        pos[todo, 2] = m + u[:, 2] * np.maximum(size[2] - 2 * m, 0.0)
        if not len(obstacles):
            return pos
        clear = obstacles.penetration(pos[todo], radius[todo] + 0.01) <= 0.0
        todo = todo[~clear]
        if not todo.size:
            break
    return pos
