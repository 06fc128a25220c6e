"""Which food each fish goes for: its species' taste, reach and boldness.

Species files say, in ``feeding:``, how much each food kind appeals (``flakes``,
``pellets``: 0 never .. 1 most), between which heights the fish takes food
(``food_low`` .. ``food_high``, percent of tank height: surface feeders take flakes at
the top, loaches and plecos only pellets on the ground) and how bold it is at food
(``boldness``). :func:`choose_food` picks, per fish, the candidate with the smallest
distance / appeal inside the interest radius scaled by that appeal (a less liked food
must be nearer) — see :func:`btstudio.fish.food_kernels.choose_food` for the exact rule.

**Competition** (who eats when several fish want one item): the first fish to arrive
within reach holds the item while it eats (``food.holder``); others do not choose a held
item and let go of one that became held — unless they are bolder than the holder by
more than :data:`PUSH_MARGIN`: a bolder species pushes in and takes the item over (the
holder's Eat fails, it looks for other food). Fish of one species never push each other
off. When two fish arrive in the same step, the bolder one holds, then the nearer.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from btstudio.sim.food import FOOD_KINDS

if TYPE_CHECKING:
    from btstudio.fish.fish_world import FishWorld

PUSH_MARGIN = 0.1  # boldness by which a fish must beat the holder to push in
KEEP_BONUS = 0.7  # the current target counts this much nearer (no dithering)
_KIND_TRAITS = tuple(f"feeding.{kind}" for kind in FOOD_KINDS)


def appeal(base: FishWorld, fish: np.ndarray) -> np.ndarray:
    """How much each food kind appeals to each fish, shape (len(fish), kinds)."""
    t = base.traits
    return np.stack([t[name][fish] for name in _KIND_TRAITS], axis=1)


def holder_boldness(base: FishWorld, holder: np.ndarray) -> np.ndarray:
    """The boldness of each item's holder (-inf where nobody holds it)."""
    bold = base.traits["feeding.boldness"]
    return np.where(holder >= 0, bold[np.maximum(holder, 0)], -np.inf)


def may_take(base: FishWorld, fish: np.ndarray, holder: np.ndarray) -> np.ndarray:
    """Whether each fish may take an item held by ``holder`` (-1: free) — the push rule."""
    bold = base.traits["feeding.boldness"]
    return (
        (holder < 0) | (holder == fish) | (bold[fish] > holder_boldness(base, holder) + PUSH_MARGIN)
    )


def choose_food(
    base: FishWorld, fish: np.ndarray, radius: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """(food ident, distance) of each fish's best food within ``radius`` (-1 / inf: none)."""
    fish = np.asarray(fish, dtype=np.int64)
    food = base.sim.food
    live = food.alive_indices()
    if not live.size or not fish.size:
        return np.full(fish.size, -1, dtype=np.int64), np.full(fish.size, np.inf)
    from btstudio.fish.food_kernels import choose_food as kernel

    t = base.traits
    height = base.sim.tank.size[1]
    holder = food.holder[live]
    row, dist = kernel(
        fish,
        np.ascontiguousarray(base.sim.fish.position[fish]),
        np.ascontiguousarray(radius, dtype=float),
        np.ascontiguousarray(appeal(base, fish)),
        t["feeding.food_low"][fish] * (height / 100.0),
        t["feeding.food_high"][fish] * (height / 100.0),
        t["feeding.boldness"][fish],
        base.food_target[fish],
        np.ascontiguousarray(food.position[live]),
        food.kind[live],
        food.ident[live],
        holder,
        holder_boldness(base, holder),
        PUSH_MARGIN,
        KEEP_BONUS,
    )
    ident = np.where(row >= 0, food.ident[live][np.maximum(row, 0)], -1)
    return ident, dist
