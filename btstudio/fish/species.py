"""Species files (``species/*.yaml``, ``btstudio: species/1``) and the :class:`Species` data.

A species file describes one kind of fish as plain data::

    btstudio: species/1
    name: neon_tetra                 # required, [a-z_][a-z0-9_]*; aquariums name species by it
    display_name: Neon tetra         # optional
    description: free text           # optional
    tree: schooling_fish             # optional: the tree (by tree name) its fish run
    physics:   {body_length: 0.035, mass: 0.0006, max_speed: 0.22, max_force: 0.004}
    depth_band: [45, 90]             # comfort height, percent of tank height (0 bottom)
    schedule:  {active: [8, 20]}     # active hours of the 24 h day; [20, 6] wraps midnight
    rest:      {kind: plants}        # bottom | plants | crevice | shade
    needs:     {hunger_rate: 0.004, ...}
    feeding:   {interest_radius: 0.6, ...}
    panic:     {threshold: 0.3, ...}
    schooling: {schools: true, lost_radius: 0.25, ...}
    rivalry:   {territorial: false, ...}
    spine:     {...}                 # the animation layer's format (btstudio.anim)
    fins:      {...}
    appearance: {...}                # body shape and colours (parsed by btstudio.render)

Every section key is declared below as a :class:`~btstudio.registry.ParamSpec` (type,
default, range, doc), so the loader, the docs and any editor read the same truth.
Units: metres, seconds, kilograms, newtons; rates are per second of simulation time.
``spine``/``fins`` are parsed by the animation layer's own parsers
(:class:`~btstudio.anim.spine_params.SpineParams`, :class:`~btstudio.anim.fins.FinParams`);
``appearance`` stays plain data here because ``render`` sits above ``fish``: the engine's
:mod:`btstudio.engine.species_check` has the renderer check it.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path as FsPath
from typing import Any

from btstudio.anim.fins import FinParams
from btstudio.anim.spine_params import SpineParams
from btstudio.fish.fields import read_pair, read_section, value_at
from btstudio.registry import REQUIRED, ParamSpec, ParamType
from btstudio.sim.decoration import REST_KINDS
from btstudio.sim.species_params import SpeciesPhysics
from btstudio.yamlio import LoadError, Located, Problem, load_located

FORMAT_TAG = "species/1"
_NAME = re.compile(r"^[a-z_][a-z0-9_]*$")

F = ParamType.FLOAT

PHYSICS: tuple[ParamSpec, ...] = (
    ParamSpec("body_length", F, "nose-to-tail length in metres", REQUIRED, 0.005, 0.5),
    ParamSpec("mass", F, "mass in kilograms", REQUIRED, 1e-6, 5.0),
    ParamSpec("max_speed", F, "terminal cruising speed in m/s (drag sets it)", REQUIRED, 0.01, 3.0),
    ParamSpec("max_force", F, "largest steering force in newtons", REQUIRED, 1e-7, 100.0),
    ParamSpec("radius", F, "collision radius in m (default: 0.3 x body length)", None, 0.001, 0.25),
)
NEEDS: tuple[ParamSpec, ...] = (
    ParamSpec("hunger_rate", F, "hunger gained per second (0..1 scale)", 0.004, 0.0, 1.0),
    ParamSpec("pellet_satiation", F, "hunger removed by one eaten pellet", 0.25, 0.0, 1.0),
    ParamSpec("stress_gain", F, "stress gained per second per unit of threat", 2.0, 0.0, 100.0),
    ParamSpec("stress_decay", F, "stress fraction lost per second", 0.08, 0.0, 10.0),
    ParamSpec("fatigue_rate", F, "fatigue gained per second while active", 0.002, 0.0, 1.0),
    ParamSpec("sleepiness_rate", F, "fatigue per second awake off-hours", 0.05, 0.0, 1.0),
    ParamSpec("recovery_rate", F, "fatigue lost per second while resting", 0.01, 0.0, 1.0),
    ParamSpec("tired_threshold", F, "fatigue above which the fish is tired", 0.7, 0.0, 1.0),
    ParamSpec("rested_threshold", F, "fatigue below which a resting fish is rested", 0.2, 0.0, 1.0),
)
FEEDING: tuple[ParamSpec, ...] = (
    ParamSpec("interest_radius", F, "how far (m) a starving fish goes for food", 0.8, 0.0, 10.0),
    ParamSpec("min_hunger", F, "hunger below which food is ignored (sated)", 0.2, 0.0, 1.0),
    ParamSpec("radius_exponent", F, "interest radius = radius x hunger^exponent", 1.5, 0.0, 10.0),
    ParamSpec("bite_distance", F, "reach of the mouth in body lengths", 0.6, 0.0, 10.0),
    ParamSpec("school_leave_hunger", F, "hunger to leave the school for food", 0.6, 0.0, 1.0),
    ParamSpec("flakes", F, "appeal of floating flakes (0 never .. 1 most)", 1.0, 0.0, 1.0),
    ParamSpec("pellets", F, "appeal of sinking pellets (0 never .. 1 most)", 1.0, 0.0, 1.0),
    ParamSpec("food_low", F, "lowest food it takes, % of tank height (0 ground)", 0.0, 0.0, 100.0),
    ParamSpec("food_high", F, "highest food it takes, % of tank height", 100.0, 0.0, 100.0),
    ParamSpec("boldness", F, "at food: a bolder species pushes in (0..1)", 0.5, 0.0, 1.0),
)
PANIC: tuple[ParamSpec, ...] = (
    ParamSpec("threshold", F, "perceived threat above which the fish panics", 0.25, 0.0, 1.0),
    ParamSpec("stress_sensitivity", F, "how much stress amplifies threat", 1.0, 0.0, 10.0),
    ParamSpec("reach", F, "reach (m) of a tap of strength 1", 0.5, 0.0, 10.0),
)
SCHOOLING: tuple[ParamSpec, ...] = (
    ParamSpec("schools", ParamType.BOOL, "whether the species swims in schools", False),
    ParamSpec("lost_radius", F, "no school mate within this distance (m) = lost", 0.25, 0.0, 10.0),
    ParamSpec("min_neighbours", ParamType.INT, "school mates needed in reach", 1, 1, 100),
    ParamSpec("rest_aligned", ParamType.BOOL, "rest with a common heading", True),
)
RIVALRY: tuple[ParamSpec, ...] = (
    ParamSpec("territorial", ParamType.BOOL, "whether it fights rivals of its own species", False),
    ParamSpec("rival_radius", F, "rival closer than this (m) is too close", 0.15, 0.0, 10.0),
    ParamSpec("strength", F, "fighting strength (bigger beats smaller)", 1.0, 0.0, 100.0),
    ParamSpec("strength_spread", F, "per-fish random spread of strength (fraction)", 0.3, 0.0, 1.0),
    ParamSpec("aggression", F, "chance that a fight is a chase rather than a feint", 0.4, 0.0, 1.0),
    ParamSpec("max_fatigue", F, "fatigue above which the fish avoids fights", 0.6, 0.0, 1.0),
    ParamSpec(
        "territory_radius", F, "radius (m) of the territory defended around its home", 0.15, 0.0
    ),
    ParamSpec("pairs", ParamType.BOOL, "lives in pairs sharing one territory (courts)", False),
)
REST: tuple[ParamSpec, ...] = (
    ParamSpec(
        "kind", ParamType.ENUM, "the kind of rest place it seeks", REQUIRED, choices=REST_KINDS
    ),
)
SCHEDULE_KEYS = ("active",)
TOP_KEYS = (
    "btstudio",
    "name",
    "display_name",
    "description",
    "tree",
    "physics",
    "depth_band",
    "schedule",
    "rest",
    "needs",
    "feeding",
    "panic",
    "schooling",
    "rivalry",
    "spine",
    "fins",
    "appearance",
)
SECTIONS: dict[str, tuple[ParamSpec, ...]] = {
    "physics": PHYSICS,
    "needs": NEEDS,
    "feeding": FEEDING,
    "panic": PANIC,
    "schooling": SCHOOLING,
    "rivalry": RIVALRY,
    "rest": REST,
}


@dataclass(frozen=True)
class Species:
    """One species as loaded from its file; sections are plain dicts of checked values."""

    name: str
    display_name: str
    description: str
    tree: str | None
    physics: dict[str, Any]
    depth_band: tuple[float, float]  # fractions of tank height, 0 = bottom
    active_hours: tuple[float, float]  # [from, to) hours of the day, wraps past 24
    rest_kind: str
    needs: dict[str, Any]
    feeding: dict[str, Any]
    panic: dict[str, Any]
    schooling: dict[str, Any]
    rivalry: dict[str, Any]
    spine: SpineParams = field(default_factory=SpineParams)
    fins: FinParams = field(default_factory=FinParams)
    appearance: dict[str, Any] = field(default_factory=dict)
    source: str = "<built-in>"

    @property
    def radius(self) -> float:
        r = self.physics.get("radius")
        return float(r) if r is not None else 0.3 * float(self.physics["body_length"])

    def is_active_hour(self, hour: float) -> bool:
        """Whether ``hour`` (0..24) lies in the active hours (wrapping past midnight)."""
        start, end = self.active_hours
        hour = hour % 24.0
        if start <= end:
            return start <= hour < end
        return hour >= start or hour < end


def _check_header(located: Located) -> list[Problem]:
    data = located.data
    if not isinstance(data, dict):
        return [located.problem((), "a species file must be a mapping")]
    problems: list[Problem] = []
    tag = data.get("btstudio")
    if tag is None:
        problems.append(located.problem((), "missing 'btstudio: species/1'"))
    elif tag != FORMAT_TAG:
        problems.append(
            located.problem(("btstudio",), f"expected format '{FORMAT_TAG}', got {tag!r}")
        )
    for key in data:
        if key not in TOP_KEYS and not (isinstance(key, str) and key.startswith("x-")):
            problems.append(
                located.problem(
                    (key,), f"unknown key '{key}' (expected: {', '.join(TOP_KEYS)})", key=True
                )
            )
    return problems


def _text(located: Located, key: str, required: bool) -> tuple[str | None, list[Problem]]:
    value = value_at(located, (key,))
    if value is None:
        if required:
            return None, [located.problem((), f"missing required key '{key}'")]
        return None, []
    if not isinstance(value, str):
        return None, [located.problem((key,), f"'{key}' must be a text")]
    return value, []


def parse_species(located: Located) -> tuple[Species | None, list[Problem]]:
    """Check a loaded species document; returns (species or None, located problems)."""
    problems = _check_header(located)
    if not isinstance(located.data, dict):
        return None, problems
    name, p = _text(located, "name", True)
    problems += p
    if name is not None and not _NAME.match(name):
        problems.append(
            located.problem(("name",), f"species name '{name}' must match [a-z_][a-z0-9_]*")
        )
    display, p = _text(located, "display_name", False)
    problems += p
    description, p = _text(located, "description", False)
    problems += p
    tree, p = _text(located, "tree", False)
    problems += p
    sections: dict[str, dict[str, Any]] = {}
    for key, specs in SECTIONS.items():
        values, p = read_section(located, (key,), specs, key, required=key in ("physics", "rest"))
        sections[key] = values
        problems += p
    band, p = read_pair(located, ("depth_band",), "depth_band", 0.0, 100.0)
    problems += p
    hours: tuple[float, float] | None = None
    sched = value_at(located, ("schedule",))
    if not isinstance(sched, dict):
        problems.append(
            located.problem(("schedule",), "'schedule' must be a mapping with 'active'")
        )
    else:
        for key in sched:
            if key not in SCHEDULE_KEYS:
                problems.append(
                    located.problem(
                        ("schedule", key),
                        f"unknown key '{key}' in schedule (expected: active)",
                        key=True,
                    )
                )
        hours, p = read_pair(located, ("schedule", "active"), "schedule.active", 0.0, 24.0, False)
        problems += p
    needs = sections["needs"]
    if needs["rested_threshold"] > needs["tired_threshold"]:
        problems.append(
            located.problem(
                ("needs",), "needs: 'rested_threshold' must not exceed 'tired_threshold'"
            )
        )
    spine, p = SpineParams.from_mapping(located, ("spine",))
    problems += p
    fins, p = FinParams.from_mapping(located, ("fins",))
    problems += p
    appearance = value_at(located, ("appearance",))
    if appearance is not None and not isinstance(appearance, dict):
        problems.append(located.problem(("appearance",), "'appearance' must be a mapping"))
        appearance = None
    if problems or name is None or band is None or hours is None:
        return None, problems
    species = Species(
        name=name,
        display_name=display or name.replace("_", " ").capitalize(),
        description=description or "",
        tree=tree,
        physics=sections["physics"],
        depth_band=(band[0] / 100.0, band[1] / 100.0),
        active_hours=hours,
        rest_kind=sections["rest"]["kind"],
        needs=needs,
        feeding=sections["feeding"],
        panic=sections["panic"],
        schooling=sections["schooling"],
        rivalry=sections["rivalry"],
        spine=spine,
        fins=fins,
        appearance=appearance or {},
        source=located.file,
    )
    return species, []


def load_species(path: str | FsPath) -> Species:
    """Load and check one species file; raise :class:`LoadError` with located problems."""
    located = load_located(path)
    species, problems = parse_species(located)
    if problems or species is None:
        raise LoadError(problems or [located.problem((), "invalid species file")])
    return species


def load_species_dir(folder: str | FsPath) -> dict[str, Species]:
    """Every ``*.yaml`` species file in ``folder`` by species name (sorted by file name).

    Raises :class:`LoadError` with all problems of all files, including duplicate names.
    """
    out: dict[str, Species] = {}
    problems: list[Problem] = []
    for path in sorted(FsPath(folder).glob("*.yaml")):
        try:
            species = load_species(path)
        except LoadError as exc:
            problems.extend(exc.problems)
            continue
        if species.name in out:
            problems.append(
                Problem(
                    str(path),
                    1,
                    1,
                    f"species '{species.name}' is also defined in {out[species.name].source}",
                )
            )
            continue
        out[species.name] = species
    if problems:
        raise LoadError(problems)
    return out


def species_physics(species: Species) -> SpeciesPhysics:
    """The simulation's physical parameters of ``species`` (filled from its file).

    The default steering profile (used before a tree switches one) follows the species'
    way of life: ``school`` for schooling fish, ``territorial``, ``bottom`` for bottom
    dwellers (band top at most 30 %), else ``roam``.
    """
    p = species.physics
    if species.schooling["schools"]:
        profile = "school"
    elif species.rivalry["territorial"]:
        profile = "territorial"
    elif species.depth_band[1] <= 0.3:
        profile = "bottom"
    else:
        profile = "roam"
    return SpeciesPhysics(
        name=species.name,
        body_length=float(p["body_length"]),
        radius=species.radius,
        mass=float(p["mass"]),
        max_speed=float(p["max_speed"]),
        max_force=float(p["max_force"]),
        band_low=species.depth_band[0],
        band_high=species.depth_band[1],
        default_profile=profile,
        rest_kind=species.rest_kind,
        nocturnal=not species.is_active_hour(12.0),
        schooling=bool(species.schooling["schools"]),
    )
