"""World state as arrays: tank, obstacles, food, clock, fish, intents, radar, RNG.

Frame and units (see :mod:`btstudio.sim.tank`): metres and seconds; x = width, y = up
(0 bottom, ``height`` surface), z = depth with the front glass at z = depth.
"""

from typing import TYPE_CHECKING, Any

from btstudio.sim.aquarium import Aquarium, ClockSettings, PopulationEntry
from btstudio.sim.clock import Clock
from btstudio.sim.decoration import (
    DECORATION_KINDS,
    REST_KINDS,
    Decoration,
    Obstacles,
    RestPlace,
    Sphere,
)
from btstudio.sim.fish_state import FishState
from btstudio.sim.food import FoodPellets
from btstudio.sim.intents import Intents
from btstudio.sim.species_params import BUILTIN_SPECIES, SpeciesPhysics
from btstudio.sim.tank import Tank

if TYPE_CHECKING:
    from btstudio.sim.world import World


def __getattr__(name: str) -> Any:
    """``World`` loads on first use: it imports the compiled (numba) motion kernels, which
    reading a file (``btstudio validate``) never needs."""
    if name == "World":
        from btstudio.sim.world import World

        return World
    raise AttributeError(f"module 'btstudio.sim' has no attribute {name!r}")


__all__ = [
    "BUILTIN_SPECIES",
    "DECORATION_KINDS",
    "REST_KINDS",
    "Aquarium",
    "Clock",
    "ClockSettings",
    "Decoration",
    "FishState",
    "FoodPellets",
    "Intents",
    "Obstacles",
    "PopulationEntry",
    "RestPlace",
    "SpeciesPhysics",
    "Sphere",
    "Tank",
    "World",
]
