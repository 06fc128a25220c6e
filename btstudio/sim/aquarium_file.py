"""Reading and checking ``aquarium/1`` files (``resources/aquariums/*.yaml``).

Format (metres; the frame of :mod:`btstudio.sim.tank`: x width, y up, z depth with the
front glass at z = depth)::

    btstudio: aquarium/1          # required format tag
    name: community               # required
    description: free text        # optional
    seed: 7                       # optional, default 0
    dt: 0.0333333                 # optional fixed step in s, default 1/30
    tank: {width: 1.2, height: 0.5, depth: 0.45}   # required, each > 0
    clock: {day_length: 1440, start_hour: 9}       # optional: s per 24 h day, hour at t=0
    decoration:                   # optional list of obstacles
      - id: big_rock              # required, unique among decoration and rest places
        kind: rock                # rock | root | plant | ornament
        spheres:                  # required, 1+ spheres, each inside the tank
          - {at: [0.3, 0.06, 0.2], radius: 0.07}
    rest_places:                  # optional
      - {id: cave, kind: crevice, at: [0.3, 0.02, 0.32], radius: 0.04}
        # kind: bottom | plants | crevice | shade | surface; radius optional (0.05)
    population:                   # optional list
      - {species: neon_tetra, count: 20}
      - {species: dwarf_gourami, count: 3, start: {hunger: 0.8}}   # start need levels

Keys starting with ``x-`` are ignored (tool data). Every problem is reported as
``file:line:col: message`` through :class:`btstudio.yamlio.Problem`.
"""

from __future__ import annotations

import os
from collections.abc import Collection
from pathlib import Path
from typing import Any

from btstudio.sim.aquarium import Aquarium, ClockSettings, PopulationEntry
from btstudio.sim.decoration import DECORATION_KINDS, REST_KINDS, Decoration, RestPlace, Sphere
from btstudio.sim.species_params import BUILTIN_SPECIES
from btstudio.sim.tank import Tank
from btstudio.yamlio import FieldChecker, KeyPath, LoadError, Located, Problem, limits, load_located

FORMAT_TAG = "aquarium/1"
_TOP_REQUIRED = ("btstudio", "name", "tank")
_TOP_OPTIONAL = ("description", "seed", "dt", "clock", "decoration", "rest_places", "population")


def parse_aquarium(
    located: Located, known_species: Collection[str] | None = None
) -> tuple[Aquarium | None, list[Problem]]:
    """Check and convert a located document; the aquarium is ``None`` if anything failed.

    ``known_species`` restricts population species names (``None`` accepts any name).
    """
    ck = FieldChecker(located)
    top = ck.mapping((), "an aquarium file", _TOP_REQUIRED, _TOP_OPTIONAL)
    if top is None:
        return None, ck.problems
    if "btstudio" in top and top["btstudio"] != FORMAT_TAG:
        ck.fail(("btstudio",), f"expected 'btstudio: {FORMAT_TAG}', got {top['btstudio']!r}")
    name = ck.text(("name",), "'name'") if "name" in top else None
    description = top.get("description", "")
    if not isinstance(description, str):
        ck.fail(("description",), "'description' must be a text")
        description = ""
    seed = ck.limited(("seed",), "'seed'", limits.SEED) if "seed" in top else 0
    dt = ck.limited(("dt",), "'dt'", limits.DT) if "dt" in top else 1.0 / 30
    tank = _tank(ck) if "tank" in top else None
    clock = _clock(ck) if "clock" in top else ClockSettings()
    ids: dict[str, KeyPath] = {}
    decorations = _decorations(ck, tank, ids) if "decoration" in top else []
    rest_places = _rest_places(ck, tank, ids) if "rest_places" in top else []
    population = _population(ck, known_species) if "population" in top else []
    if ck.problems or tank is None or name is None or clock is None:
        return None, ck.problems
    aquarium = Aquarium(
        name=name,
        description=description,
        tank=tank,
        decorations=tuple(decorations),
        rest_places=tuple(rest_places),
        clock=clock,
        population=tuple(population),
        seed=int(seed or 0),
        dt=float(dt or 1.0 / 30),
        source=located.file,
    )
    return aquarium, []


def _tank(ck: FieldChecker) -> Tank | None:
    data = ck.mapping(("tank",), "'tank'", ("width", "height", "depth"))
    if data is None:
        return None
    dims = {}
    for key in ("width", "height", "depth"):
        if key in data:
            dims[key] = ck.limited(("tank", key), f"tank {key}", limits.TANK_SIZE)
    if len(dims) != 3 or any(v is None for v in dims.values()):
        return None
    return Tank(dims["width"] or 0.0, dims["height"] or 0.0, dims["depth"] or 0.0)


def _clock(ck: FieldChecker) -> ClockSettings | None:
    data = ck.mapping(("clock",), "'clock'", (), ("day_length", "start_hour"))
    if data is None:
        return None
    day = (
        ck.limited(("clock", "day_length"), "clock day_length", limits.DAY_LENGTH)
        if "day_length" in data
        else 1440.0
    )
    hour = (
        ck.number(("clock", "start_hour"), "clock start_hour", 0.0, 24.0)
        if "start_hour" in data
        else 9.0
    )
    if day is None or hour is None:
        return None
    return ClockSettings(day_length=day, start_hour=hour % 24.0)


def _unique_id(ck: FieldChecker, path: KeyPath, ids: dict[str, KeyPath]) -> str | None:
    ident = ck.text(path, "'id'")
    if ident is None:
        return None
    if ident in ids:
        line, col = ck.located.where(ids[ident])
        ck.fail(path, f"duplicate id '{ident}' (first used at line {line}, column {col})")
        return None
    ids[ident] = path
    return ident


def _inside(
    ck: FieldChecker, path: KeyPath, at: tuple[float, float, float], tank: Tank | None, what: str
) -> None:
    """Report a centre outside the tank (spheres may poke into glass or sand)."""
    if tank is None:
        return
    size = (tank.width, tank.height, tank.depth)
    for axis, (value, limit) in enumerate(zip(at, size, strict=True)):
        if value < 0.0 or value > limit:
            name = "xyz"[axis]
            ck.fail(path, f"{what} centre {name} = {value:g} is outside the tank (0 .. {limit:g})")
            return


def _decorations(ck: FieldChecker, tank: Tank | None, ids: dict[str, KeyPath]) -> list[Decoration]:
    items = ck.sequence(("decoration",), "'decoration'")
    out: list[Decoration] = []
    for i, _ in enumerate(items or []):
        base: KeyPath = ("decoration", i)
        data = ck.mapping(base, "a decoration", ("id", "kind", "spheres"))
        if data is None:
            continue
        ident = _unique_id(ck, (*base, "id"), ids) if "id" in data else None
        kind = (
            ck.text((*base, "kind"), "decoration 'kind'", DECORATION_KINDS)
            if "kind" in data
            else None
        )
        spheres = _spheres(ck, (*base, "spheres"), tank) if "spheres" in data else None
        if ident and kind and spheres:
            out.append(Decoration(ident, kind, tuple(spheres)))
    return out


def _spheres(ck: FieldChecker, path: KeyPath, tank: Tank | None) -> list[Sphere] | None:
    items = ck.sequence(path, "'spheres'")
    if items is None:
        return None
    if not items:
        ck.fail(path, "'spheres' needs at least one sphere")
        return None
    out: list[Sphere] = []
    ok = True
    for j, _ in enumerate(items):
        sp: KeyPath = (*path, j)
        data = ck.mapping(sp, "a sphere", ("at", "radius"))
        if data is None or "at" not in data or "radius" not in data:
            ok = False
            continue
        at = ck.point((*sp, "at"), "sphere 'at'")
        radius = ck.limited((*sp, "radius"), "sphere radius", limits.OBSTACLE_RADIUS)
        if at is None or radius is None:
            ok = False
            continue
        _inside(ck, (*sp, "at"), at, tank, "sphere")
        out.append(Sphere(at, radius))
    return out if ok else None


def _rest_places(ck: FieldChecker, tank: Tank | None, ids: dict[str, KeyPath]) -> list[RestPlace]:
    items = ck.sequence(("rest_places",), "'rest_places'")
    out: list[RestPlace] = []
    for i, _ in enumerate(items or []):
        base: KeyPath = ("rest_places", i)
        data = ck.mapping(base, "a rest place", ("id", "kind", "at"), ("radius",))
        if data is None:
            continue
        ident = _unique_id(ck, (*base, "id"), ids) if "id" in data else None
        kind = ck.text((*base, "kind"), "rest place 'kind'", REST_KINDS) if "kind" in data else None
        at = ck.point((*base, "at"), "rest place 'at'") if "at" in data else None
        radius = (
            ck.limited((*base, "radius"), "rest place radius", limits.OBSTACLE_RADIUS)
            if "radius" in data
            else 0.05
        )
        if at is not None:
            _inside(ck, (*base, "at"), at, tank, "rest place")
        if ident and kind and at is not None and radius is not None:
            out.append(RestPlace(ident, kind, at, radius))
    return out


def _population(ck: FieldChecker, known: Collection[str] | None) -> list[PopulationEntry]:
    items = ck.sequence(("population",), "'population'")
    out: list[PopulationEntry] = []
    for i, _ in enumerate(items or []):
        base: KeyPath = ("population", i)
        data = ck.mapping(base, "a population entry", ("species", "count"), ("start",))
        if data is None:
            continue
        choices = sorted(known) if known is not None else None
        species = ck.text((*base, "species"), "'species'") if "species" in data else None
        if species is not None and choices is not None and species not in choices:
            ck.fail(
                (*base, "species"), f"unknown species '{species}' (known: {', '.join(choices)})"
            )
            species = None
        count = ck.limited((*base, "count"), "'count'", limits.FISH) if "count" in data else None
        start = _start_levels(ck, (*base, "start")) if "start" in data else ()
        if species is not None and count is not None and start is not None:
            out.append(PopulationEntry(species, int(count), start))
    total = sum(entry.count for entry in out)
    if total > limits.FISH_MAX:
        ck.fail(
            ("population",),
            f"the population has {total} fish; at most {limits.FISH_MAX} (fish per aquarium)",
        )
    return out


START_NEEDS = ("hunger", "stress", "fatigue")


def _start_levels(ck: FieldChecker, path: KeyPath) -> tuple[tuple[str, float], ...] | None:
    """``start: {hunger: 0.8}``: need levels in 0..1 the entry's fish start with."""
    levels = ck.mapping(path, "'start'", optional=START_NEEDS)
    if levels is None:
        return None
    out: list[tuple[str, float]] = []
    for name in START_NEEDS:
        if name in levels:
            value = ck.number((*path, name), f"'{name}'", 0.0, 1.0)
            if value is None:
                return None
            out.append((name, value))
    return tuple(out)


def discover_species_names(path: str | os.PathLike[str], levels: int = 3) -> set[str]:
    """Names of the species files (``species/*.yaml``) in the nearest project folder.

    Looks for a ``species`` folder beside the aquarium file and up to ``levels`` parents
    (an aquarium in ``resources/aquariums/`` finds the project's ``species/``) and reads
    each file's ``name`` (files that do not load are skipped: ``validate`` reports them).
    """
    folder = Path(path).resolve().parent
    for _ in range(levels + 1):
        candidate = folder / "species"
        if candidate.is_dir():
            names: set[str] = set()
            for file in sorted(candidate.glob("*.yaml")):
                try:
                    data = load_located(file).data
                except LoadError:
                    continue
                if isinstance(data, dict) and isinstance(data.get("name"), str):
                    names.add(data["name"])
            return names
        folder = folder.parent
    return set()


def load_aquarium(
    path: str | os.PathLike[str],
    known_species: Collection[str] | None = None,
    located: Located | None = None,
) -> Aquarium:
    """Load and check an aquarium file; raise :class:`LoadError` with every problem.

    ``known_species`` defaults to the built-in species table
    (:data:`btstudio.sim.species_params.BUILTIN_SPECIES`) plus the species files found by
    :func:`discover_species_names`; pass the names the fish layer knows to be exact.
    ``located`` is the file already parsed (``validate`` reads each file once).
    """
    located = located if located is not None else load_located(path)
    known = (
        set(BUILTIN_SPECIES) | discover_species_names(path)
        if known_species is None
        else known_species
    )
    aquarium, problems = parse_aquarium(located, known)
    if problems or aquarium is None:
        raise LoadError(problems or [located.problem((), "invalid aquarium file")])
    return aquarium


def check_aquarium_file(
    path: str | os.PathLike[str],
    registry: Any = None,
    known_species: Collection[str] | None = None,
    located: Located | None = None,
) -> list[Problem]:
    """Every problem of the aquarium file at ``path`` (empty when it is valid).

    ``registry`` is accepted for the uniform ``validate`` dispatch signature and unused:
    aquarium files name no node types.
    """
    del registry
    try:
        load_aquarium(path, known_species, located)
    except LoadError as exc:
        return list(exc.problems)
    return []
