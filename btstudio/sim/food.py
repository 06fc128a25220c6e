"""Food: floating flakes and sinking pellets, dropped by the user, eaten by the fish.

Two kinds (the thesis separates floating food for surface feeders from sinking food for
bottom feeders, §5.5.3), their physics in :data:`KINDS`:

* **flakes** are scattered on the water surface, drift there for 15–40 s (seeded per
  flake), then soak up water and sink slowly (fluttering sideways) to the bottom;
* **pellets** sink from the drop point at ~3 cm/s and come to rest on the bottom.

Both slide off decoration spheres and lie on the bottom (y = their radius) once there.
Every item dies :attr:`FoodPellets.lifetime_s` after its drop if nobody ate it (it
rots); an eaten one dies at once (:meth:`FoodPellets.eat`).

Bounded live state (issue 15): at most :data:`FOOD_ALIVE_MAX` items are alive at once
(the ``food_alive`` limit of :mod:`btstudio.yamlio.limits`) —
a drop beyond it is refused with :class:`FoodLimitError` (:meth:`FoodPellets.refusal`
says why before trying). Items live in capacity-doubling arrays, so a drop is amortised
O(items dropped), never a re-stack of all food; dead rows are compacted away once they
outnumber the living. Compaction moves rows, so fish hold the stable :attr:`ident` of
their target (:meth:`FoodPellets.index_of` finds its row now), never a row index.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, overload

import numpy as np

from btstudio.sim.decoration import Obstacles
from btstudio.sim.tank import Tank
from btstudio.sim.vecmath import FloatArray, IntArray, einsum
from btstudio.yamlio.limits import FOOD_ALIVE_MAX

FOOD_KINDS = ("flakes", "pellets")
FLAKES, PELLETS = 0, 1
FOOD_LIFETIME_S = 600.0  # uneaten food rots away this long after its drop
_COMPACT_MIN = 64  # dead rows tolerated before a compaction is worth it


@dataclass(frozen=True)
class FoodKind:
    """The physics and food value of one kind of food."""

    name: str
    radius: float  # m
    sink_speed: float  # terminal sinking speed, m/s
    drift: float  # sideways random push (m/s per sqrt-ish second)
    nutrition: float  # food value in pellets (hunger removed = satiation x nutrition)
    float_s: tuple[float, float]  # seconds afloat at the surface before sinking
    eat_s: float  # seconds a fish takes to eat one
    spread: float  # scatter of a handful around the drop point, m


KINDS: tuple[FoodKind, ...] = (
    FoodKind("flakes", 0.003, 0.008, 0.006, 0.5, (15.0, 40.0), 0.4, 0.025),
    FoodKind("pellets", 0.002, 0.04, 0.004, 1.0, (0.0, 0.0), 1.0, 0.01),
)
KIND_RADIUS = np.array([k.radius for k in KINDS])
KIND_EAT_S = np.array([k.eat_s for k in KINDS])
_SINK = np.array([k.sink_speed for k in KINDS])
_DRIFT = np.array([k.drift for k in KINDS])


def kind_index(name: str) -> int:
    """The index of food kind ``name`` (ValueError naming the kinds if unknown)."""
    try:
        return FOOD_KINDS.index(name)
    except ValueError:
        raise ValueError(
            f"food kind must be one of {', '.join(FOOD_KINDS)}, got {name!r}"
        ) from None


class FoodLimitError(ValueError):
    """A drop would take the live food past :data:`FOOD_ALIVE_MAX`."""


_COLUMNS: dict[str, tuple[tuple[int, ...], Any]] = {
    "position": ((3,), np.float64),
    "velocity": ((3,), np.float64),
    "nutrition": ((), np.float64),
    "alive": ((), np.bool_),
    "settled": ((), np.bool_),
    "kind": ((), np.int64),
    "ident": ((), np.int64),
    "age": ((), np.float64),
    "sink_at": ((), np.float64),
    "holder": ((), np.int64),
}


class _Column:
    """The used rows ``[:size]`` of one capacity array (a view: writes go through)."""

    def __set_name__(self, owner: type, name: str) -> None:
        self.name = name

    @overload
    def __get__(self, obj: None, owner: type) -> _Column: ...
    @overload
    def __get__(self, obj: FoodPellets, owner: type) -> np.ndarray: ...
    def __get__(self, obj: FoodPellets | None, owner: type) -> np.ndarray | _Column:
        if obj is None:
            return self
        return obj.columns[self.name][: obj.size]


class FoodPellets:
    """All food items of a world, flakes and pellets (see the module docstring).

    Columns (views of the used rows): ``position``, ``velocity``, ``nutrition`` (pellets
    of food left), ``alive``, ``settled`` (lying on the bottom), ``kind`` (index into
    :data:`FOOD_KINDS`), ``ident`` (stable, increasing), ``age`` (s since the drop),
    ``sink_at`` (age at which a flake stops floating), ``holder`` (the fish eating it,
    -1 for none: the first to arrive holds it, see ``fish/leaves/feeding.py``).
    """

    position = _Column()
    velocity = _Column()
    nutrition = _Column()
    alive = _Column()
    settled = _Column()
    kind = _Column()
    ident = _Column()
    age = _Column()
    sink_at = _Column()
    holder = _Column()

    def __init__(self, lifetime_s: float = FOOD_LIFETIME_S, limit: int = FOOD_ALIVE_MAX) -> None:
        self.lifetime_s = lifetime_s
        self.limit = limit
        self.size = 0
        self.next_ident = 0
        self.columns: dict[str, np.ndarray] = {}
        self._allocate(0)

    def _allocate(self, capacity: int) -> None:
        old = self.columns
        self.columns = {}
        for name, (shape, dtype) in _COLUMNS.items():
            arr = np.zeros((capacity, *shape), dtype=dtype)
            if name == "holder":
                arr[:] = -1
            if name in old:
                arr[: self.size] = old[name][: self.size]
            self.columns[name] = arr

    def __len__(self) -> int:
        """Rows in use (living items and dead ones not yet compacted away)."""
        return self.size

    @property
    def radius(self) -> FloatArray:
        """Each item's radius (by kind)."""
        return KIND_RADIUS[self.kind]

    @property
    def alive_count(self) -> int:
        return int(self.alive.sum())

    def alive_indices(self) -> IntArray:
        return np.flatnonzero(self.alive)

    def index_of(self, ident: IntArray) -> IntArray:
        """The row of each living item ``ident`` now (-1 where eaten, rotten or -1)."""
        ident = np.asarray(ident, dtype=np.int64)
        ids = self.ident
        if not self.size:
            return np.full(ident.shape, -1, dtype=np.int64)
        row = np.minimum(np.searchsorted(ids, ident), self.size - 1)
        ok = (ident >= 0) & (ids[row] == ident) & self.alive[row]
        return np.where(ok, row, -1).astype(np.int64)

    def refusal(self, count: int) -> str | None:
        """Why a drop of ``count`` items would be refused now (None: it fits)."""
        alive = self.alive_count
        if alive + count <= self.limit:
            return None
        return (
            f"food refused: at most {self.limit} items may be in the water at once "
            f"({alive} now, {count} more asked)"
        )

    def drop(
        self,
        point: FloatArray | list[float],
        count: int,
        rng: np.random.Generator,
        tank: Tank,
        kind: str = "pellets",
    ) -> IntArray:
        """Drop ``count`` items of ``kind`` around ``point``; their idents.

        Pellets start at the point (clamped into the water); flakes are scattered on the
        surface above it. Raises :class:`FoodLimitError` past the live limit.
        """
        k = kind_index(kind)
        if count <= 0:
            return np.zeros(0, dtype=np.int64)
        why = self.refusal(count)
        if why is not None:
            raise FoodLimitError(why)
        spec = KINDS[k]
        centre = np.asarray(point, dtype=float).reshape(3)
        pos = centre + rng.normal(0.0, spec.spread, size=(count, 3))
        if k == FLAKES:
            pos[:, 1] = tank.size[1]
            low, high = spec.float_s
            sink_at = rng.uniform(low, high, count)
        else:
            sink_at = np.zeros(count)
        pos = tank.clamp_inside(pos, spec.radius)
        start = self.size
        if start + count > self.columns["alive"].shape[0]:
            self._allocate(max(16, 2 * (start + count)))
        self.size = start + count
        rows = slice(start, start + count)
        ids = np.arange(self.next_ident, self.next_ident + count, dtype=np.int64)
        self.next_ident += count
        self.position[rows] = pos
        self.velocity[rows] = 0.0
        self.nutrition[rows] = spec.nutrition
        self.alive[rows] = True
        self.settled[rows] = False
        self.kind[rows] = k
        self.ident[rows] = ids
        self.age[rows] = 0.0
        self.sink_at[rows] = sink_at
        self.holder[rows] = -1
        return ids

    def eat(self, index: int, amount: float = np.inf) -> float:
        """Remove up to ``amount`` nutrition from the item in row ``index``; what was eaten.

        A dead item (or a row out of range) yields 0; an emptied item dies.
        """
        if not 0 <= index < self.size or not self.alive[index]:
            return 0.0
        eaten = float(min(amount, self.nutrition[index]))
        self.nutrition[index] -= eaten
        if self.nutrition[index] <= 1e-12:
            self.alive[index] = False
            self.holder[index] = -1
        return eaten

    def step(self, dt: float, tank: Tank, obstacles: Obstacles, rng: np.random.Generator) -> None:
        """Float, sink, drift, slide off obstacles, settle on the bottom, rot, compact."""
        moving = np.flatnonzero(self.alive & ~self.settled)
        if moving.size:
            self._move(moving, dt, tank, obstacles, rng)
        live = self.alive
        self.age[live] += dt
        live &= self.age < self.lifetime_s
        dead = self.size - int(live.sum())
        if dead >= max(_COMPACT_MIN, self.size - dead):
            self.compact()

    def _move(
        self,
        moving: IntArray,
        dt: float,
        tank: Tank,
        obstacles: Obstacles,
        rng: np.random.Generator,
    ) -> None:
        kind = self.kind[moving]
        radius = KIND_RADIUS[kind]
        afloat = self.age[moving] < self.sink_at[moving]
        v = self.velocity[moving]
        target = np.zeros_like(v)
        target[:, 1] = np.where(afloat, 0.0, -_SINK[kind])
        v += (target - v) * min(1.0, dt / 0.5)
        v[:, [0, 2]] += rng.normal(0.0, 1.0, size=(moving.size, 2)) * (_DRIFT[kind] * dt)[:, None]
        v[afloat, 0] *= 1.0 - min(1.0, dt / 3.0)  # a floating flake's drift stays slow
        v[afloat, 2] *= 1.0 - min(1.0, dt / 3.0)
        p = self.position[moving] + v * dt
        p[afloat, 1] = tank.size[1]
        if len(obstacles):
            diff = p[:, None, :] - obstacles.centres[None, :, :]
            dist = np.sqrt(einsum("ijk,ijk->ij", diff, diff))
            depth = obstacles.radii[None, :] + radius[:, None] - dist
            hit = np.argmax(depth, axis=1)
            rows = np.flatnonzero(depth[np.arange(len(p)), hit] > 0)
            if rows.size:
                d = diff[rows, hit[rows]]
                n = d / np.maximum(dist[rows, hit[rows]], 1e-9)[:, None]
                p[rows] += n * depth[rows, hit[rows]][:, None]
                vn = einsum("ij,ij->i", v[rows], n)
                v[rows] -= n * np.minimum(vn, 0.0)[:, None]
        p = tank.clamp_inside(p, radius)
        landed = p[:, 1] <= radius + 1e-9
        v[landed] = 0.0
        self.position[moving] = p
        self.velocity[moving] = v
        self.settled[moving[landed]] = True

    def compact(self) -> None:
        """Drop the dead rows (living items keep their order and idents)."""
        keep = np.flatnonzero(self.alive)
        n = keep.size
        for name, arr in self.columns.items():
            used = arr[: self.size]
            arr[:n] = used[keep]
            arr[n : self.size] = -1 if name == "holder" else 0
        self.size = n

    def kinds_alive(self) -> IntArray:
        """The kind of each living item (in row order), for drawing."""
        return self.kind[self.alive]
