"""Fish actions for resting: find the way to a rest place of the species' kind, rest there.

GoToRestPlace follows the navigator's flow field (:mod:`btstudio.fish.navigation`) so a
fish reaches places hidden behind decoration instead of pushing into the rock in front
of them; Rest holds the fish at its spot, slowly, level (the profile's balance) and —
for schooling species — aligned with its resting school mates (the profile's alignment).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import IntArray, StateField
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import leaf_spec
from btstudio.fish.leaves.base import (
    ACTIONS,
    FishAction,
    kernels,
    leaf_kernels,
    profile_param,
    speed_param,
    statuses_for,
    tank_centre,
    world_of,
)
from btstudio.registry import NodeKind, ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld

F = ParamType.FLOAT


def choose_rest_places(
    ctx: TickContext, leaf: Any, agents: IntArray, base: FishWorld, fish: np.ndarray
) -> None:
    """Give each fish a rest place of its species' kind and a spot (rest point) in it.

    Schooling fish of one species share the place nearest their school's centre (they
    rest together); others take the place nearest to themselves. A fish that already
    holds a place of the right kind keeps it. The spot is a seeded random point within
    60 % of the place's radius, so fish do not pile onto one point.
    """
    pos = base.sim.fish.position
    species = base.sim.fish.species
    schools = base.traits.flag("schooling.schools")
    for s in np.unique(species[fish]):
        rows = np.flatnonzero(species[fish] == s)
        kind = base.species[int(s)].rest_kind
        places = base.rest_places_of(kind)
        f = fish[rows]
        if not places.size:
            base.rest_place[f] = -1
            continue
        keep = np.isin(base.rest_place[f], places)
        fresh = f[~keep]
        if not fresh.size:
            continue
        centres = base.rest_place_position(places)
        if schools[fresh[0]]:
            mates = np.flatnonzero(species == s)
            centre = pos[mates].mean(axis=0)
            held = base.rest_place[mates]
            held = held[np.isin(held, places)]
            if held.size:
                choice = np.full(fresh.size, np.bincount(held).argmax())
            else:
                choice = np.full(
                    fresh.size, places[np.argmin(np.linalg.norm(centres - centre, axis=1))]
                )
        else:
            d = np.linalg.norm(pos[fresh][:, None, :] - centres[None, :, :], axis=2)
            choice = places[np.argmin(d, axis=1)]
        base.rest_place[fresh] = choice
    placed = fish[base.rest_place[fish] >= 0]
    if placed.size:
        sub = agents[base.rest_place[fish] >= 0]
        u = np.stack([ctx.agent_uniform(leaf.node, sub, stream) for stream in range(3)], axis=1)
        radius = base.rest_place_radius(base.rest_place[placed]) * 0.6
        angle = 2 * np.pi * u[:, 0]
        r = radius * np.sqrt(u[:, 1])
        offset = np.stack(
            [r * np.cos(angle), (u[:, 2] - 0.5) * 0.3 * radius, r * np.sin(angle)], axis=1
        )
        point = base.rest_place_position(base.rest_place[placed]) + offset
        base.rest_point[placed] = base.sim.tank.clamp_inside(
            point, base.sim.fish.radius[placed] + 0.005
        )


@leaf_spec(
    "GoToRestPlace",
    NodeKind.ACTION,
    ACTIONS,
    "Finds the way to a rest place of the species' kind, around decoration.",
    "Switches to `profile` and follows the navigation flow field toward the chosen rest "
    "place (a geodesic distance field over the tank layout: no dead ends), seeking the "
    "waypoint about `lookahead` metres ahead on its path; seeks the spot itself once "
    "close. Succeeds on arrival; fails when the tank has no rest place of that kind.",
    (
        profile_param("go_rest"),
        speed_param(0.8),
        ParamSpec(
            "lookahead", F, "how far along the path to aim (m, in grid cells)", 0.05, 0.0, 1.0
        ),
        ParamSpec("arrive", F, "arrival distance from the spot (m)", 0.03, 0.0, 1.0),
    ),
    key_params=("profile",),
)
class GoToRestPlace(FishAction):
    STATE = (StateField("draws", np.int64, 0, reset_on_start=False),)
    TRUSTED_OUTPUT = True  # go_rest_update's statuses

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        choose_rest_places(ctx, self, agents, base, fish)

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        base, f = world_of(ctx, agents)
        next_cells, cell_size = base.flow_tables()
        cell = base.navigator.cell
        fish, intents = base.sim.fish, base.sim.intents
        status = statuses_for(agents)
        kernels.go_rest_update(
            f,
            fish.position,
            base.rest_point,
            base.rest_place,
            fish.radius,
            next_cells,
            cell_size,
            max(1, int(round(self.params["lookahead"] / cell))),
            2.5 * cell,
            base.sim.tank.size,
            float(self.params["speed"]),
            float(self.params["arrive"]),
            intents.seek_target,
            intents.speed_factor,
            status,
        )
        return status


@leaf_spec(
    "Rest",
    NodeKind.ACTION,
    ACTIONS,
    "Rests at its spot, levelled, aligned with resting school mates, until rested.",
    "Marks the fish as resting (fatigue recovers) and switches to `profile` (balance to "
    "level the body, alignment, a slow hold on the rest spot). Runs while it is the "
    "species' rest time or fatigue is above its rested threshold; then succeeds.",
    (profile_param("rest"), speed_param(0.06)),
    key_params=("profile",),
)
class Rest(FishAction):
    TRUSTED_OUTPUT = True  # rest_update's statuses

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        base.needs.resting[fish] = True
        missing = np.isnan(base.rest_point[fish, 0])
        base.rest_point[fish[missing]] = base.sim.fish.position[fish[missing]]

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        """Hold the spot (:func:`btstudio.fish.kernels.rest_hold`), slow but raised in a
        corner zone; done once rested in the active hours (one compiled call)."""
        base, f = world_of(ctx, agents)
        fish, traits, intents = base.sim.fish, base.traits, base.sim.intents
        cx, cz = tank_centre(base)
        status = statuses_for(agents)
        leaf_kernels.rest_update(
            f,
            traits.flag("schooling.schools"),
            traits.flag("schooling.rest_aligned"),
            base.needs.fatigue,
            traits["needs.rested_threshold"],
            traits["schedule.start"],
            traits["schedule.end"],
            base.hour % 24.0,
            fish.position,
            fish.forward,
            fish.species,
            base.rest_place,
            base.needs.resting,
            base.rest_point,
            base.rest_place_radii,
            fish.body_length,
            fish.radius,
            cx,
            cz,
            float(self.params["speed"]),
            intents.seek_target,
            intents.speed_factor,
            status,
        )
        return status

    def on_stop(self, ctx: TickContext, agents: IntArray) -> None:
        base, f = world_of(ctx, agents)
        base.needs.resting[f] = False


RESTING_LEAVES = (GoToRestPlace, Rest)
