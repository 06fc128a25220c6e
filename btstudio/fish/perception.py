"""What fish perceive of each other, computed once per step on demand.

Leaves ask for the nearest school mates / rivals (fish of the same species) of the fish
they tick (food is chosen by :mod:`btstudio.fish.food_choice`). The answers come from one
spatial index per species (scipy's cKDTree), built lazily the first time a step asks and
reused by every leaf of that step — O(n log n) per step instead of O(n²), and nothing is
computed for questions nobody asks. :meth:`Perception.invalidate` starts a new step.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from btstudio.sim.radar import kd_tree, query_own_points
from btstudio.sim.vecmath import einsum

if TYPE_CHECKING:
    from scipy.spatial import cKDTree

IntArray = np.ndarray
BRUTE_FORCE_MAX = 48  # up to this many fish of a species, all pairs beat building a tree
FEW_ASKED = 8  # nearest mates asked for at most 1 fish in 8: query only those (large species)


class Perception:
    """Per-step caches over fish positions (``positions`` is read at first use)."""

    def __init__(self, species_index: np.ndarray, social: np.ndarray | None = None) -> None:
        """``social[s]``: whether species ``s`` cares about its mates (schools or fights);
        the others are never queried (their answer is "nobody near")."""
        self.species_index = np.asarray(species_index, dtype=np.int64)
        self.social = None if social is None else np.asarray(social, dtype=bool)
        self._members = [
            np.flatnonzero(self.species_index == s)
            for s in range(int(self.species_index.max()) + 1 if self.species_index.size else 0)
        ]
        self._trees: dict[int, cKDTree | None] = {}
        self._positions: np.ndarray = np.zeros((0, 3))
        self._all: tuple[int, np.ndarray, np.ndarray] | None = None
        self._small: tuple[int, np.ndarray, np.ndarray] | None = None  # small species only
        # (BRUTE_FORCE_MAX, small species' members, their starts, large species' members)
        self._mate_groups: tuple[int, np.ndarray, np.ndarray, list[np.ndarray]] | None = None
        self._intruders: tuple[np.ndarray, np.ndarray] | None = None  # this step's answer
        order = np.argsort(self.species_index, kind="stable")  # fish by species, then index
        starts = np.searchsorted(self.species_index[order], np.arange(len(self._members) + 1))
        count = len(self._members)
        flags = np.ones(count, dtype=bool)
        if self.social is not None:
            flags[:] = False
            known = min(count, self.social.size)
            flags[:known] = self.social[:known]
        # (fish by species, each species' start in it, social flags per species)
        self._species_order = (order.astype(np.int64), starts.astype(np.int64), flags)

    def invalidate(self, positions: np.ndarray) -> None:
        """A new step: forget the indices, remember the positions they will be built from."""
        self._trees.clear()
        self._all = None
        self._small = None
        self._intruders = None
        self._positions = positions

    def nearest_mates_all(self, k: int) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`nearest_mates` for every fish, computed once per step (for >= ``k``).

        Species of at most :data:`BRUTE_FORCE_MAX` fish are answered all pairs in one
        compiled call for all of them; larger ones through their kd-tree."""
        if self._all is None or self._all[0] < k:
            kk, d, j = self._small_species(k)
            d, j = d.copy(), j.copy()
            for members in self._groups()[2]:
                d[members], j[members] = self._query(members, kk)
            self._all = (kk, d, j)
        _, d, j = self._all
        return d[:, :k], j[:, :k]

    def _small_species(self, k: int) -> tuple[int, np.ndarray, np.ndarray]:
        """The nearest mates (>= ``k``) of the fish of small social species, all pairs in
        one compiled call, once per step; rows of other fish are inf / -1."""
        if self._small is None or self._small[0] < k:
            kk = max(k, 2)
            n = self.species_index.size
            d = np.full((n, kk), np.inf)
            j = np.full((n, kk), -1, dtype=np.int64)
            order, starts, _ = self._groups()
            if starts.size > 1:
                from btstudio.fish.kernels import nearest_mates_grouped

                points = np.ascontiguousarray(self._positions, dtype=float)
                nearest_mates_grouped(points, order, starts, kk, d, j)
            self._small = (kk, d, j)
        return self._small

    def _groups(self) -> tuple[np.ndarray, np.ndarray, list[np.ndarray]]:
        """The social species' members: the small ones (all pairs) as one concatenated
        index array with group starts, the large ones (kd-tree) as a list."""
        key = BRUTE_FORCE_MAX
        if self._mate_groups is None or self._mate_groups[0] != key:
            small: list[np.ndarray] = []
            large: list[np.ndarray] = []
            for s, members in enumerate(self._members):
                if self.social is not None and not (s < self.social.size and self.social[s]):
                    continue
                if members.size <= 1:
                    continue
                (small if members.size <= key else large).append(members)
            order = np.concatenate([np.zeros(0, dtype=np.int64), *small])
            starts = np.cumsum([0, *(m.size for m in small)]).astype(np.int64)
            self._mate_groups = (key, order, starts, large)
        _, order, starts, large = self._mate_groups
        return order, starts, large

    def _tree(self, species: int) -> cKDTree | None:
        if species not in self._trees:
            members = self._members[species]
            self._trees[species] = kd_tree(self._positions[members]) if members.size > 1 else None
        return self._trees[species]

    def nearest_mates(self, fish: IntArray, k: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """Distances and fish indices of the ``k`` nearest other fish of the same species.

        Shapes (len(fish), k); missing neighbours have distance ``inf`` and index -1.
        All fish are answered in one query per species per step (cached), except when a
        few fish ask before that (at most 1 in :data:`FEW_ASKED`) and there are species
        too large for all pairs: their kd-trees then answer only the fish asking (the
        same answers, per point; the step's full cache stays unbuilt).
        """
        fish = np.asarray(fish, dtype=np.int64)
        large = self._groups()[2]
        if large and (self._all is None or self._all[0] < k) and fish.size * FEW_ASKED <= self.n:
            kk, small_d, small_j = self._small_species(k)
            d, j = small_d[fish, :k], small_j[fish, :k]
            for members in large:
                rows = np.flatnonzero(np.isin(fish, members))
                if rows.size:
                    ld, lj = self._query(fish[rows], kk)
                    d[rows], j[rows] = ld[:, :k], lj[:, :k]
            return d, j
        d, j = self.nearest_mates_all(k)
        return d[fish], j[fish]

    @property
    def n(self) -> int:
        """How many fish there are."""
        return int(self.species_index.size)

    def _query(self, fish: IntArray, k: int) -> tuple[np.ndarray, np.ndarray]:
        fish = np.asarray(fish, dtype=np.int64)
        dist = np.full((fish.size, k), np.inf)
        idx = np.full((fish.size, k), -1, dtype=np.int64)
        if not fish.size:
            return dist, idx
        species = self.species_index[fish]
        for s in np.unique(species):
            rows = np.flatnonzero(species == s)
            members = self._members[int(s)]
            asked = fish[rows]
            every = asked.size == members.size and np.array_equal(asked, members)
            if every and 1 < members.size <= BRUTE_FORCE_MAX:
                d, other = _nearest_others(self._positions[members], k)
                dist[rows, : d.shape[1]] = d
                idx[rows, : d.shape[1]] = members[other]
                continue
            tree = self._tree(int(s))
            if tree is None:
                continue
            kk = min(k + 1, members.size)
            if every:
                d, j = query_own_points(tree, kk)  # every member: cache-friendly order
            else:
                d, j = tree.query(self._positions[asked], k=kk)
                d = d.reshape(rows.size, kk)
                j = j.reshape(rows.size, kk)
            other = members[j]
            mine = other == asked[:, None]
            if mine[:, 0].all():  # the usual case: each fish is its own first hit
                d = d[:, 1 : k + 1]
                other = other[:, 1 : k + 1]
            else:  # coincident fish: drop self wherever it is, keep the k nearest others
                order = np.argsort(mine, axis=1, kind="stable")
                d = np.take_along_axis(d, order, axis=1)[:, :k]
                other = np.take_along_axis(other, order, axis=1)[:, :k]
                self_left = np.take_along_axis(mine, order, axis=1)[:, :k]
                d[self_left] = np.inf
                other[self_left] = -1
            dist[rows, : d.shape[1]] = d
            idx[rows, : other.shape[1]] = other
        return dist, idx

    def nearest_to(self, species: int, points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
        """Distances and fish indices of the ``k`` fish of ``species`` nearest to each of
        ``points`` (shape (len(points), k); inf / -1 where fewer fish exist)."""
        points = np.asarray(points, dtype=float).reshape(-1, 3)
        members = self._members[species] if species < len(self._members) else np.zeros(0, int)
        dist = np.full((points.shape[0], k), np.inf)
        idx = np.full((points.shape[0], k), -1, dtype=np.int64)
        kk = min(k, members.size)
        if not kk or not points.shape[0]:
            return dist, idx
        if members.size <= BRUTE_FORCE_MAX:
            diff = points[:, None, :] - self._positions[members][None, :, :]
            d = np.sqrt(einsum("ijk,ijk->ij", diff, diff))
            j = np.argsort(d, axis=1, kind="stable")[:, :kk]
            d = np.take_along_axis(d, j, axis=1)
        else:
            tree = self._tree(species)
            assert tree is not None
            d, j = tree.query(points, k=kk)
            d, j = d.reshape(-1, kk), j.reshape(-1, kk)
        dist[:, :kk] = d
        idx[:, :kk] = members[j]
        return dist, idx

    def home_intruders(
        self, home: np.ndarray, partner: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """For every fish with a home (``home`` rows not NaN): the distance from its home
        of the nearest other fish of its species that is not its ``partner``, and that
        fish (ties: the lower index); inf / -1 for the others. Once per step, in one
        compiled call for all fish (read-only arrays: do not write into them)."""
        if self._intruders is None:
            from btstudio.fish.rivalry_kernels import home_intruders

            n = self.species_index.size
            dist = np.full(n, np.inf)
            who = np.full(n, -1, dtype=np.int64)
            order, starts, _ = self._species_order
            home_intruders(
                np.ascontiguousarray(self._positions, dtype=float),
                np.ascontiguousarray(home, dtype=float),
                np.asarray(partner, dtype=np.int64),
                order,
                starts,
                dist,
                who,
            )
            dist.flags.writeable = who.flags.writeable = False
            self._intruders = (dist, who)
        return self._intruders

    def mate_tables(self) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """What a kernel needs to look at a fish's school mates itself (the leaves that
        count mates within a radius, or look for intruders, ask for a few fish only):
        the species of each fish, the fish ordered by species (then index), each
        species' start in that order (one more entry than species) and whether each
        species is social (only those have mates). Read-only, do not write into them."""
        order, starts, social = self._species_order
        return self.species_index, order, starts, social


def _nearest_others(points: np.ndarray, k: int) -> tuple[np.ndarray, np.ndarray]:
    """Distances and local indices of each point's ``min(k, m - 1)`` nearest other points.

    All pairs at once (a compiled kernel); the distance is computed as the kd-tree
    computes it (the same values), ties go to the lower index.
    """
    from btstudio.fish.kernels import nearest_others

    return nearest_others(np.ascontiguousarray(points, dtype=float), int(k))
