"""Getting to rest places: an occupancy grid of the tank and a flow field per goal.

The thesis left path finding to rest places open (SEED-NOTES §6). Steering alone gets a
fish stuck in dead ends among decoration: seeking a place behind a rock drives it into
the rock, obstacle avoidance pushes it back, and it oscillates. Here:

1. :class:`NavGrid` voxelises the tank (cells of ``cell`` metres). A cell is *free* when
   its centre keeps ``clearance`` from every obstacle sphere and from the walls, bottom
   and surface. Free cells are linked to their 26 neighbours (edge length = centre
   distance; a diagonal move is allowed only when the axis-aligned cells it cuts past
   are free too, so paths never squeeze through a blocked corner).
2. :meth:`NavGrid.flow_field` runs Dijkstra (scipy's csgraph) from the goal's cell over
   that graph: the geodesic distance to the goal from every free cell. A geodesic
   distance field has no local minima other than the goal, so a fish that always heads
   for the neighbouring cell with the smallest distance cannot get trapped in a dead
   end. Each cell stores the unit direction toward that best neighbour; cells that are
   blocked (a fish pushed inside the clearance margin) point toward the nearest free
   cell, so a fish that strayed there first gets out.
3. :class:`Navigator` caches one field per rest place and rebuilds the grid and its
   fields whenever the tank layout (the obstacle spheres) changes.

Fish query a field with :meth:`FlowField.lookup` — one vectorised gather per step —
and steer toward ``position + direction × lookahead``.
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass, field
from itertools import product
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # scipy is imported where it is used: validating a tree never needs it
    from scipy import sparse

_OFFSETS = np.array([o for o in product((-1, 0, 1), repeat=3) if o != (0, 0, 0)], dtype=np.int64)


def _partial_steps(off: np.ndarray) -> list[np.ndarray]:
    """The offsets strictly between 0 and a diagonal ``off`` (each axis 0 or off's)."""
    axes = np.nonzero(off)[0]
    steps = []
    for mask in product((0, 1), repeat=len(axes)):
        if 0 < sum(mask) < len(axes):
            sub = np.zeros(3, dtype=np.int64)
            for axis, use in zip(axes, mask, strict=True):
                sub[axis] = off[axis] * use
            steps.append(sub)
    return steps


@dataclass
class FlowField:
    """Geodesic distance to one goal and the direction to follow, per grid cell."""

    grid: NavGrid
    goal: np.ndarray  # (3,) metres
    distance: np.ndarray  # (nx, ny, nz) metres along free cells; inf where unreachable
    direction: np.ndarray  # (nx, ny, nz, 3) unit vectors (zero at the goal cell)
    next_cell: np.ndarray  # (nx, ny, nz, 3) grid index of the cell to go to next

    def waypoint(self, positions: np.ndarray, steps: int = 1) -> np.ndarray:
        """The centre of the cell ``steps`` moves ahead on the path from each position.

        Moving from cell centre to cell centre never cuts past a blocked cell (the grid
        only links cells whose in-between cells are free), so a fish seeking the next
        waypoint follows the path exactly instead of ping-ponging at corners.
        """
        from btstudio.fish.kernels import flow_waypoints

        points = np.ascontiguousarray(positions, dtype=float).reshape(-1, 3)
        return flow_waypoints(points, self.grid.cell_size, self.next_cell, int(steps))

    def lookup(self, positions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(direction, remaining distance) for each position (shape (n, 3) → (n, 3), (n,))."""
        ijk = self.grid.cell_of(positions)
        i, j, k = ijk[:, 0], ijk[:, 1], ijk[:, 2]
        return self.direction[i, j, k], self.distance[i, j, k]

    def reachable(self, positions: np.ndarray) -> np.ndarray:
        """True where the goal can be reached from ``positions``."""
        return np.isfinite(self.lookup(positions)[1])


@dataclass
class NavGrid:
    """Free/blocked cells of a box tank with spherical obstacles."""

    size: np.ndarray  # (3,) tank width, height, depth
    cell: float
    free: np.ndarray  # (nx, ny, nz) bool
    _graph: sparse.csr_matrix | None = field(default=None, repr=False)
    _escape: np.ndarray | None = field(default=None, repr=False)
    _cell_size: np.ndarray | None = field(default=None, repr=False)

    @classmethod
    def build(
        cls,
        size: np.ndarray,
        centres: np.ndarray,
        radii: np.ndarray,
        clearance: float = 0.015,
        cell: float = 0.025,
    ) -> NavGrid:
        """Voxelise a tank of ``size`` around obstacle spheres (``centres``, ``radii``).

        On a big tank the cells grow so the grid stays within
        :data:`~btstudio.yamlio.limits.NAV_CELLS_MAX` cells (memory and Dijkstra time are
        bounded whatever the tank)."""
        size = np.asarray(size, dtype=float)
        cell = bounded_cell(size, cell)
        shape = np.maximum(1, np.round(size / cell).astype(int))
        axes = [(np.arange(n) + 0.5) * (s / n) for n, s in zip(shape, size, strict=True)]
        gx, gy, gz = np.meshgrid(*axes, indexing="ij")
        points = np.stack([gx, gy, gz], axis=-1)
        free = np.all((points > clearance) & (points < size - clearance), axis=-1)
        for centre, radius in zip(
            np.asarray(centres).reshape(-1, 3), np.asarray(radii), strict=True
        ):
            d2 = np.sum((points - centre) ** 2, axis=-1)
            free &= d2 > (radius + clearance) ** 2
        return cls(size, float(cell), free)

    @property
    def shape(self) -> tuple[int, int, int]:
        nx, ny, nz = self.free.shape
        return (nx, ny, nz)

    @property
    def cell_size(self) -> np.ndarray:
        """Cell edge lengths (3,), computed once (fish look up waypoints every step)."""
        if self._cell_size is None:
            self._cell_size = self.size / np.asarray(self.shape)
        return self._cell_size

    def cell_of(self, positions: np.ndarray) -> np.ndarray:
        """Grid index (n, 3) of each position, clamped into the grid."""
        ijk = np.floor(np.asarray(positions) / self.cell_size).astype(np.int64)
        return np.clip(ijk, 0, np.asarray(self.shape) - 1)

    def centre_of(self, ijk: np.ndarray) -> np.ndarray:
        return (np.asarray(ijk) + 0.5) * self.cell_size

    def _edges(self) -> sparse.csr_matrix:
        if self._graph is not None:
            return self._graph
        from scipy import sparse

        shape = np.asarray(self.shape)
        n = int(np.prod(shape))
        free = self.free
        idx = np.arange(n).reshape(self.shape)
        rows: list[np.ndarray] = []
        cols: list[np.ndarray] = []
        weights: list[np.ndarray] = []
        step = self.cell_size
        for off in _OFFSETS:
            src = tuple(slice(max(0, -o), s - max(0, o)) for o, s in zip(off, shape, strict=True))
            dst = tuple(slice(max(0, o), s - max(0, -o)) for o, s in zip(off, shape, strict=True))
            ok = free[src] & free[dst]
            if np.count_nonzero(off) > 1:  # diagonal: the cells it cuts past must be free
                for sub in _partial_steps(off):
                    mid = tuple(
                        slice(ss.start + p, ss.stop + p) for p, ss in zip(sub, src, strict=True)
                    )
                    ok &= free[mid]
            rows.append(idx[src][ok])
            cols.append(idx[dst][ok])
            weights.append(np.full(int(ok.sum()), float(np.linalg.norm(off * step))))
        graph = sparse.csr_matrix(
            (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
        )
        self._graph = graph
        return graph

    def _move_ok(self, off: np.ndarray) -> np.ndarray:
        """For every cell: may a path step by ``off`` from it (target and cut-past cells
        free)? Same rule as the graph's edges."""
        padded = np.pad(self.free, 1, constant_values=False)
        nx, ny, nz = self.shape

        def shifted(o: np.ndarray) -> np.ndarray:
            return padded[
                1 + o[0] : 1 + o[0] + nx, 1 + o[1] : 1 + o[1] + ny, 1 + o[2] : 1 + o[2] + nz
            ]

        ok = shifted(off).copy()
        if np.count_nonzero(off) > 1:
            for sub in _partial_steps(off):
                ok &= shifted(sub)
        return ok

    def _escape_targets(self) -> np.ndarray:
        """For every cell, the index (3,) of the nearest free cell (itself when free)."""
        if self._escape is None:
            if self.free.any():
                from scipy import ndimage

                _, inds = ndimage.distance_transform_edt(
                    ~self.free, sampling=self.cell_size, return_indices=True
                )
                self._escape = np.moveaxis(inds, 0, -1)
            else:
                self._escape = np.indices(self.shape).transpose(1, 2, 3, 0)
        return self._escape

    def nearest_free(self, point: np.ndarray) -> np.ndarray:
        """The grid index of the free cell nearest to ``point``."""
        ijk = self.cell_of(np.asarray(point, dtype=float).reshape(1, 3))[0]
        return self._escape_targets()[tuple(ijk)]

    def flow_field(self, goal: np.ndarray) -> FlowField:
        """Distances and directions toward ``goal`` (a point in metres)."""
        goal = np.asarray(goal, dtype=float)
        start = self.nearest_free(goal)
        shape = self.shape
        flat_start = int(np.ravel_multi_index(tuple(start), shape))
        from scipy.sparse import csgraph

        dist = csgraph.dijkstra(self._edges(), directed=False, indices=flat_start)
        dist = dist.reshape(shape)
        dist[~self.free] = np.inf
        direction = np.zeros((*shape, 3))
        best = dist.copy()
        best_off = np.zeros((*shape, 3))
        padded = np.pad(dist, 1, constant_values=np.inf)
        nx, ny, nz = shape
        for off in _OFFSETS:
            neigh = padded[
                1 + off[0] : 1 + off[0] + nx,
                1 + off[1] : 1 + off[1] + ny,
                1 + off[2] : 1 + off[2] + nz,
            ]
            better = (neigh < best) & self._move_ok(off)
            best = np.where(better, neigh, best)
            best_off[better] = off
        vec = best_off * self.cell_size
        norm = np.linalg.norm(vec, axis=-1, keepdims=True)
        np.divide(vec, norm, out=direction, where=norm > 0)
        # blocked cells: head for the nearest free cell (and take its remaining distance)
        blocked = ~self.free
        if blocked.any() and self.free.any():
            esc = self._escape_targets()[blocked]
            here = np.argwhere(blocked)
            vec = (esc - here) * self.cell_size
            norm = np.linalg.norm(vec, axis=-1, keepdims=True)
            direction[blocked] = np.where(norm > 0, vec / np.maximum(norm, 1e-12), 0.0)
            dist[blocked] = dist[esc[:, 0], esc[:, 1], esc[:, 2]] + norm[:, 0]
        next_cell = np.indices(shape).transpose(1, 2, 3, 0) + best_off.astype(np.int64)
        if blocked.any() and self.free.any():
            next_cell[blocked] = self._escape_targets()[blocked]
        return FlowField(self, goal, dist, direction, next_cell)


def layout_key(size: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> str:
    """A digest of the tank layout: fields are rebuilt when it changes."""
    h = hashlib.sha1()
    for arr in (size, centres, radii):
        h.update(np.ascontiguousarray(np.asarray(arr, dtype=float)).tobytes())
    return h.hexdigest()


def _raw_layout(size: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> tuple[bytes, ...]:
    return tuple(np.asarray(a, dtype=float).tobytes() for a in (size, centres, radii))


def bounded_cell(size: np.ndarray, cell: float) -> float:
    """``cell``, grown just enough that a grid over ``size`` has at most ``NAV_CELLS_MAX``
    cells."""
    from btstudio.yamlio.limits import NAV_CELLS_MAX

    def cells(edge: float) -> int:
        return int(np.prod(np.maximum(1, np.round(size / edge))))

    if cells(cell) <= NAV_CELLS_MAX:
        return float(cell)
    edge = max(float(cell), float(np.prod(size) / NAV_CELLS_MAX) ** (1.0 / 3.0))
    while cells(edge) > NAV_CELLS_MAX:
        edge *= 1.01
    return edge


class Navigator:
    """Flow fields toward goals (rest places), rebuilt when the layout changes."""

    def __init__(self, clearance: float = 0.015, cell: float = 0.025) -> None:
        self.clearance = clearance
        self.cell = cell
        self.grid: NavGrid | None = None
        self._key = ""
        self._fields: dict[tuple[float, float, float], FlowField] = {}
        self._exact: dict[bytes, FlowField] = {}  # by the goal's exact bytes (fast path)
        self._raw: tuple[bytes, ...] = ()  # the last layout's raw bytes (cheap re-check)
        self._stack: tuple[bytes, np.ndarray] | None = None  # stacked_next_cells' answer
        self.rebuilds = 0

    def same_layout(self, size: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> bool:
        """Whether the layout is byte for byte the last one :meth:`update_layout` saw (a
        cheap check before its digest)."""
        return self.grid is not None and self._raw == _raw_layout(size, centres, radii)

    def stacked_next_cells(self, goals: np.ndarray) -> np.ndarray:
        """The ``next_cell`` grids of the flow fields toward each of ``goals`` stacked,
        shape (goals, nx, ny, nz, 3) (kept until the layout or the goals change)."""
        goals = np.ascontiguousarray(goals, dtype=float)
        key = goals.tobytes()
        if self._stack is None or self._stack[0] != key:
            cells = [self.field_to(goal).next_cell for goal in goals]
            self._stack = (key, np.ascontiguousarray(np.stack(cells), dtype=np.int64))
        return self._stack[1]

    def update_layout(self, size: np.ndarray, centres: np.ndarray, radii: np.ndarray) -> bool:
        """Rebuild the grid if the layout differs from the last one; True if rebuilt."""
        key = layout_key(size, centres, radii)
        if key == self._key and self.grid is not None:
            return False
        self.grid = NavGrid.build(size, centres, radii, self.clearance, self.cell)
        self.cell = self.grid.cell  # grown on a big tank (bounded_cell)
        self._key = key
        self._raw = _raw_layout(size, centres, radii)
        self._fields.clear()
        self._exact.clear()
        self._stack = None
        self.rebuilds += 1
        return True

    def field_to(self, goal: np.ndarray) -> FlowField:
        """The (cached) flow field toward ``goal``."""
        if self.grid is None:
            raise RuntimeError("Navigator.update_layout must be called first")
        exact = np.asarray(goal, dtype=float).tobytes()
        found = self._exact.get(exact)
        if found is not None:
            return found
        key = tuple(round(float(c), 6) for c in np.asarray(goal).reshape(3))
        found = self._fields.get(key)  # type: ignore[arg-type]
        if found is None:
            found = self.grid.flow_field(np.asarray(goal, dtype=float))
            self._fields[key] = found  # type: ignore[index]
        self._exact[exact] = found
        return found
