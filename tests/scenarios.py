"""Seeded headless scenarios for the fish and engine tests: small aquariums built in code."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from btstudio.doc.tree_file import load_tree
from btstudio.engine.node_types import make_registry
from btstudio.engine.session import Session
from btstudio.fish.species import Species, load_species_dir
from btstudio.sim.aquarium import Aquarium, ClockSettings, PopulationEntry
from btstudio.sim.decoration import Decoration, RestPlace, Sphere
from btstudio.sim.tank import Tank

ROOT = Path(__file__).resolve().parents[1]
SPECIES = load_species_dir(ROOT / "species")
REGISTRY = make_registry()
TREE = load_tree(ROOT / "trees" / "community_fish.yaml", REGISTRY)

PLANTS = Decoration(
    "plants", "plant", (Sphere((0.1, 0.08, 0.08), 0.04), Sphere((0.1, 0.16, 0.08), 0.035))
)
DEFAULT_PLACES = (
    RestPlace("crevice", "crevice", (1.0, 0.02, 0.1), 0.04),
    RestPlace("thicket", "plants", (0.18, 0.2, 0.12), 0.05),
    RestPlace("shade", "shade", (0.6, 0.05, 0.1), 0.05),
    RestPlace("sand", "bottom", (0.6, 0.01, 0.35), 0.06),
)


def build_session(
    population: Sequence[tuple[str, int]],
    *,
    hour: float = 12.0,
    seed: int = 0,
    dt: float = 0.05,
    decorations: Sequence[Decoration] = (PLANTS,),
    rest_places: Sequence[RestPlace] = DEFAULT_PLACES,
    tank: Tank | None = None,
    species: dict[str, Species] | None = None,
    trees: dict[str, Any] | None = None,
    registry: Any = None,
    **kwargs: Any,
) -> Session:
    """A session on a code-built aquarium (no files besides species and the tree)."""
    aquarium = Aquarium(
        name="test",
        tank=tank or Tank(),
        decorations=tuple(decorations),
        rest_places=tuple(rest_places),
        clock=ClockSettings(day_length=1440.0, start_hour=hour),
        population=tuple(PopulationEntry(s, c) for s, c in population),
        seed=seed,
        dt=dt,
    )
    kwargs.setdefault("animate", False)
    trees = trees or {TREE.name: TREE}
    if TREE.name in trees:  # the thesis tree in one file runs every species (own: trees/)
        kwargs.setdefault("tree_for", {name: TREE.name for name in species or SPECIES})
    return Session(
        aquarium,
        species or SPECIES,
        trees,
        registry=registry or REGISTRY,
        **kwargs,
    )


def place(
    session: Session, fish: Sequence[int] | np.ndarray, points: Any, velocity: Any = None
) -> None:
    """Put fish at points (and optionally give them velocities)."""
    f = session.world.fish
    idx = np.asarray(fish)
    f.position[idx] = np.asarray(points, dtype=float)
    if velocity is not None:
        v = np.broadcast_to(np.asarray(velocity, dtype=float), (len(idx), 3))
        f.velocity[idx] = v
        speed = np.linalg.norm(v, axis=1, keepdims=True)
        f.forward[idx] = np.where(speed > 0, v / np.maximum(speed, 1e-12), f.forward[idx])


def of_species(session: Session, name: str) -> np.ndarray:
    s = [sp.name for sp in session.species].index(name)
    return np.flatnonzero(session.world.fish.species == s)
