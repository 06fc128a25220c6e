"""What one fish knows and wants right now: the designer's blackboard, read from the
engine's arrays (the studio's fish inspector shows it; nothing here changes state).

:func:`fish_facts` gathers, for fish ``i``: species and traits, needs with the
thresholds the species uses, the running action, tree and steering profile, perception
(the threat felt and where it comes from, the food it is after, its rival, school mates
in reach), intents (seek / flee targets, pursue / evade fish, speed factor) and each
steering behaviour's force this step (when the step kept its debug record).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from btstudio.engine.session import Session


@dataclass
class FishFacts:
    """One fish's facts (see the module docstring); vectors are ``(x, y, z)`` or None."""

    fish: int
    species: str
    tree: str
    action: str | None
    profile: str
    needs: dict[str, float]
    thresholds: dict[str, float]
    resting: bool
    threat: float
    threat_source: tuple[float, float, float] | None
    food: int
    food_position: tuple[float, float, float] | None
    rival: int
    rival_distance: float | None
    school_mates: int
    seek: tuple[float, float, float] | None
    flee: tuple[float, float, float] | None
    pursue: int
    evade: int
    speed_factor: float
    speed: float
    depth: float
    forces: dict[str, float] = field(default_factory=dict)  # behaviour -> |F| (N)
    traits: dict[str, float] = field(default_factory=dict)


def _vec(v: np.ndarray) -> tuple[float, float, float] | None:
    if not np.isfinite(v).all():
        return None
    return (float(v[0]), float(v[1]), float(v[2]))


def fish_facts(session: Session, i: int) -> FishFacts:
    """The facts of fish ``i`` now (IndexError if there is no such fish)."""
    world, fw = session.world, session.fish_world
    f = world.fish
    if not 0 <= i < f.n:
        raise IndexError(f"no fish {i}")
    traits = fw.traits
    species = session.species[int(f.species[i])]
    intents = world.intents
    names = session.steering.names()
    profile_index = int(intents.profile[i])
    tree = next((name for name, slot in session.trees.items() if i in slot.fish), "")
    food = int(fw.food_target[i])  # the item's ident
    row = int(world.food.index_of(np.array([food]))[0])
    food_pos = _vec(world.food.position[row]) if row >= 0 else None
    rival = int(fw.rival[i])
    rival_distance = (
        float(np.linalg.norm(f.position[rival] - f.position[i])) if 0 <= rival < f.n else None
    )
    same = np.flatnonzero((f.species == f.species[i]) & (np.arange(f.n) != i))
    reach = float(traits["schooling.lost_radius"][i])
    mates = int((np.linalg.norm(f.position[same] - f.position[i], axis=1) < reach).sum())
    level = float(fw.threats.level[i])
    forces: dict[str, float] = {}
    debug = session.last_debug
    if debug is not None and debug.n == f.n:
        forces = {b: float(np.linalg.norm(v[i])) for b, v in debug.forces.items()}
    return FishFacts(
        fish=i,
        species=species.name,
        tree=tree,
        action=session.action_of(i) if tree else None,
        profile=names[profile_index] if 0 <= profile_index < len(names) else str(profile_index),
        needs=session.needs_of(i),
        thresholds={
            "hunger: food ignored below": float(traits["feeding.min_hunger"][i]),
            "hunger: leaves the school above": float(traits["feeding.school_leave_hunger"][i]),
            "threat: panics above": float(traits["panic.threshold"][i]),
            "fatigue: tired above": float(traits["needs.tired_threshold"][i]),
            "fatigue: rested below": float(traits["needs.rested_threshold"][i]),
        },
        resting=bool(fw.needs.resting[i]),
        threat=level,
        threat_source=_vec(fw.threats.source[i]) if level > 0 else None,
        food=food,
        food_position=food_pos,
        rival=rival,
        rival_distance=rival_distance,
        school_mates=mates,
        seek=_vec(intents.seek_target[i]),
        flee=_vec(intents.flee_target[i]),
        pursue=int(intents.pursue_index[i]),
        evade=int(intents.evade_index[i]),
        speed_factor=float(intents.speed_factor[i]),
        speed=float(np.linalg.norm(f.velocity[i])),
        depth=float(f.position[i, 1]),
        forces=forces,
        traits={name: float(traits[name][i]) for name in traits.names()},
    )
