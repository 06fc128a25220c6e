"""Courtship of a pair at dawn (beyond the thesis, from its future work, 6.5): display
to the partner, tail-beating side by side, cleaning a flat stone to spawn on.

Pairs and homes come from :mod:`btstudio.fish.territory` (``rivalry.pairs``). Both
partners run the same branch of the same tree, so the two sides of each step meet: they
circle each other with fins spread, swim flank to flank around their home, then both
pick over the stone in their territory.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import condition, leaf_spec
from btstudio.bt.status import FAILED, RUNNING, SUCCESS, filled
from btstudio.fish.leaves.base import (
    ACTIONS,
    CONDITIONS,
    FishAction,
    condition_statuses,
    profile_param,
    speed_param,
    timed_out,
    trusted,
    world_of,
)
from btstudio.fish.leaves.fighting import circle_target
from btstudio.registry import NodeKind, ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld

D = ParamType.DURATION
F = ParamType.FLOAT
_STARTED = (StateField("started", np.float64, 0.0),)


def _partner_distance(base: FishWorld, fish: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    partner = base.partner[fish]
    has = partner >= 0
    pos = base.sim.fish.position
    d = np.linalg.norm(pos[fish] - pos[np.where(has, partner, fish)], axis=1)
    return np.where(has, d, np.inf), has


@trusted
@condition(
    "IsCourtshipTime",
    CONDITIONS,
    "Succeeds at dawn for a fish whose partner is near: between `from_hour` and `to_hour` "
    "of the day, partner within `partner_radius`.",
    (
        ParamSpec("from_hour", F, "courtship begins (hour of the day)", 7.0, 0.0, 24.0),
        ParamSpec("to_hour", F, "courtship ends (hour of the day)", 9.0, 0.0, 24.0),
        ParamSpec("partner_radius", F, "partner at most this far (m)", 0.5, 0.0, 10.0),
    ),
    key_params=("from_hour", "to_hour"),
)
def is_courtship_time(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    """Dawn by default: from the clock's sunrise (7 h) for two hours."""
    base, f = world_of(ctx, agents)
    start, end, h = params["from_hour"], params["to_hour"], base.hour
    dawn = start <= h < end if start <= end else (h >= start or h < end)
    if not dawn:
        return filled(len(f), FAILED)
    d, has = _partner_distance(base, f)
    return condition_statuses(has & (d <= params["partner_radius"]))


@leaf_spec(
    "CourtPartner",
    NodeKind.ACTION,
    ACTIONS,
    "Courtship display: circles the partner broadside with its fins spread.",
    "Switches to `profile` and circles its partner at `distance` (centre to centre) with "
    "its flank turned to it and its fins spread (the pose's display); succeeds after "
    "`duration`; fails without a partner. Counted in courtships.",
    (
        profile_param("court"),
        speed_param(0.45),
        ParamSpec("duration", D, "how long it displays (s)", 4.0),
        ParamSpec("distance", F, "display distance, centre to centre (m)", 0.07, 0.0),
    ),
    key_params=("profile", "duration"),
)
class CourtPartner(FishAction):
    STATE = _STARTED

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time
        base.counters["courtships"][fish[base.partner[fish] >= 0]] += 1

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        has = base.partner[f] >= 0
        base.display_target[f] = np.where(has, 1.0, 0.0)
        h = f[has]
        if h.size:
            base.sim.intents.seek_target[h] = circle_target(
                base, h, base.partner[h], self.params["distance"]
            )
        late = timed_out(
            ctx, self.memory(ctx)["started"][agents], np.full(len(f), self.params["duration"])
        )
        return np.where(~has, FAILED, np.where(late, SUCCESS, RUNNING))

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        base, f = world_of(ctx, agents)
        base.display_target[f] = 0.0


@leaf_spec(
    "TailBeat",
    NodeKind.ACTION,
    ACTIONS,
    "Tail-beating side by side: the pair swims flank to flank around its home.",
    "Switches to `profile`; the partner with the lower fish number leads in a circle of "
    "`circle` metres around the pair's home, the other keeps `spacing` metres beside it, "
    "both with fins spread and tails beating briskly. Succeeds after `duration`; fails "
    "without a partner or a home.",
    (
        profile_param("court"),
        speed_param(0.8),
        ParamSpec("duration", D, "how long they swim side by side (s)", 5.0),
        ParamSpec("circle", F, "radius of the circle around the home (m)", 0.1, 0.0),
        ParamSpec("spacing", F, "distance between the two, centre to centre (m)", 0.035, 0.0),
    ),
    key_params=("profile", "duration"),
)
class TailBeat(FishAction):
    STATE = _STARTED

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        self.memory(ctx)["started"][agents] = ctx.time

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        partner = base.partner[f]
        ok = (partner >= 0) & ~np.isnan(base.home[f, 0])
        base.display_target[f] = np.where(ok, 0.7, 0.0)
        fish = base.sim.fish
        lead = f[ok & (f < partner)]
        if lead.size:
            base.sim.intents.seek_target[lead] = _around(base, lead, self.params["circle"])
        follow = f[ok & (f > partner)]
        if follow.size:
            leader = base.partner[follow]
            fwd = fish.forward[leader]
            side = np.stack([-fwd[:, 2], np.zeros(follow.size), fwd[:, 0]], axis=1)
            side /= np.maximum(np.linalg.norm(side, axis=1), 1e-9)[:, None]
            off = fish.position[follow] - fish.position[leader]
            sense = np.where(np.einsum("ij,ij->i", off, side) < 0, -1.0, 1.0)
            target = fish.position[leader] + self.params["spacing"] * sense[:, None] * side
            base.sim.intents.seek_target[follow] = target + 0.02 * fwd
        late = timed_out(
            ctx, self.memory(ctx)["started"][agents], np.full(len(f), self.params["duration"])
        )
        return np.where(~ok, FAILED, np.where(late, SUCCESS, RUNNING))

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        base, f = world_of(ctx, agents)
        base.display_target[f] = 0.0


def _around(base: FishWorld, fish: np.ndarray, radius: float) -> np.ndarray:
    """A point ahead on a horizontal circle of ``radius`` around each fish's home, at a
    height between its band's low edge and the home."""
    pos = base.sim.fish.position
    home = base.home[fish]
    r = pos[fish] - home
    r[:, 1] = 0.0
    norm = np.maximum(np.linalg.norm(r, axis=1), 1e-9)[:, None]
    r = np.where(norm > 1e-6, r / norm, [1.0, 0.0, 0.0])
    tangent = np.stack([r[:, 2], np.zeros(len(fish)), -r[:, 0]], axis=1)
    sense = np.where(np.einsum("ij,ij->i", tangent, base.sim.fish.forward[fish]) < 0, -1.0, 1.0)
    a = np.radians(40.0)
    target = home + radius * (np.cos(a) * r + np.sin(a) * sense[:, None] * tangent)
    target[:, 1] = np.maximum(home[:, 1], base.traits["band.low"][fish] * base.sim.tank.height)
    margin = np.maximum(0.03, base.sim.fish.body_length[fish])[:, None]
    return np.clip(target, margin, base.sim.tank.size - margin)


@leaf_spec(
    "CleanStone",
    NodeKind.ACTION,
    ACTIONS,
    "Cleans the flat stone in the territory: hovers over it, picking at its surface.",
    "Switches to `profile`, swims to the rest place of kind `stone` nearest its home "
    "(within `reach` territory radii of it) and picks at spots over its surface, "
    "`hover` metres above it, a new spot every `pick` seconds. Succeeds after "
    "`duration` at the stone; fails when there is no stone in reach or no home.",
    (
        profile_param("clean"),
        speed_param(0.35),
        ParamSpec("duration", D, "how long it cleans once there (s)", 6.0),
        ParamSpec("reach", F, "the stone at most this many territory radii from home", 2.0, 0.0),
        ParamSpec("hover", F, "height of the snout over the stone (m)", 0.02, 0.0),
        ParamSpec("pick", D, "a new spot every this many seconds", 0.8),
    ),
    key_params=("profile", "duration"),
)
class CleanStone(FishAction):
    STATE = (
        StateField("stone", np.int64, -1),
        StateField("arrived", np.float64, -1.0),
        StateField("picked", np.float64, -1.0),
        StateField("spot_x", np.float64, 0.0),
        StateField("spot_z", np.float64, 0.0),
        StateField("draws", np.int64, 0, reset_on_start=False),
    )

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        stones = base.rest_places_of("stone")
        mem = self.memory(ctx)
        if not stones.size:
            return
        where = base.rest_place_position(stones)
        home = base.home[fish]
        d = np.linalg.norm(home[:, None, :] - where[None, :, :], axis=2)
        d = np.where(np.isnan(d), np.inf, d)
        best = np.argmin(d, axis=1)
        reach = self.params["reach"] * base.traits["rivalry.territory_radius"][fish]
        ok = d[np.arange(fish.size), best] <= reach
        mem["stone"][agents] = np.where(ok, stones[best], -1)

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        mem = self.memory(ctx)
        stone = mem["stone"][agents]
        ok = stone >= 0
        if not ok.any():
            return np.full(len(f), FAILED)
        s = np.maximum(stone, 0)
        centre = base.rest_place_position(s)
        spread = 0.6 * base.rest_place_radius(s)
        due = ok & (ctx.time - mem["picked"][agents] >= self.params["pick"] - 1e-9)
        if due.any():
            a = agents[due]
            assert self.node is not None
            angle = 2.0 * np.pi * ctx.agent_uniform(self.node, a)
            r = spread[due] * np.sqrt(ctx.agent_uniform(self.node, a))
            mem["spot_x"][a], mem["spot_z"][a] = r * np.cos(angle), r * np.sin(angle)
            mem["picked"][a] = ctx.time
        spot = centre.copy()
        spot[:, 0] += mem["spot_x"][agents]
        spot[:, 2] += mem["spot_z"][agents]
        spot[:, 1] += self.params["hover"]
        fish = base.sim.fish
        snout = fish.position[f] + fish.forward[f] * (0.5 * fish.body_length[f])[:, None]
        base.sim.intents.seek_target[f[ok]] = (spot - (snout - fish.position[f]))[ok]
        here = ok & (np.linalg.norm(snout - centre, axis=1) < base.rest_place_radius(s) + 0.03)
        arrived = mem["arrived"][agents]
        arrived = np.where(here & (arrived < 0), ctx.time, arrived)
        mem["arrived"][agents] = arrived
        done = (arrived >= 0) & timed_out(ctx, arrived, np.full(len(f), self.params["duration"]))
        return np.where(~ok, FAILED, np.where(done, SUCCESS, RUNNING))


COURTSHIP_LEAVES = (is_courtship_time, CourtPartner, TailBeat, CleanStone)
