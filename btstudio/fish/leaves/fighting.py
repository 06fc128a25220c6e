"""Fish actions between rivals: display, feint attack, chase, evading the stronger one,
and going back to the home the fish defends (:mod:`btstudio.fish.territory`).

A fight escalates: a display first (broadside, fins spread: the pose shows it), then,
if the intruder is still inside the territory, a feint or a chase; every step of it
de-escalates as soon as the intruder has left the territory.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import condition, leaf_spec
from btstudio.fish.leaves.base import (
    ACTIONS,
    CONDITIONS,
    FishAction,
    condition_statuses,
    leaf_kernels,
    profile_param,
    rivalry_kernels,
    rows,
    speed_param,
    statuses_for,
    trusted,
    world_of,
)
from btstudio.registry import NodeKind, ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld

D = ParamType.DURATION
F = ParamType.FLOAT
_STARTED = (StateField("started", np.float64, 0.0),)


def rival_left(base: FishWorld, fish: np.ndarray, radii: float) -> np.ndarray:
    """True where the fish's rival is ``radii`` territory radii or more from its home."""
    rival = base.rival[fish]
    pos = base.sim.fish.position[np.where(rival >= 0, rival, fish)]
    d = np.linalg.norm(pos - base.home[fish], axis=1)
    far = d >= radii * base.traits["rivalry.territory_radius"][fish]
    return (rival >= 0) & far  # a fish without a home (NaN) never sees its rival leave


def circle_target(
    base: FishWorld, fish: np.ndarray, other: np.ndarray, radius: float
) -> np.ndarray:
    """A point to seek so the fish circles ``other`` at ``radius``, flank turned to it.

    An orbit field: heading along the horizontal tangent (in the sense the fish already
    swims), turned inward (outward) by up to 45 degrees while it is outside (inside)
    the circle, so on the circle it swims broadside to ``other``
    (:func:`btstudio.fish.rivalry_kernels.circle_point`).
    """
    f = base.sim.fish
    return rivalry_kernels.circle_targets(
        np.asarray(fish, dtype=np.int64),
        np.asarray(other, dtype=np.int64),
        float(radius),
        f.position,
        f.forward,
        f.body_length,
        base.sim.tank.size,
    )


@leaf_spec(
    "Display",
    NodeKind.ACTION,
    ACTIONS,
    "Threat display at the rival: broadside, fins spread, before any attack.",
    "Switches to `profile` and circles the rival found by IsRivalTooClose at `distance` "
    "(centre to centre), its flank turned to the rival and its fins spread (the pose's "
    "display, eased in and out); it backs off (evades, quicker) while the rival is within "
    "0.75 `distance`. Succeeds after `duration`, or as soon as the rival is "
    "`leave` territory radii from the home (put IsRivalTooClose after it to escalate only "
    "against an intruder that stayed); fails without a rival. Counted in displays.",
    (
        profile_param("display"),
        speed_param(0.5),
        ParamSpec("duration", D, "how long it displays (s)", 2.5),
        ParamSpec("distance", F, "display distance, centre to centre (m)", 0.1, 0.0),
        ParamSpec("leave", F, "rival this many territory radii from the home = gone", 1.0, 0.0),
    ),
    key_params=("profile", "duration"),
)
class Display(FishAction):
    STATE = _STARTED
    TRUSTED_OUTPUT = True  # display_update's statuses

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time
        has = base.rival[fish] >= 0
        base.counters["displays"][fish[has]] += 1

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        fish, intents, p = base.sim.fish, base.sim.intents, self.params
        status = statuses_for(agents)
        rivalry_kernels.display_update(
            f,
            rows(self.memory(ctx)["started"], agents),
            ctx.time,
            base.rival,
            fish.position,
            fish.forward,
            fish.body_length,
            base.home,
            base.traits["rivalry.territory_radius"],
            base.sim.tank.size,
            float(p["distance"]),
            float(p["speed"]),
            float(p["leave"]),
            float(p["duration"]),
            base.display_target,
            intents.evade_index,
            intents.speed_factor,
            intents.seek_target,
            status,
        )
        return status

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        base, f = world_of(ctx, agents)
        base.display_target[f] = 0.0


class _Attack(FishAction):
    STATE: ClassVar[tuple[StateField, ...]] = _STARTED
    COUNTER = "chases"
    TRUSTED_OUTPUT = True  # attack_update's / feint_update's statuses

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time
        has = base.rival[fish] >= 0
        base.counters[self.COUNTER][fish[has]] += 1
        base.chasing[fish] = has
        base.sim.intents.pursue_index[fish] = base.rival[fish]

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        status = statuses_for(agents)
        rivalry_kernels.attack_update(
            f,
            rows(self.memory(ctx)["started"], agents),
            np.asarray(self.duration(base, f), dtype=float),
            ctx.time,
            base.rival,
            base.sim.fish.position,
            base.home,
            base.traits["rivalry.territory_radius"],
            float(self.params["chase_off"]),
            base.sim.intents.pursue_index,
            status,
        )
        return status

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
    "Chases the intruder out of the territory.",
    "Switches to `profile` and pursues the rival found by IsRivalTooClose (the chased fish "
    "feels threatened). Succeeds after `duration` x (0.5 + the species' aggression) or "
    "once the rival is `chase_off` territory radii from the home (driven out: the fight "
    "de-escalates); fails without a rival. Counted in chases.",
    (
        profile_param("chase"),
        speed_param(1.3),
        ParamSpec("duration", D, "longest chase (s)", 4.0),
        ParamSpec("chase_off", F, "rival this many territory radii from the home = done", 1.3, 0.0),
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
    "A dash at the rival that turns away at a minimum distance: it never touches.",
    "Switches to `profile` and dashes at the rival (pursuit). Before the gap (centre to "
    "centre) could close below `min_distance` - judged from the closing speed, the "
    "braking the fish's force allows (with a margin) and one step of latency - it turns "
    "away and evades the rival for `retreat` seconds, then succeeds. Succeeds too after "
    "`duration` without turning or once the rival is `chase_off` territory radii from "
    "the home; fails without a rival, or at once when the rival is already inside "
    "`min_distance` (no room for a feint). Counted in feints.",
    (
        profile_param("feint"),
        speed_param(1.6),
        ParamSpec("duration", D, "longest dash (s)", 1.0),
        ParamSpec("min_distance", F, "closest approach, centre to centre (m)", 0.06, 0.0),
        ParamSpec("retreat", D, "how long it turns away (s)", 0.6),
        ParamSpec("chase_off", F, "rival this many territory radii from the home = done", 1.3, 0.0),
    ),
    key_params=("profile", "min_distance"),
)
class FeintAttack(_Attack):
    COUNTER = "feints"
    STATE = (*_STARTED, StateField("turned", np.float64, -1.0))

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        mem, fish, intents, p = self.memory(ctx), base.sim.fish, base.sim.intents, self.params
        turned = mem["turned"][agents]
        status = statuses_for(agents)
        rivalry_kernels.feint_update(
            f,
            mem["started"][agents],
            turned,
            ctx.time,
            base.sim.dt,
            base.rival,
            fish.position,
            fish.velocity,
            fish.max_force,
            fish.mass,
            base.home,
            base.traits["rivalry.territory_radius"],
            np.array([p["min_distance"], p["duration"], p["retreat"], p["chase_off"]], float),
            intents.pursue_index,
            intents.evade_index,
            base.chasing,
            status,
        )
        mem["turned"][agents] = turned
        return status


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
    TRUSTED_OUTPUT = True  # avoid_update's statuses

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time
        base.sim.intents.evade_index[fish] = base.rival[fish]

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        status = statuses_for(agents)
        leaf_kernels.avoid_update(
            f,
            rows(self.memory(ctx)["started"], agents),
            float(self.params["duration"]),
            ctx.time,
            base.rival,
            base.sim.fish.position,
            base.traits["rivalry.rival_radius"],
            float(self.params["distance"]),
            base.sim.intents.evade_index,
            status,
        )
        return status


def _from_home(base: FishWorld, fish: np.ndarray) -> np.ndarray:
    """Horizontal distance of each fish from its home (inf without one)."""
    d = base.sim.fish.position[fish] - base.home[fish]
    d = np.hypot(d[:, 0], d[:, 2])
    return np.where(np.isnan(d), np.inf, d)


@trusted
@condition(
    "IsAwayFromHome",
    CONDITIONS,
    "Succeeds when the fish has a home (territorial species) and is farther from it than "
    "`radius_scale` territory radii (measured across the ground).",
    (ParamSpec("radius_scale", F, "multiplier on the species' territory radius", 1.0, 0.0, 10.0),),
    key_params=("radius_scale",),
)
def is_away_from_home(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    d = _from_home(base, f)
    return condition_statuses(
        np.isfinite(d) & (d > params["radius_scale"] * base.traits["rivalry.territory_radius"][f])
    )


@leaf_spec(
    "GoHome",
    NodeKind.ACTION,
    ACTIONS,
    "Swims back to the spot it defends.",
    "Switches to `profile` and seeks its home at its own height (the depth band keeps it "
    "level); succeeds within `arrive` territory radii of the home (across the ground); "
    "fails for a fish without a home.",
    (
        profile_param("home"),
        speed_param(0.7),
        ParamSpec("arrive", F, "done within this many territory radii", 0.5, 0.0, 10.0),
    ),
    key_params=("profile",),
)
class GoHome(FishAction):
    TRUSTED_OUTPUT = True  # go_home_update's statuses

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        status = statuses_for(agents)
        rivalry_kernels.go_home_update(
            f,
            base.sim.fish.position,
            base.home,
            base.traits["rivalry.territory_radius"],
            float(self.params["arrive"]),
            base.sim.intents.seek_target,
            status,
        )
        return status


FIGHTING_LEAVES = (Display, FeintAttack, Chase, AvoidRival, is_away_from_home, GoHome)
