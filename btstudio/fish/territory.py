"""Territories and pairs: who defends which spot, and against whom.

Fish of a territorial species (``rivalry.territorial``) each defend a *home*: a point near
the bottom chosen once at the start. Species that live in pairs (``rivalry.pairs``, the
ram cichlids) are paired in the order of their fish (1st with 2nd, 3rd with 4th, ...;
an odd one out stays single) and a pair shares its home. Homes come from the aquarium's
rest places in the lower quarter of the tank, crevices excepted (a crevice is a hiding
place, not a spot to defend): a flat ``stone`` first (cichlid pairs claim a spawning
stone), then for each further pair or single the free place farthest from the homes
already taken (territories as far apart as the places allow; the very first, without a
stone, takes the place nearest to where it starts). When no place is left the home is
the start point itself, at the bottom. Start points come from the seeded population, so
homes are deterministic by seed and draw no random numbers (the run's other draws stay
where they were).

A *rival* is a fish of the same species, not the partner, inside the territory radius
around the home (:func:`intruders`): the defender cares about who is on its spot, not
about who happens to swim by elsewhere.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:  # annotations only: perception loads scipy, `validate` must not
    from btstudio.fish.perception import Perception
    from btstudio.sim.decoration import RestPlace

HOME_KINDS_EXCLUDED = ("crevice", "surface")
HOME_LEVEL = 0.25  # homes are rest places below this fraction of the tank height


def assign_partners(species_index: np.ndarray, pairs: np.ndarray) -> np.ndarray:
    """Partner fish index per fish (-1: single); ``pairs[s]``: species ``s`` pairs up."""
    n = species_index.size
    partner = np.full(n, -1, dtype=np.int64)
    for s in np.flatnonzero(pairs):
        members = np.flatnonzero(species_index == s)
        for a, b in zip(members[0::2], members[1::2], strict=False):
            partner[a], partner[b] = b, a
    return partner


def assign_homes(
    positions: np.ndarray,
    species_index: np.ndarray,
    territorial: np.ndarray,
    partner: np.ndarray,
    places: Sequence[RestPlace],
    tank_height: float,
) -> np.ndarray:
    """Home point per fish (NaN rows for fish of non-territorial species); see the module
    docstring for the rule. ``territorial[s]``: species ``s`` defends territories."""
    n = species_index.size
    home = np.full((n, 3), np.nan)
    spots = [
        p
        for p in places
        if p.kind not in HOME_KINDS_EXCLUDED and p.position[1] <= HOME_LEVEL * tank_height
    ]
    spots.sort(key=lambda p: p.kind != "stone")  # stable: stones first, then file order
    free = [np.asarray(p.position, dtype=float) for p in spots]
    is_stone = [p.kind == "stone" for p in spots]
    taken: list[np.ndarray] = []
    for fish in np.flatnonzero(territorial[species_index]):
        if partner[fish] >= 0 and partner[fish] < fish:
            continue  # the pair's first fish chose for both
        unit = [int(fish)] + ([int(partner[fish])] if partner[fish] >= 0 else [])
        centre = positions[unit].mean(axis=0)
        if free:
            pick = 0 if is_stone[0] else _choose(free, taken, centre)
            spot = free.pop(pick)
            is_stone.pop(pick)
            taken.append(spot)
        else:
            spot = np.array([centre[0], 0.0, centre[2]])
        home[unit] = spot
    return home


def _choose(free: list[np.ndarray], taken: list[np.ndarray], centre: np.ndarray) -> int:
    """The free place farthest from the homes taken so far (the first: nearest to
    ``centre``); ties go to the one nearer ``centre``."""
    near = [float(np.linalg.norm(p - centre)) for p in free]
    if not taken:
        return int(np.argmin(near))
    far = [min(float(np.linalg.norm(p - t)) for t in taken) for p in free]
    return max(range(len(free)), key=lambda i: (round(far[i], 9), -near[i]))


def intruders(
    perception: Perception,
    fish: np.ndarray,
    home: np.ndarray,
    partner: np.ndarray,
    radius: np.ndarray,
) -> tuple[np.ndarray, np.ndarray]:
    """For each of ``fish`` (world indices) the same-species fish nearest its home that
    is neither itself nor its partner, if inside ``radius`` of the home.

    Returns (that fish's distance from the home, its index); inf / -1 where the
    territory is free or the fish has no home. The nearest fish to every home comes
    from the step's perception (one compiled pass for all homes, cached).
    """
    best, nearest = perception.home_intruders(home, partner)
    d = best[fish]
    inside = d < radius
    return np.where(inside, d, np.inf), np.where(inside, nearest[fish], -1)
