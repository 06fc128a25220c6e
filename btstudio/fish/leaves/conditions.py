"""Fish conditions: one vectorised test per leaf over the fish that reach it.

Conditions that *find* something (food worth going for, a rival) also remember it in
the fish world (``food_target``, ``rival``), so the actions after them act on it; a
guard that re-checks every tick thereby also switches to better food that came into
view.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from btstudio.bt.agent_state import IntArray
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import condition
from btstudio.bt.status import FAILED, count_true, filled
from btstudio.fish.food_choice import choose_food
from btstudio.fish.leaves.base import (
    CONDITIONS,
    condition_statuses,
    leaf_kernels,
    statuses_for,
    trusted,
    world_of,
)
from btstudio.registry import ParamSpec, ParamType

F = ParamType.FLOAT


@trusted
@condition(
    "IsPanicking",
    CONDITIONS,
    "Succeeds when the perceived threat (a tap, a chasing rival) exceeds the panic threshold.",
    (
        ParamSpec(
            "sensitivity",
            F,
            "multiplier on the perceived threat (1 = the species')",
            1.0,
            0.0,
            10.0,
        ),
    ),
    key_params=("sensitivity",),
)
def is_panicking(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    """threat x (1 + stress_sensitivity x stress) x sensitivity > panic.threshold:
    stressed fish are jumpier and panic at weaker threats. No threat anywhere (most
    ticks): nobody panics (the threshold is never negative)."""
    base, f = world_of(ctx, agents)
    if not count_true(base.threats.level):
        return filled(len(f), FAILED)
    t = base.traits
    felt = base.threats.level[f] * (1.0 + t["panic.stress_sensitivity"][f] * base.needs.stress[f])
    return condition_statuses(felt * params["sensitivity"] > t["panic.threshold"][f])


@trusted
@condition(
    "IsFoodInterestingEnough",
    CONDITIONS,
    "Succeeds when food the species likes lies within the fish's food-interest radius "
    "(hunger vs distance); remembers the best such item as the food target.",
    (ParamSpec("radius_scale", F, "multiplier on the species' interest radius", 1.0, 0.0, 10.0),),
    key_params=("radius_scale",),
)
def is_food_interesting(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    """The interest radius is ``feeding.interest_radius x span^radius_exponent`` where span
    is how far hunger is above ``feeding.min_hunger`` (0 = sated, 1 = starving): a sated
    fish ignores food that a hungry one would cross the tank for. A schooling fish stays
    with its school (radius capped at ``schooling.lost_radius``) unless it is very hungry
    (``feeding.school_leave_hunger``). Which item: the species' taste for the food kind,
    the heights it feeds at and who already eats there (``btstudio.fish.food_choice``).
    Re-checked each tick, it also picks up better food."""
    base, f = world_of(ctx, agents)
    if not count_true(base.sim.food.alive):  # no food (most ticks): nobody is interested
        base.food_target[f] = -1
        return filled(len(f), FAILED)
    ident, _ = choose_food(base, f, base.interest_radius(f) * params["radius_scale"])
    base.food_target[f] = ident
    return condition_statuses(ident >= 0)


@trusted
@condition(
    "IsHungry",
    CONDITIONS,
    "Succeeds when hunger is above a threshold.",
    (ParamSpec("threshold", F, "hunger level (0..1)", 0.5, 0.0, 1.0),),
    key_params=("threshold",),
)
def is_hungry(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    hunger = base.needs.hunger
    status = statuses_for(agents)
    leaf_kernels.above_statuses(f, hunger, hunger, float(params["threshold"]), False, status)
    return status


@trusted
@condition(
    "IsTired",
    CONDITIONS,
    "Succeeds when fatigue is above the species' tired threshold (or the given one).",
    (
        ParamSpec(
            "threshold", F, "fatigue level; none: the species' tired_threshold", None, 0.0, 1.0
        ),
    ),
    key_params=("threshold",),
)
def is_tired(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    limit = params["threshold"]
    fatigue, tired = base.needs.fatigue, base.traits["needs.tired_threshold"]
    if limit is None:
        status = statuses_for(agents)
        leaf_kernels.above_statuses(f, fatigue, tired, 0.0, True, status)
        return status
    status = statuses_for(agents)
    leaf_kernels.above_statuses(f, fatigue, tired, float(limit), False, status)
    return status


@trusted
@condition(
    "IsRestTime",
    CONDITIONS,
    "Succeeds outside the species' active hours (by day for nocturnal species).",
)
def is_rest_time(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    t = base.traits
    status = statuses_for(agents)
    leaf_kernels.rest_time_statuses(
        f, t["schedule.start"], t["schedule.end"], base.hour % 24.0, status
    )
    return status


@trusted
@condition(
    "IsRivalTooClose",
    CONDITIONS,
    "Succeeds when a rival is inside the fish's territory: a fish of its species, not its "
    "partner, within the territory radius of its home; remembers the one nearest the home.",
    (ParamSpec("radius_scale", F, "multiplier on the species' territory radius", 1.0, 0.0, 10.0),),
    key_params=("radius_scale",),
)
def is_rival_too_close(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    """Only territorial species have homes (:mod:`btstudio.fish.territory`); a fish of
    another species is never a rival, nor is one that merely swims by outside."""
    # territory.intruders' question for these fish only, in one compiled call
    base, f = world_of(ctx, agents)
    species, order, starts, _ = base.perception.mate_tables()
    status = statuses_for(agents)
    leaf_kernels.rival_statuses(
        f,
        base.sim.fish.position,
        base.home,
        base.partner,
        species,
        order,
        starts,
        base.traits["rivalry.territory_radius"],
        float(params["radius_scale"]),
        base.rival,
        status,
    )
    return status


@trusted
@condition(
    "IsStrongerThanRival",
    CONDITIONS,
    "Succeeds when the fish's fighting strength (less fatigue) beats its rival's.",
    (ParamSpec("margin", F, "how much stronger it must be (fraction)", 0.0, 0.0, 10.0),),
    key_params=("margin",),
)
def is_stronger(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    """Effective strength = strength x (1 - fatigue / 2); the rival found by
    IsRivalTooClose is compared."""
    base, f = world_of(ctx, agents)
    rival = base.rival[f]
    has = rival >= 0
    r = np.where(has, rival, 0)
    eff = base.strength * (1.0 - 0.5 * base.needs.fatigue)
    return condition_statuses(has & (eff[f] > eff[r] * (1.0 + params["margin"])))


@trusted
@condition(
    "IsFitToFight",
    CONDITIONS,
    "Succeeds unless the fish is too tired or too stressed to fight (tired fish avoid fights).",
    (ParamSpec("max_stress", F, "stress above which it avoids fights", 0.6, 0.0, 1.0),),
    key_params=("max_stress",),
)
def is_fit_to_fight(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    needs = base.needs
    return condition_statuses(
        (needs.fatigue[f] <= base.traits["rivalry.max_fatigue"][f])
        & (needs.stress[f] <= params["max_stress"])
    )


@trusted
@condition(
    "HasLostSchool",
    CONDITIONS,
    "Succeeds for a schooling fish with fewer than its species' min_neighbours school mates "
    "within lost_radius.",
    (ParamSpec("radius_scale", F, "multiplier on the species' lost radius", 1.0, 0.0, 10.0),),
    key_params=("radius_scale",),
)
def has_lost_school(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    t = base.traits
    species, order, starts, social = base.perception.mate_tables()
    status = statuses_for(agents)
    leaf_kernels.lost_school_statuses(
        f,
        base.sim.fish.position,
        species,
        order,
        starts,
        social,
        t["schooling.lost_radius"],
        float(params["radius_scale"]),
        t["schooling.min_neighbours"],
        t.flag("schooling.schools"),
        status,
    )
    return status


@trusted
@condition("IsSchooling", CONDITIONS, "Succeeds for fish of a schooling species.")
def is_schooling(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    status = statuses_for(agents)
    leaf_kernels.flag_statuses(f, base.traits.flag("schooling.schools"), True, status)
    return status


@trusted
@condition(
    "IsOutsideDepthBand",
    CONDITIONS,
    "Succeeds when the fish is outside its species' depth band by more than a margin.",
    (ParamSpec("margin", F, "tolerance in percent of the tank height", 0.0, 0.0, 100.0),),
    key_params=("margin",),
)
def is_outside_band(ctx: TickContext, agents: IntArray, params: dict[str, Any]) -> Any:
    base, f = world_of(ctx, agents)
    t = base.traits
    status = statuses_for(agents)
    leaf_kernels.outside_band_statuses(
        f,
        base.sim.fish.position,
        base.sim.tank.height,
        t["band.low"],
        t["band.high"],
        params["margin"] / 100.0,
        status,
    )
    return status


CONDITION_LEAVES = (
    is_panicking,
    is_food_interesting,
    is_hungry,
    is_tired,
    is_rest_time,
    is_rival_too_close,
    is_stronger,
    is_fit_to_fight,
    has_lost_school,
    is_schooling,
    is_outside_band,
)
