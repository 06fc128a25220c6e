"""Fish actions that move the fish about: flee, pause, wander, school, wait, keep depth."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import leaf_spec
from btstudio.bt.status import RUNNING, SUCCESS
from btstudio.fish.leaves.base import (
    ACTIONS,
    FishAction,
    draw_duration,
    leaf_kernels,
    profile_param,
    rows,
    speed_param,
    statuses_for,
    tank_centre,
    timed_out,
    trusted,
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


def _durations() -> tuple[ParamSpec, ParamSpec]:
    return (
        ParamSpec("min_duration", D, "shortest run (s)", 4.0),
        ParamSpec("max_duration", D, "longest run (s)", 12.0),
    )


@trusted
class _Timed(FishAction):
    """An action that runs for a random duration in [min_duration, max_duration]."""

    STATE = _CLOCK

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        mem = self.memory(ctx)
        mem["started"][agents] = ctx.time
        mem["duration"][agents] = draw_duration(
            ctx, self, agents, self.params["min_duration"], self.params["max_duration"]
        )

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        """SUCCESS once the duration passed, else RUNNING (one compiled call)."""
        mem = self.memory(ctx)
        status = statuses_for(agents)
        leaf_kernels.timer_statuses(
            rows(mem["started"], agents), rows(mem["duration"], agents), ctx.time, status
        )
        return status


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
        mem, fish = self.memory(ctx), base.sim.fish
        cx, cz = tank_centre(base)
        status = statuses_for(agents)
        leaf_kernels.pause_statuses(
            f,
            rows(mem["started"], agents),
            rows(mem["duration"], agents),
            ctx.time,
            fish.position,
            fish.radius,
            fish.body_length,
            cx,
            cz,
            status,
        )
        return status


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
    TRUSTED_OUTPUT = True

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        t, fish = base.traits, base.sim.fish
        species, order, starts, social = base.perception.mate_tables()
        cx, cz = tank_centre(base)
        status = statuses_for(agents)
        leaf_kernels.wait_school_update(
            f,
            species,
            order,
            starts,
            social,
            t["schooling.lost_radius"],
            t["schooling.min_neighbours"],
            rows(self.memory(ctx)["started"], agents),
            float(self.params["timeout"]),
            ctx.time,
            fish.position,
            fish.radius,
            fish.body_length,
            cx,
            cz,
            float(self.params["speed"]),
            base.sim.intents.speed_factor,
            status,
        )
        return status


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
    TRUSTED_OUTPUT = True

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        """Seek 10 cm ahead at the band's middle, at least a body length from the glass:
        a fish heading into a corner would otherwise seek the corner itself and sink
        down it, stuck (the corner zone is half a body length deep)."""
        base, f = world_of(ctx, agents)
        fish, tank = base.sim.fish, base.sim.tank
        status = statuses_for(agents)
        leaf_kernels.depth_band_update(
            f,
            fish.position,
            fish.forward,
            fish.body_length,
            base.traits["band.low"],
            base.traits["band.high"],
            tank.height,
            tank.width,
            tank.height,
            tank.depth,
            base.sim.intents.seek_target,
            status,
        )
        return status


MOVING_LEAVES = (Flee, Pause, Wander, School, WaitForSchool, KeepDepthBand)
