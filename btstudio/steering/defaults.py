"""Built-in steering profiles: each species' default and the action profiles.

The species defaults (``school``, ``roam``, ``bottom``, ``territorial``) all carry the
behaviours of the thesis's default priority order - containment, obstacle avoidance,
separation, cohesion, alignment, level, wander - with species-typical weights and radii
(``bottom`` ranks level right after the safety behaviours, so that a crowd of loaches
cannot spend the force budget before the depth band is kept); ``btstudio
sim --steering-only`` swims every fish under its species' default. The action
profiles (``seek``, ``arrive``, ``flee``, ``pursue``, ``rest``, ``pause``) are what action
leaves switch to; tree and species files may override any of them by name.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING

import numpy as np

from btstudio.steering.profile import BehaviourEntry, SteeringProfile

if TYPE_CHECKING:
    from btstudio.sim.world import World
    from btstudio.steering.system import SteeringSystem

E = BehaviourEntry.of


def _safety() -> tuple[BehaviourEntry, ...]:
    return (E("containment"), E("obstacle_avoidance"))


@cache
def default_profile_names() -> frozenset[str]:
    """Names of the built-in profiles (computed once: the live validator asks on every
    edit and needs only the names)."""
    return frozenset(default_profiles())


def default_profiles() -> dict[str, SteeringProfile]:
    """A fresh dict of the built-in profiles by name."""
    profiles = (
        SteeringProfile(
            "school",
            (
                *_safety(),
                E("separation", weight=1.2, radius=0.04, fov_deg=300.0),
                # 0.4: each flocking row counts its own max_neighbours nearest in view
                # (filters before the cap); 0.6 then gave 0.77 polarization, 0.4 gives 0.85
                E("cohesion", weight=0.4, radius=0.25, fov_deg=300.0),
                E("alignment", weight=0.9, radius=0.15, fov_deg=300.0),
                E("level", weight=0.6),
                E("wander", weight=0.2, rate=0.1),
            ),
            doc="tight parallel school of small fish",
        ),
        SteeringProfile(
            "roam",
            (
                *_safety(),
                E("separation", weight=1.0, radius=0.1, fov_deg=300.0),
                E("cohesion", weight=0.05, radius=0.3, fov_deg=200.0),
                E("alignment", weight=0.05, radius=0.1, fov_deg=180.0),
                E("level", weight=0.6),
                E("wander", weight=0.5, rate=0.12, provenance_bias=0.5),
            ),
            doc="unhurried solitary roaming",
        ),
        SteeringProfile(
            "bottom",
            (
                *_safety(),
                E("level", weight=1.0, falloff=0.02),  # before flocking: the band comes first
                E("separation", weight=0.8, radius=0.05, fov_deg=300.0),
                E("cohesion", weight=0.1, radius=0.2, fov_deg=240.0),
                E("alignment", weight=0.05, radius=0.08, fov_deg=180.0),
                E("wander", weight=0.5, rate=0.15, vertical=0.0),
            ),
            doc="bottom dweller foraging over the sand; keeping low outranks flocking",
        ),
        SteeringProfile(
            "territorial",
            (
                *_safety(),
                E("separation", weight=1.2, radius=0.12, fov_deg=300.0),
                E("cohesion", weight=0.02, radius=0.2, fov_deg=180.0),
                E("alignment", weight=0.02, radius=0.1, fov_deg=180.0),
                E("level", weight=0.6),
                E("wander", weight=0.5, rate=0.2, vertical=0.2),
            ),
            doc="patrols its patch, keeps others at a distance",
        ),
        SteeringProfile(
            "seek",
            (
                *_safety(),
                E("seek", weight=1.0),
                E("separation", weight=0.5, radius=0.03),
            ),
            doc="swim straight for the seek target",
        ),
        SteeringProfile(
            "arrive",
            (
                *_safety(),
                E("seek", weight=1.0, slowing_radius=0.08),
                E("separation", weight=0.5, radius=0.03),
                E("balance", weight=0.3),
            ),
            doc="swim to the seek target and stop there",
        ),
        SteeringProfile(
            "flee",
            (
                *_safety(),
                E("flee"),
                E("evade"),
                E("separation", weight=0.5, radius=0.03),
            ),
            doc="panic: flee the flee point and evade the evade fish, raw forces",
        ),
        SteeringProfile(
            "pursue",
            (
                *_safety(),
                E("pursuit"),
                E("separation", weight=0.3, radius=0.03),
            ),
            doc="chase the pursue-target fish",
        ),
        SteeringProfile(
            "rest",
            (
                *_safety(),
                E("seek", weight=0.6, slowing_radius=0.1),
                E("separation", weight=0.6, radius=0.04),
                E("balance", weight=0.8),
            ),
            doc="settle at the seek target (the rest place), levelled",
        ),
        SteeringProfile(
            "pause",
            (
                *_safety(),
                E("separation", weight=0.4, radius=0.03),
                E("balance", weight=0.6),
            ),
            doc="stop and hover: drag brings the fish to rest",
        ),
    )
    return {p.name: p for p in profiles}


def assign_default_profiles(world: World, system: SteeringSystem) -> None:
    """Set each fish's profile intent to its species' default (``roam`` if unknown)."""
    names = system.names()
    fallback = "roam" if "roam" in names else names[0]
    table = np.array(
        [
            system.index_of(s.default_profile if s.default_profile in names else fallback)
            for s in world.species
        ],
        dtype=np.int64,
    )
    if world.fish.n:
        world.intents.profile = table[world.fish.species]
