"""Fish actions for feeding: swim to the food target, eat it (competing for it).

The target is the food item IsFoodInterestingEnough chose (``food_target``, an item's
stable ident). Eating takes the food kind's ``eat_s`` seconds at the item; the first fish
to arrive holds the item meanwhile and a bolder species may push in (the rule is in
:mod:`btstudio.fish.food_choice`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import leaf_spec
from btstudio.bt.status import FAILED, RUNNING, SUCCESS
from btstudio.fish.food_choice import may_take
from btstudio.fish.leaves.base import ACTIONS, FishAction, profile_param, world_of
from btstudio.registry import NodeKind, ParamSpec, ParamType
from btstudio.sim.food import KIND_EAT_S, KIND_RADIUS

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld

F = ParamType.FLOAT


def _reach(base: FishWorld, fish: np.ndarray, row: np.ndarray) -> np.ndarray:
    """Mouth reach: bite_distance body lengths plus the fish's and the item's radius (a
    fish kept a body width under the surface by containment still takes a floating
    flake)."""
    t = base.traits
    kind = base.sim.food.kind[row] if len(base.sim.food) else np.zeros(len(fish), np.int64)
    body = t["feeding.bite_distance"][fish] * t["physics.body_length"][fish]
    return body + t["physics.radius"][fish] + KIND_RADIUS[kind]


def _target_row(base: FishWorld, fish: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The row of each fish's food target now (0 where none) and whether it has one."""
    row = base.sim.food.index_of(base.food_target[fish])
    ok = row >= 0
    return np.where(ok, row, 0), ok


def _item_positions(base: FishWorld, row: np.ndarray) -> np.ndarray:
    food = base.sim.food
    return food.position[row] if len(food) else np.zeros((len(row), 3))


@leaf_spec(
    "SwimToFood",
    NodeKind.ACTION,
    ACTIONS,
    "Swims to the food target; the hungrier, the faster.",
    "Switches to `profile` and seeks the item chosen by IsFoodInterestingEnough at "
    "speed factor base_speed + hunger_gain x hunger. Succeeds within biting reach; fails "
    "when the item is gone.",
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
        row, ok = _target_row(base, f)
        intents = base.sim.intents
        item = _item_positions(base, row)
        intents.seek_target[f[ok]] = item[ok]
        intents.speed_factor[f] = (
            self.params["base_speed"] + self.params["hunger_gain"] * base.needs.hunger[f]
        )
        dist = np.linalg.norm(base.sim.fish.position[f] - item, axis=1)
        reached = ok & (dist <= _reach(base, f, row))
        return np.where(~ok, FAILED, np.where(reached, SUCCESS, RUNNING))


@leaf_spec(
    "Eat",
    NodeKind.ACTION,
    ACTIONS,
    "Eats the food target at the item, holding it; hunger drops by the species' satiation.",
    "Holds the item (the first fish to arrive does; a bolder species pushes in) and stays "
    "at it for the food kind's eating time (flakes 0.4 s, pellets 1 s), then eats it "
    "(counted in food_eaten) and succeeds. Fails when the item is out of reach, gone, "
    "held by a fish it may not push off, or taken over by a bolder one.",
    (profile_param("feed"), ParamSpec("speed", F, "speed factor at the item", 0.3, 0.0, 5.0)),
)
class Eat(FishAction):
    STATE = (StateField("since", np.float64, -1.0), StateField("item", np.int64, -1))

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        food = base.sim.food
        mem = self.memory(ctx)
        row, ok = _target_row(base, f)
        item = _item_positions(base, row)
        dist = np.linalg.norm(base.sim.fish.position[f] - item, axis=1)
        ok &= dist <= 1.5 * _reach(base, f, row)
        started = mem["item"][agents]
        ok &= (started < 0) | (started == base.food_target[f])  # better food came: let go
        out = np.full(len(f), FAILED)
        if not ok.any():
            self._release(base, f, agents, mem)
            return out
        holder = food.holder[row]
        holds = ok & (holder == f)
        was_held = mem["since"][agents] >= 0
        ok &= holds | ~was_held  # a holder pushed off fails; newcomers may still claim
        claim = np.flatnonzero(ok & ~holds)
        if claim.size:  # the bolder first, then the nearer: the first claim wins
            order = claim[np.lexsort((dist[claim], -base.traits["feeding.boldness"][f[claim]]))]
            for i in order.tolist():
                if may_take(base, f[i : i + 1], food.holder[row[i : i + 1]])[0]:
                    food.holder[row[i]] = f[i]
                    mem["since"][agents[i]] = ctx.time
                    mem["item"][agents[i]] = base.food_target[f[i]]
        holds = ok & (food.holder[row] == f)
        base.sim.intents.seek_target[f[holds]] = item[holds]
        since = mem["since"][agents]
        done = holds & (ctx.time - since >= KIND_EAT_S[food.kind[row]] - 1e-9)
        out[holds] = RUNNING
        eaters = np.flatnonzero(done)
        if eaters.size:
            nutrition = np.array([food.eat(int(row[i])) for i in eaters.tolist()])
            fish = f[eaters]
            base.needs.eat(fish, base.traits, nutrition)
            base.counters["food_eaten"][fish] += 1
            base.food_target[fish] = -1
            out[eaters] = SUCCESS
        lost = ~holds
        self._release(base, f[lost], agents[lost], mem)
        return out

    def _release(
        self, base: FishWorld, fish: np.ndarray, agents: IntArray, mem: dict[str, np.ndarray]
    ) -> None:
        """Let go of whatever these fish hold; forget the eating state."""
        food = base.sim.food
        if len(food) and fish.size:
            mine = np.isin(food.holder, fish)
            food.holder[mine] = -1
        mem["since"][agents] = -1.0
        mem["item"][agents] = -1

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        base, f = world_of(ctx, agents)
        self._release(base, f, agents, self.memory(ctx))


FEEDING_LEAVES = (SwimToFood, Eat)
