"""What every fish action shares: the steering profile switch on start, intent helpers.

Actions write *intents* (ARCHITECTURE.md "Intents, then physics"): on start they switch
the fish's steering profile (once — not every tick, as the thesis's
``on_start_running`` hook intends) and reset its targets; while running they update
targets and the speed factor; steering reads the intents after all trees ticked.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from btstudio.bt.agent_state import IntArray
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import Leaf
from btstudio.registry import ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish.fish_world import FishWorld, TreeView

CONDITIONS = "Fish/Conditions"
ACTIONS = "Fish/Actions"


def profile_param(default: str) -> ParamSpec:
    """The ``profile`` parameter of an action: a profile of the tree's ``steering:``."""
    return ParamSpec(
        "profile",
        ParamType.PROFILE,
        "steering profile (priority table) switched on when the action starts",
        default,
    )


def speed_param(default: float, doc: str = "speed factor (x the species' max speed)") -> ParamSpec:
    return ParamSpec("speed", ParamType.FLOAT, doc, default, 0.0, 5.0)


def world_of(ctx: TickContext, agents: IntArray) -> tuple[FishWorld, np.ndarray]:
    """The fish world and the world fish indices of ``agents``."""
    view: TreeView = ctx.world
    return view.base, view.fish[agents]


class FishAction(Leaf):
    """Base of fish actions: switches ``profile`` and resets targets when starting.

    Subclasses override :meth:`begin` (after the switch) and :meth:`update`.
    """

    def on_start(self, ctx: TickContext, agents: IntArray) -> None:
        view: TreeView = ctx.world
        base, fish = view.base, view.fish[agents]
        intents = base.sim.intents
        intents.profile[fish] = view.profile(self.params["profile"])
        intents.seek_target[fish] = np.nan
        intents.flee_target[fish] = np.nan
        intents.pursue_index[fish] = -1
        intents.evade_index[fish] = -1
        intents.speed_factor[fish] = float(self.params.get("speed", 1.0))
        base.display_target[fish] = 0.0  # fins fold unless the new action displays
        self.begin(ctx, agents, base, fish)

    def begin(self, ctx: TickContext, agents: IntArray, base: FishWorld, fish: np.ndarray) -> None:
        """Action-specific set-up (targets, timers) after the profile switch."""

    def update(self, ctx: TickContext, agents: IntArray) -> Any:
        raise NotImplementedError


CORNER_SPEED = 0.5  # the least speed factor of a slow action's fish in a corner zone


def out_of_corners(base: FishWorld, fish: np.ndarray, speed: float) -> np.ndarray:
    """``speed`` for each of ``fish``, raised to :data:`CORNER_SPEED` for those within a
    body length of two side walls: a fish that waits or rests there would hover in the
    corner (drag stops it wherever it is), so it swims out first and slows down once
    clear."""
    return np.where(cornered(base, fish), max(speed, CORNER_SPEED), speed)


def cornered(base: FishWorld, fish: np.ndarray) -> np.ndarray:
    """True for each of ``fish`` within a body length of two side walls (a corner zone
    twice the run report's, :meth:`~btstudio.sim.tank.Tank.in_corner`)."""
    f = base.sim.fish
    return base.sim.tank.in_corner(f.position[fish], f.radius[fish], f.body_length[fish])


def timed_out(ctx: TickContext, started: np.ndarray, duration: np.ndarray) -> np.ndarray:
    """True where ``duration`` seconds have passed since ``started``."""
    return ctx.time - started >= duration - 1e-9


def draw_duration(
    ctx: TickContext, leaf: Leaf, agents: IntArray, low: float, high: float
) -> np.ndarray:
    """A seeded random duration per agent in [low, high] (per-agent random stream)."""
    if high <= low:
        return np.full(len(agents), low)
    assert leaf.node is not None
    return low + (high - low) * ctx.agent_uniform(leaf.node, agents)
