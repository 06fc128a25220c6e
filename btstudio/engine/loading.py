"""Finding and loading a session's inputs: aquarium, species files, tree files.

Defaults are the project's own data: ``resources/aquariums/community.yaml``, the
``species/`` and ``trees/`` folders (found by :mod:`btstudio.project_files`). Every loader raises
:class:`~btstudio.yamlio.LoadError` with located problems.
"""

from __future__ import annotations

from pathlib import Path

from btstudio.doc.tree_data import TreeData
from btstudio.doc.tree_file import load_tree
from btstudio.engine.node_types import make_registry
from btstudio.fish.species import Species, load_species_dir
from btstudio.project_files import DEFAULT_AQUARIUM, SPECIES_DIR, TREES_DIR
from btstudio.registry import Registry
from btstudio.sim.aquarium import Aquarium
from btstudio.sim.aquarium_file import load_aquarium


def load_trees(folder: str | Path, registry: Registry) -> dict[str, TreeData]:
    """Every tree file in ``folder`` by tree name."""
    trees: dict[str, TreeData] = {}
    for path in sorted(Path(folder).glob("*.yaml")):
        data = load_tree(path, registry)
        trees[data.name] = data
    return trees


def load_world_inputs(
    aquarium_path: str | Path | None = None, species_dir: str | Path | None = None
) -> tuple[Aquarium, dict[str, Species]]:
    """(aquarium, species by name): what a session needs besides its trees."""
    species = load_species_dir(species_dir or SPECIES_DIR)
    aquarium = load_aquarium(aquarium_path or DEFAULT_AQUARIUM, known_species=species.keys())
    return aquarium, species


def load_session_inputs(
    aquarium_path: str | Path | None = None,
    species_dir: str | Path | None = None,
    trees_dir: str | Path | None = None,
    tree_path: str | Path | None = None,
    registry: Registry | None = None,
) -> tuple[Aquarium, dict[str, Species], dict[str, TreeData], dict[str, str]]:
    """(aquarium, species by name, trees by name, species -> tree overrides).

    With ``tree_path`` every species runs that tree (the sim's ``--tree``).
    """
    registry = registry or make_registry()
    aquarium, species = load_world_inputs(aquarium_path, species_dir)
    tree_for: dict[str, str] = {}
    if tree_path is not None:
        data = load_tree(tree_path, registry)
        trees = {data.name: data}
        tree_for = {name: data.name for name in species}
    else:
        trees = load_trees(trees_dir or TREES_DIR, registry)
    return aquarium, species, trees, tree_for
