"""``btstudio sim``: run an aquarium headless and print a JSON metrics report.

Options: ``--aquarium FILE`` (default: the shipped community aquarium), ``--seconds S``
(simulated time, default 60), ``--seed K`` (default: the aquarium's seed), ``--fish N``
(scales the population to N fish, keeping the species mix), ``--json OUT`` (also write
the report there), ``--species DIR`` (species files for the fish's physics; default the
project's ``species/`` folder when present, else the built-in table), ``--radar``
(``kdtree`` or ``grid``). The report fields are documented in
:mod:`btstudio.steering.headless`; the same inputs give the same report except
``wall_s``, ``ticks_per_s`` and ``us_per_fish_tick``.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from btstudio.cli.errors import CliError
from btstudio.sim.aquarium_file import load_aquarium
from btstudio.sim.radar import METHODS
from btstudio.sim.species_params import BUILTIN_SPECIES, SpeciesPhysics
from btstudio.sim.world import World
from btstudio.steering.defaults import default_profiles
from btstudio.steering.headless import run_headless
from btstudio.yamlio import LoadError, atomic_write_text

ROOT = Path(__file__).resolve().parents[2]
DEFAULT_AQUARIUM = ROOT / "resources" / "aquariums" / "community.yaml"
DEFAULT_SPECIES = ROOT / "species"


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--aquarium", metavar="FILE", default=str(DEFAULT_AQUARIUM),
                        help="aquarium file (default: the community aquarium)")
    parser.add_argument("--seconds", type=float, default=60.0, help="simulated seconds")
    parser.add_argument("--seed", type=int, default=None, help="random seed (default: file's)")
    parser.add_argument("--fish", type=int, default=None, metavar="N",
                        help="scale the population to N fish")
    parser.add_argument("--json", metavar="OUT", default=None, help="also write the report")
    parser.add_argument("--species", metavar="DIR", default=None,
                        help="folder of species files (default: ./species if present)")
    parser.add_argument("--radar", choices=METHODS, default="kdtree", help="radar index")


def _species_table(folder: str | None) -> dict[str, SpeciesPhysics]:
    path = Path(folder) if folder else DEFAULT_SPECIES
    if not path.is_dir():
        if folder:
            raise CliError(f"btstudio sim: species folder '{folder}' does not exist", 1)
        return dict(BUILTIN_SPECIES)
    try:
        from btstudio.fish.species import load_species_dir, species_physics
    except ImportError:  # the fish layer is not part of this build
        return dict(BUILTIN_SPECIES)
    try:
        loaded = load_species_dir(path)
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    table = dict(BUILTIN_SPECIES)
    table.update({name: species_physics(s) for name, s in loaded.items()})
    return table


def run(args: argparse.Namespace) -> int:
    if not args.seconds >= 0:
        raise CliError("btstudio: usage error: --seconds must be >= 0", 2)
    if args.fish is not None and args.fish < 0:
        raise CliError("btstudio: usage error: --fish must be >= 0", 2)
    if args.seed is not None and args.seed < 0:
        raise CliError("btstudio: usage error: --seed must be >= 0", 2)
    table = _species_table(args.species)
    try:
        aquarium = load_aquarium(args.aquarium, known_species=table.keys())
    except LoadError as exc:
        raise CliError(exc.lines(), 1) from None
    seed = aquarium.seed if args.seed is None else args.seed
    world = World.from_aquarium(aquarium, seed=seed, fish_count=args.fish, species_table=table)
    report = run_headless(world, args.seconds, default_profiles(), seed, radar_method=args.radar)
    report["aquarium"] = aquarium.name
    text = json.dumps(report, indent=2) + "\n"
    if args.json:
        try:
            atomic_write_text(args.json, text)
        except OSError as exc:
            raise CliError(f"btstudio sim: cannot write '{args.json}': {exc.strerror}", 1) from None
    print(text, end="")
    return 0
