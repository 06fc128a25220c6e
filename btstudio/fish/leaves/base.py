"""What every fish action shares: the steering profile switch on start, intent helpers.

Actions write *intents* (ARCHITECTURE.md "Intents, then physics"): on start they switch
the fish's steering profile (once — not every tick, as the thesis's
``on_start_running`` hook intends) and reset its targets; while running they update
targets and the speed factor; steering reads the intents after all trees ticked.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any, TypeVar

import numpy as np

from btstudio.bt.agent_state import IntArray
from btstudio.bt.context import TickContext
from btstudio.bt.leaves import Leaf
from btstudio.bt.status import FAILED, STATUS_DTYPE, SUCCESS
from btstudio.registry import ParamSpec, ParamType

if TYPE_CHECKING:  # annotations only: the world (numba kernels) loads when a run starts
    from btstudio.fish import kernels, leaf_kernels, rivalry_kernels
    from btstudio.fish.fish_world import FishWorld, TreeView

CONDITIONS = "Fish/Conditions"
ACTIONS = "Fish/Actions"


class _Lazy:
    """A kernel module imported at its first attribute lookup (``btstudio validate``
    never loads numba); the attribute is then kept, so a leaf's later lookups cost what
    an instance attribute does (an import statement in ``update`` costs ~2 µs a call)."""

    def __init__(self, name: str) -> None:
        self._name = name

    def __getattr__(self, attr: str) -> Any:
        value = getattr(importlib.import_module(self._name), attr)
        setattr(self, attr, value)
        return value


if not TYPE_CHECKING:
    kernels = _Lazy("btstudio.fish.kernels")
    leaf_kernels = _Lazy("btstudio.fish.leaf_kernels")
    rivalry_kernels = _Lazy("btstudio.fish.rivalry_kernels")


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
    """The fish world and the world fish indices of ``agents`` (do not write into them:
    for the whole population they are the view's own array, not a gathered copy)."""
    view: TreeView = ctx.world
    fish = view.fish
    return view.base, fish if len(agents) == len(fish) else fish[agents]


def rows(values: np.ndarray, agents: IntArray) -> np.ndarray:
    """``values[agents]`` of a per-agent array (a leaf's memory field), for reading only:
    the array itself when ``agents`` is everyone (agents are sorted and unique)."""
    return values if len(agents) == len(values) else values[agents]


def tank_centre(base: FishWorld) -> tuple[float, float]:
    """The x and z of the tank's centre (the corner tests' ``cx``, ``cz``)."""
    tank = base.sim.tank
    return tank.width * 0.5, tank.depth * 0.5


_BY_MASK = np.array([FAILED, SUCCESS], dtype=STATUS_DTYPE)


def condition_statuses(mask: np.ndarray) -> np.ndarray:
    """A condition's boolean answers as statuses (True: SUCCESS, False: FAILED)."""
    return _BY_MASK[mask.astype(STATUS_DTYPE)]


def statuses_for(agents: IntArray) -> np.ndarray:
    """A fresh status array for ``agents``, for a kernel to fill."""
    return np.empty(len(agents), dtype=STATUS_DTYPE)


LeafType = TypeVar("LeafType", bound=type[Leaf])


def trusted(cls: LeafType) -> LeafType:
    """Mark a leaf type whose ``update`` always returns a fresh intp status array of the
    agents' length (``Leaf.TRUSTED_OUTPUT``: the runtime skips normalising it)."""
    cls.TRUSTED_OUTPUT = True
    return cls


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


CORNER_SPEED = 0.5
"""The least speed factor of a fish in a corner zone while it waits or rests: a fish
within a body length of two side walls (a corner zone twice the run report's,
:meth:`~btstudio.sim.tank.Tank.in_corner`) would hover in the corner (drag stops it
wherever it is), so it swims out first and slows down once clear
(``btstudio.fish.leaf_kernels``)."""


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
