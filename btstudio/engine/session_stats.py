"""Per-species behaviour statistics of a session (what ``btstudio sim`` reports).

``branches``: for each species, the share of fish-ticks spent in each top-level branch
of its tree's root (the branch whose status was SUCCESS or RUNNING that tick; ``none``
when the root failed). Counts of ``food_eaten``, ``flee_events``, ``chases`` and
``feints`` come from the fish world's counters.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable

import numpy as np

from btstudio.bt.runner import TickSummary
from btstudio.engine.tree_slot import TreeSlot
from btstudio.fish.fish_world import FishWorld
from btstudio.sim.world import World

_branch_counts: Callable[..., None] | None = None  # metrics_kernels.branch_counts, once loaded


class SessionStats:
    """Accumulates branch shares per species over the steps of a session's world."""

    def __init__(self, world: World, fish_world: FishWorld, slots: Iterable[TreeSlot]) -> None:
        self.world = world
        self.fish_world = fish_world
        self.n_species = len(world.species)
        self.branch_ticks: dict[int, dict[str, int]] = {s: {} for s in range(self.n_species)}
        self._rows: dict[str, tuple[list[str], np.ndarray]] = {}
        # per slot: its fish array, each agent's species among the slot's species, those
        # species, the label count and a count buffer (caches, not hashed)
        self._slot_species: dict[str, tuple[np.ndarray, np.ndarray, list[int], int, np.ndarray]]
        self._slot_species = {}
        for slot in slots:
            self.tree_changed(slot)

    def tree_changed(self, slot: TreeSlot) -> None:
        """Remember the branch rows of a (re)built tree."""
        nodes = slot.branch_nodes()
        self._rows[slot.name] = (
            [n.id for n in nodes],
            np.array([n.index for n in nodes], dtype=np.intp),
        )

    def record(self, slot: TreeSlot, summary: TickSummary) -> None:
        """Count which branch each of the slot's fish was in this tick (one compiled
        pass, :func:`~btstudio.engine.metrics_kernels.branch_counts`)."""
        global _branch_counts
        if _branch_counts is None:  # numba, imported at the first tick
            from btstudio.engine.metrics_kernels import branch_counts

            _branch_counts = branch_counts
        names, rows = self._rows[slot.name]
        labels = len(names) + 1
        cached = self._slot_species.get(slot.name)
        if cached is None or cached[0] is not slot.fish or cached[3] != labels:
            # a fish's species never changes: the slot's species, numbered in order
            present, local = np.unique(self.world.fish.species[slot.fish], return_inverse=True)
            buffer = np.zeros(present.size * labels, dtype=np.int64)
            cached = (slot.fish, local.astype(np.int64), present.tolist(), labels, buffer)
            self._slot_species[slot.name] = cached
        _, local_of, kinds, _, counts = cached
        counts.fill(0)
        _branch_counts(summary.node_status, rows, summary.agents, local_of, labels, counts)
        for flat, count in enumerate(counts.tolist()):  # row-major: species, then label
            if count:
                k, b = divmod(flat, labels)
                label = names[b] if b < len(names) else "none"
                target = self.branch_ticks[kinds[k]]
                target[label] = target.get(label, 0) + count

    def branches(self, species: int) -> dict[str, float]:
        """Share of fish-ticks per top-level branch for ``species`` (sums to 1)."""
        counts = self.branch_ticks[species]
        total = sum(counts.values())
        return {k: round(v / total, 6) for k, v in sorted(counts.items())} if total else {}

    def branch_seconds(self, species: int) -> dict[str, float]:
        """Seconds per fish (mean over the species' fish) in each top-level branch; they
        sum to the simulated seconds the trees ran."""
        counts = self.branch_ticks[species]
        fish = int(np.count_nonzero(self.world.fish.species == species))
        if not fish:
            return {}
        per_fish = self.world.dt / fish
        return {k: round(v * per_fish, 3) for k, v in sorted(counts.items())}

    def counts(self, species: int) -> dict[str, int]:
        """food_eaten, flee_events, chases, feints summed over the species' fish."""
        fw = self.fish_world
        mask = self.world.fish.species == species
        return {name: int(arr[mask].sum()) for name, arr in fw.counters.items()}
