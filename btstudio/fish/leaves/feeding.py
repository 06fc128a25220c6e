"""Fish actions for feeding: swim to the food target, eat it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import IntArray
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import leaf_spec
from btstudio.bt.status import FAILED, RUNNING, SUCCESS
from btstudio.fish.leaves.base import ACTIONS, FishAction, profile_param, world_of
from btstudio.registry import NodeKind, ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld

F = ParamType.FLOAT


def _reach(base: FishWorld, fish: np.ndarray) -> np.ndarray:
    """Mouth reach: bite_distance body lengths plus the pellet radius."""
    t = base.traits
    return t["feeding.bite_distance"][fish] * t["physics.body_length"][fish] + base.sim.food.radius


def _target_alive(base: FishWorld, fish: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    target = base.food_target[fish]
    food = base.sim.food
    ok = (target >= 0) & (target < len(food))
    ok[ok] &= food.alive[target[ok]]
    return target, ok


@leaf_spec(
    "SwimToFood",
    NodeKind.ACTION,
    ACTIONS,
    "Swims to the food target; the hungrier, the faster.",
    "Switches to `profile` and seeks the pellet chosen by IsFoodInterestingEnough at "
    "speed factor base_speed + hunger_gain x hunger. Succeeds within biting reach; fails "
    "when the pellet is gone.",
    (
        profile_param("feed"),
        ParamSpec("base_speed", F, "speed factor of a barely hungry fish", 0.8, 0.0, 5.0),
        ParamSpec("hunger_gain", F, "extra speed factor per unit of hunger", 0.8, 0.0, 5.0),
    ),
    key_params=("profile",),
)
class SwimToFood(FishAction):
    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        target, ok = _target_alive(base, f)
        food = base.sim.food
        intents = base.sim.intents
        t = np.where(ok, target, 0)
        pellet = food.position[t] if len(food) else np.zeros((len(f), 3))
        intents.seek_target[f[ok]] = pellet[ok]
        intents.speed_factor[f] = (
            self.params["base_speed"] + self.params["hunger_gain"] * base.needs.hunger[f]
        )
        dist = np.linalg.norm(base.sim.fish.position[f] - pellet, axis=1)
        reached = ok & (dist <= _reach(base, f))
        return np.where(~ok, FAILED, np.where(reached, SUCCESS, RUNNING))


@leaf_spec(
    "Eat",
    NodeKind.ACTION,
    ACTIONS,
    "Eats the food target if it is within reach; hunger drops by the species' satiation.",
    "Succeeds when the pellet was eaten (counted in food_eaten), fails when it is out of "
    "reach or already gone (another fish was quicker).",
    (profile_param("feed"),),
)
class Eat(FishAction):
    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        target, ok = _target_alive(base, f)
        food = base.sim.food
        if ok.any():
            d = np.linalg.norm(base.sim.fish.position[f[ok]] - food.position[target[ok]], axis=1)
            ok[ok] = d <= 1.5 * _reach(base, f[ok])
        out = np.full(len(f), FAILED)
        ate: list[int] = []
        for i in np.flatnonzero(ok).tolist():
            if food.eat(int(target[i])) > 0.0:
                out[i] = SUCCESS
                ate.append(int(f[i]))
        if ate:
            eaters = np.asarray(ate, dtype=np.int64)
            base.needs.eat(eaters, base.traits)
            base.counters["food_eaten"][eaters] += 1
            base.invalidate_food()
        base.food_target[f] = -1
        return out


FEEDING_LEAVES = (SwimToFood, Eat)
