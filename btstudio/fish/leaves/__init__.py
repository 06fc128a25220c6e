"""The fish's node types: conditions and actions, registered like any plugin.

``register_fish_nodes(registry)`` adds every type below (categories "Fish/Conditions"
and "Fish/Actions"); each documents its parameters in its registry spec, which the
editor's palette and inspector show.
"""

from __future__ import annotations

from btstudio.bt.leaves import Leaf, register_leaf
from btstudio.fish.leaves.conditions import CONDITION_LEAVES
from btstudio.fish.leaves.courtship import COURTSHIP_LEAVES
from btstudio.fish.leaves.feeding import FEEDING_LEAVES
from btstudio.fish.leaves.fighting import FIGHTING_LEAVES
from btstudio.fish.leaves.moving import MOVING_LEAVES
from btstudio.fish.leaves.resting import RESTING_LEAVES
from btstudio.registry import Registry

FISH_LEAVES: tuple[type[Leaf], ...] = (
    *CONDITION_LEAVES,
    *MOVING_LEAVES,
    *FEEDING_LEAVES,
    *RESTING_LEAVES,
    *FIGHTING_LEAVES,
    *COURTSHIP_LEAVES,
)


def register_fish_nodes(registry: Registry) -> None:
    """Register every fish condition and action type in ``registry``."""
    for leaf in FISH_LEAVES:
        register_leaf(registry, leaf)


__all__ = ["FISH_LEAVES", "register_fish_nodes"]
