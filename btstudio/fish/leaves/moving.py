"""Fish actions that move the fish about: flee, pause, wander, school, wait, keep depth."""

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
    cornered,
    draw_duration,
    out_of_corners,
    profile_param,
    speed_param,
    timed_out,
    world_of,
)
from btstudio.registry import NodeKind, ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld

F = ParamType.FLOAT
D = ParamType.DURATION
_CLOCK = (
    StateField("started", np.float64, 0.0),
    StateField("duration", np.float64, 0.0),
    StateField("draws", np.int64, 0, reset_on_start=False),
)


_DONE_STATUS = np.array([RUNNING, SUCCESS], dtype=np.intp)  # a timer's statuses by "done"


def _durations() -> tuple[ParamSpec, ParamSpec]:
    return (
        ParamSpec("min_duration", D, "shortest run (s)", 4.0),
        ParamSpec("max_duration", D, "longest run (s)", 12.0),
    )


class _Timed(FishAction):
    """An action that runs for a random duration in [min_duration, max_duration]."""

    STATE = _CLOCK

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        mem = self.memory(ctx)
        mem["started"][agents] = ctx.time
        mem["duration"][agents] = draw_duration(
            ctx, self, agents, self.params["min_duration"], self.params["max_duration"]
        )

    def done(self, ctx: TickContext, agents: IntArray) -> np.ndarray:
        mem = self.memory(ctx)
        return timed_out(ctx, mem["started"][agents], mem["duration"][agents])

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        return _DONE_STATUS[self.done(ctx, agents).astype(np.intp)]  # where(done, S, R)


@leaf_spec(
    "Flee",
    NodeKind.ACTION,
    ACTIONS,
    "Flees from the perceived threat; the greater the threat, the faster.",
    "Switches to `profile` and flees from the threat's source (a tap point, a chaser) at "
    "speed factor 1 + speed_gain x threat, which fades with the threat. Succeeds after "
    "at least `min_duration` once the fish no longer panics (the threat it feels - less "
    "with distance and time - fell below its panic threshold). Counts a flee event per "
    "start.",
    (
        profile_param("flee"),
        ParamSpec("speed_gain", F, "extra speed factor per unit of threat", 1.2, 0.0, 10.0),
        ParamSpec("min_duration", D, "flee at least this long (s)", 1.0),
    ),
    key_params=("profile", "speed_gain"),
)
class Flee(FishAction):
    STATE = (StateField("started", np.float64, 0.0),)

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time
        base.counters["flee_events"][fish] += 1
        base.sim.intents.flee_target[fish] = base.threats.source[fish]
        self._speed(base, fish)

    def _speed(self, base: FishWorld, fish: np.ndarray) -> None:
        level = base.threats.level[fish]
        base.sim.intents.speed_factor[fish] = 1.0 + self.params["speed_gain"] * level

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        t = base.traits
        level = base.threats.level[f]
        intents = base.sim.intents
        fresh = level > t["panic.threshold"][f]
        intents.flee_target[f[fresh]] = base.threats.source[f[fresh]]
        self._speed(base, f)
        felt = level * (1.0 + t["panic.stress_sensitivity"][f] * base.needs.stress[f])
        calm = felt < t["panic.threshold"][f]
        long_enough = timed_out(
            ctx,
            self.memory(ctx)["started"][agents],
            np.full(len(agents), self.params["min_duration"]),
        )
        return np.where(calm & long_enough, SUCCESS, RUNNING)


@leaf_spec(
    "Pause",
    NodeKind.ACTION,
    ACTIONS,
    "Stops and hangs still in the water for a while.",
    "Switches to `profile` with a very low speed factor, so drag brings the fish to a "
    "standstill; succeeds after a random time in [min_duration, max_duration], or at once "
    "within a body length of two side walls (a fish does not hang in a corner).",
    (profile_param("pause"), speed_param(0.04), *_durations()),
    key_params=("profile", "min_duration", "max_duration"),
)
class Pause(_Timed):
    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        """The timer's status; a fish in a corner zone is done at once (the pause
        profile has nothing that steers it out: it would hang there the whole pause)."""
        base, f = world_of(ctx, agents)
        return np.where(cornered(base, f), SUCCESS, super().update(ctx, agents))


@leaf_spec(
    "Wander",
    NodeKind.ACTION,
    ACTIONS,
    "Roams the tank looking for food and variety.",
    "Switches to `profile` (wander, level, containment, avoidance) and succeeds after a "
    "random time in [min_duration, max_duration].",
    (profile_param("wander"), speed_param(0.7), *_durations()),
    key_params=("profile",),
)
class Wander(_Timed):
    pass


@leaf_spec(
    "School",
    NodeKind.ACTION,
    ACTIONS,
    "Swims with the school: close, parallel, in step.",
    "Switches to `profile` (separation, cohesion, alignment with their own radius and field "
    "of view) and succeeds after a random time in [min_duration, max_duration].",
    (profile_param("school"), speed_param(0.8), *_durations()),
    key_params=("profile",),
)
class School(_Timed):
    pass


@leaf_spec(
    "WaitForSchool",
    NodeKind.ACTION,
    ACTIONS,
    "A fish that lost its school stops and waits to be picked up.",
    "Switches to `profile` at a crawl; succeeds as soon as enough school mates are back "
    "within the species' lost radius; fails after `timeout` seconds.",
    (
        profile_param("wait"),
        speed_param(0.05),
        ParamSpec("timeout", D, "give up waiting after this long (s)", 20.0),
    ),
    key_params=("profile", "timeout"),
)
class WaitForSchool(FishAction):
    STATE = (StateField("started", np.float64, 0.0),)

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        base.sim.intents.speed_factor[f] = out_of_corners(base, f, self.params["speed"])
        t = base.traits
        need = t["schooling.min_neighbours"][f]
        near = base.perception.mates_within(f, t["schooling.lost_radius"][f], int(need.max()))
        late = timed_out(
            ctx, self.memory(ctx)["started"][agents], np.full(len(agents), self.params["timeout"])
        )
        return np.where(near >= need, SUCCESS, np.where(late, FAILED, RUNNING))


@leaf_spec(
    "KeepDepthBand",
    NodeKind.ACTION,
    ACTIONS,
    "Swims back into the species' depth band.",
    "Switches to `profile` and seeks a point ahead at the middle of the band; succeeds "
    "once the fish is inside the band.",
    (profile_param("depth"), speed_param(0.8)),
    key_params=("profile",),
)
class KeepDepthBand(FishAction):
    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        fish = base.sim.fish
        h = base.sim.tank.height
        low, high = base.traits["band.low"][f] * h, base.traits["band.high"][f] * h
        target = fish.position[f] + fish.forward[f] * 0.1
        target[:, 1] = 0.5 * (low + high)
        # at least a body length from the glass: a fish heading into a corner would
        # otherwise seek the corner itself and sink down it, stuck (the corner zone is
        # half a body length deep)
        margin = np.full((len(f), 3), 0.03)
        margin[:, 0] = margin[:, 2] = np.maximum(0.03, fish.body_length[f])
        base.sim.intents.seek_target[f] = np.clip(target, margin, base.sim.tank.size - margin)
        y = fish.position[f, 1]
        return np.where((y >= low) & (y <= high), SUCCESS, RUNNING)


MOVING_LEAVES = (Flee, Pause, Wander, School, WaitForSchool, KeepDepthBand)
