"""Where btstudio's shipped data lives: the ``trees/``, ``species/`` and ``resources/``
folders.

They sit at the top of the repository, where users look for them, and are shipped inside
the wheel as ``btstudio/data/{trees,species,resources}`` (in a checkout those are
symlinks to the top-level folders, which setuptools follows when it builds the wheel).
This module is the one place that finds them, through :mod:`importlib.resources`, so a
checkout, an editable install and an installed wheel agree. It imports only the standard
library, so every layer may use it.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path


def _data_dir() -> Path:
    root = files("btstudio").joinpath("data")
    if not isinstance(root, Path):  # e.g. imported from a zip file
        raise RuntimeError(f"btstudio's data folder is not on the file system: {root}")
    # resolve(): in a checkout the data folders are symlinks; report the real paths
    return root.resolve()


DATA_DIR = _data_dir()
TREES_DIR = (DATA_DIR / "trees").resolve()
SPECIES_DIR = (DATA_DIR / "species").resolve()
RESOURCES_DIR = (DATA_DIR / "resources").resolve()
AQUARIUMS_DIR = RESOURCES_DIR / "aquariums"
DEFAULT_AQUARIUM = AQUARIUMS_DIR / "community.yaml"
DEFAULT_TREE = TREES_DIR / "community_fish.yaml"
