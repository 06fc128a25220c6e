"""Fish actions between rivals: chase, feint attack, and evading the stronger one."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import leaf_spec
from btstudio.bt.status import FAILED, RUNNING, SUCCESS
from btstudio.fish.leaves.base import (
    ACTIONS,
    FishAction,
    profile_param,
    speed_param,
    timed_out,
    world_of,
)
from btstudio.registry import NodeKind, ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld

D = ParamType.DURATION
F = ParamType.FLOAT
_STARTED = (StateField("started", np.float64, 0.0),)


def _rival_distance(base: FishWorld, fish: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rival = base.rival[fish]
    has = rival >= 0
    pos = base.sim.fish.position
    d = np.linalg.norm(pos[fish] - pos[np.where(has, rival, fish)], axis=1)
    return np.where(has, d, np.inf), has


class _Attack(FishAction):
    STATE = _STARTED
    COUNTER = "chases"

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time
        has = base.rival[fish] >= 0
        base.counters[self.COUNTER][fish[has]] += 1
        base.chasing[fish] = has
        base.sim.intents.pursue_index[fish] = base.rival[fish]

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        dist, has = _rival_distance(base, f)
        base.sim.intents.pursue_index[f] = np.where(has, base.rival[f], -1)
        off = dist > self.params["chase_off"] * base.traits["rivalry.rival_radius"][f]
        late = timed_out(ctx, self.memory(ctx)["started"][agents], self.duration(base, f))
        return np.where(~has, FAILED, np.where(off | late, SUCCESS, RUNNING))

    def duration(self, base: FishWorld, fish: np.ndarray) -> np.ndarray:
        """How long the attack may last for each fish."""
        return np.full(len(fish), self.params["duration"])

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        base, f = world_of(ctx, agents)
        base.chasing[f] = False


@leaf_spec(
    "Chase",
    NodeKind.ACTION,
    ACTIONS,
    "Chases the rival off for several seconds.",
    "Switches to `profile` and pursues the rival found by IsRivalTooClose (the chased fish "
    "feels threatened). Succeeds after `duration` x (0.5 + the species' aggression) or "
    "once the rival is `chase_off` rival radii away; fails without a rival. Counted in "
    "chases.",
    (
        profile_param("chase"),
        speed_param(1.3),
        ParamSpec("duration", D, "longest chase (s)", 4.0),
        ParamSpec("chase_off", F, "rival driven this many rival radii away = done", 3.0, 0.0),
    ),
    key_params=("profile", "duration"),
)
class Chase(_Attack):
    COUNTER = "chases"

    def duration(self, base: FishWorld, fish: np.ndarray) -> np.ndarray:
        """``duration x (0.5 + rivalry.aggression)``: aggressive species chase longer."""
        return self.params["duration"] * (0.5 + base.traits["rivalry.aggression"][fish])


@leaf_spec(
    "FeintAttack",
    NodeKind.ACTION,
    ACTIONS,
    "A short dash at the rival that stops short of contact.",
    "Like Chase but brief (`duration` ~ 1 s) and faster. Counted in feints.",
    (
        profile_param("feint"),
        speed_param(1.6),
        ParamSpec("duration", D, "length of the dash (s)", 0.8),
        ParamSpec("chase_off", F, "rival driven this many rival radii away = done", 2.0, 0.0),
    ),
    key_params=("profile", "duration"),
)
class FeintAttack(_Attack):
    COUNTER = "feints"


@leaf_spec(
    "AvoidRival",
    NodeKind.ACTION,
    ACTIONS,
    "The weaker or tired fish keeps out of a fight by evading the rival.",
    "Switches to `profile` and evades the rival; succeeds once it is `distance` rival "
    "radii away or after `duration`; fails without a rival.",
    (
        profile_param("evade"),
        speed_param(1.1),
        ParamSpec("duration", D, "longest evasion (s)", 3.0),
        ParamSpec("distance", F, "safe distance in rival radii", 2.0, 0.0),
    ),
    key_params=("profile",),
)
class AvoidRival(FishAction):
    STATE = _STARTED

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time
        base.sim.intents.evade_index[fish] = base.rival[fish]

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        dist, has = _rival_distance(base, f)
        base.sim.intents.evade_index[f] = np.where(has, base.rival[f], -1)
        safe = dist > self.params["distance"] * base.traits["rivalry.rival_radius"][f]
        late = timed_out(
            ctx, self.memory(ctx)["started"][agents], np.full(len(agents), self.params["duration"])
        )
        return np.where(~has, FAILED, np.where(safe | late, SUCCESS, RUNNING))


FIGHTING_LEAVES = (Chase, FeintAttack, AvoidRival)
