"""Scenario files (``btstudio: scenario/1``): an aquarium, a duration, seeds, events and
expectations a designer wants to hold on every seed.

::

    btstudio: scenario/1
    name: feeding
    description: hungry tetras find food dropped at the surface
    aquarium: ../aquariums/community.yaml   # relative to this file (default: the shipped one)
    fish: {neon_tetra: 12, kuhli_loach: 0}  # optional: fish counts per species
    trees: {neon_tetra: ../../trees/community_fish.yaml}   # optional: tree per species
    start_hour: 9                           # optional: hour of day at t = 0
    needs: {neon_tetra: {hunger: 0.8}}      # optional: start need levels per species
    seconds: 60                             # duration (simulated seconds)
    seeds: 20                               # a count (seeds 0..19) or a list [3, 8, 11]
    events:                                 # the --events format
      - {time: 5, type: drop_food, point: [0.6, 0.45, 0.2]}
    expect:
      - {species: neon_tetra, metric: food_eaten, at_least: 5, by: 30}
      - {all: true, metric: outside_tank, equals: 0}

Each expectation names ``species: NAME`` or ``all: true``, a ``metric`` from
:data:`btstudio.scenario.metrics.METRICS` (``branch:`` for the branch metrics), exactly
one of ``at_least`` / ``at_most`` / ``equals``, and optionally a window: ``from`` /
``to`` (seconds), ``by`` (the same as ``to``), or ``after_event: tap|drop_food`` with
``within`` seconds (every such event opens a window; the worst window counts). Every
problem is reported located (``file:line:col: message``).
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from btstudio.engine.user_events import EVENT_TYPES, UserEvent, parse_events
from btstudio.fish.species import Species, load_species_dir
from btstudio.project_files import DEFAULT_AQUARIUM, SPECIES_DIR
from btstudio.scenario.metrics import METRICS
from btstudio.sim.aquarium import Aquarium, ClockSettings, PopulationEntry
from btstudio.sim.aquarium_file import START_NEEDS as NEED_NAMES
from btstudio.sim.aquarium_file import load_aquarium
from btstudio.yamlio import FieldChecker as Checker
from btstudio.yamlio import LoadError, Located, Problem, limits, load_located

FORMAT_TAG = "scenario/1"
MAX_SEEDS = 10_000
MAX_SECONDS = 86_400.0
MAX_FISH_PER_SPECIES = 5_000
COMPARATORS = ("at_least", "at_most", "equals")
_TOP_KEYS = (
    "btstudio",
    "name",
    "description",
    "aquarium",
    "fish",
    "trees",
    "start_hour",
    "needs",
    "seconds",
    "seeds",
    "events",
    "expect",
)
_EXPECT_KEYS = (
    "species",
    "all",
    "metric",
    "branch",
    *COMPARATORS,
    "from",
    "to",
    "by",
    "after_event",
    "within",
    "name",
)


@dataclass(frozen=True)
class Window:
    """The part of a run an expectation reads: ``(start, end]`` in seconds, or a window
    of ``within`` seconds after every event of type ``after_event``."""

    start: float = 0.0
    end: float | None = None
    after_event: str | None = None
    within: float | None = None

    def describe(self) -> str:
        if self.after_event is not None:
            return f"within {self.within:g} s after each {self.after_event}"
        if self.end is not None and self.start > 0:
            return f"from {self.start:g} s to {self.end:g} s"
        if self.end is not None:
            return f"by {self.end:g} s"
        return f"from {self.start:g} s" if self.start > 0 else "whole run"


@dataclass(frozen=True)
class Expectation:
    """One readable line of a scenario: ``metric`` of ``species`` (None: all fish)
    compared with ``threshold``."""

    metric: str
    species: str | None
    op: str
    threshold: float
    window: Window = Window()
    branch: str | None = None
    name: str = ""
    line: int = 0
    column: int = 0

    def describe(self) -> str:
        who = self.species or "all fish"
        what = f"{self.metric}[{self.branch}]" if self.branch else self.metric
        op = {"at_least": ">=", "at_most": "<=", "equals": "=="}[self.op]
        return f"{who} {what} {op} {self.threshold:g} ({self.window.describe()})"

    def holds(self, value: float | None) -> bool:
        """Whether ``value`` meets the expectation (``None``, no data, never does)."""
        if value is None:
            return False
        if self.op == "at_least":
            return value >= self.threshold - 1e-12
        if self.op == "at_most":
            return value <= self.threshold + 1e-12
        return abs(value - self.threshold) <= 1e-9

    def worse(self, a: float | None, b: float | None) -> float | None:
        """The value of the two that is further from holding (for worst-seed reports)."""
        if a is None or b is None:
            return None
        if self.op == "at_least":
            return min(a, b)
        if self.op == "at_most":
            return max(a, b)
        return a if abs(a - self.threshold) >= abs(b - self.threshold) else b


@dataclass(frozen=True)
class Scenario:
    """A loaded scenario: the resolved inputs of a run and its expectations."""

    name: str
    source: str
    aquarium: Aquarium
    aquarium_path: str
    species_dir: str
    tree_files: Mapping[str, str]
    seconds: float
    seeds: tuple[int, ...]
    events: tuple[UserEvent, ...]
    expectations: tuple[Expectation, ...]
    description: str = ""


def load_scenario(
    path: str | os.PathLike[str],
    species_dir: str | os.PathLike[str] | None = None,
    located: Located | None = None,
) -> Scenario:
    """Load and check a scenario file; raise :class:`LoadError` with every problem
    (``located``: the file already parsed, as ``validate`` reads each file once)."""
    located = located if located is not None else load_located(path)
    scenario, problems = parse_scenario(located, Path(path), species_dir)
    if problems or scenario is None:
        ordered = sorted(problems, key=lambda p: (p.line, p.column))
        raise LoadError(ordered or [located.problem((), "invalid scenario file")])
    return scenario


def check_scenario_file(
    path: str | os.PathLike[str], registry: Any = None, located: Located | None = None
) -> list[Problem]:
    """Every problem of the scenario at ``path`` (empty when valid); for ``validate``."""
    del registry  # scenario files name no node types
    try:
        load_scenario(path, located=located)
    except LoadError as exc:
        return exc.problems
    return []


def parse_scenario(
    located: Located, path: Path, species_dir: str | os.PathLike[str] | None = None
) -> tuple[Scenario | None, list[Problem]]:
    """The scenario of a loaded document and its problems (one pass, all of them)."""
    ck = Checker(located)
    top = ck.mapping(
        (), "a scenario file", required=("btstudio", "name", "expect"), optional=_TOP_KEYS
    )
    if top is None:
        return None, ck.problems
    if "btstudio" in top and top["btstudio"] != FORMAT_TAG:
        ck.fail(("btstudio",), f"expected format tag '{FORMAT_TAG}', got {top['btstudio']!r}")
    name = ck.text(("name",), "'name'") if "name" in top else None
    folder = path.parent
    aquarium_path = _relative_file(ck, top, "aquarium", folder) or str(DEFAULT_AQUARIUM)
    species_folder = str(species_dir or SPECIES_DIR)
    try:
        species = load_species_dir(species_folder)
        aquarium = load_aquarium(aquarium_path, known_species=species.keys())
    except LoadError as exc:
        where = ("aquarium",) if "aquarium" in top else ()
        ck.fail(where, f"the aquarium or species cannot be loaded: {exc.problems[0]}")
        return None, ck.problems
    aquarium = _with_population(ck, top, aquarium, species)
    aquarium = _with_start_hour(ck, top, aquarium)
    trees = _tree_files(ck, top, folder, species)
    needs = _start_needs(ck, top, species)
    aquarium = _with_start_needs(aquarium, needs)
    seconds = (
        ck.number(("seconds",), "'seconds'", 0.0, MAX_SECONDS, exclusive_min=True)
        if "seconds" in top
        else 60.0
    )
    seeds = _seeds(ck, top)
    events: list[UserEvent] = []
    if "events" in top:
        events, more = parse_events(located.sub(("events",)), aquarium.dt)
        ck.problems.extend(more)
    expectations = _expectations(ck, top, species, seconds or 60.0)
    if ck.problems or name is None or seconds is None or seeds is None:
        return None, ck.problems
    description = top.get("description")
    return (
        Scenario(
            name=name,
            source=located.file,
            aquarium=aquarium,
            aquarium_path=aquarium_path,
            species_dir=species_folder,
            tree_files=trees,
            seconds=seconds,
            seeds=seeds,
            events=tuple(events),
            expectations=tuple(expectations),
            description=description if isinstance(description, str) else "",
        ),
        [],
    )


def _relative_file(ck: Checker, top: dict[str, Any], key: str, folder: Path) -> str | None:
    if key not in top:
        return None
    text = ck.text((key,), f"'{key}'")
    if text is None:
        return None
    return _resolve(ck, (key,), text, folder)


def _resolve(ck: Checker, where: tuple[str | int, ...], text: str, folder: Path) -> str | None:
    target = Path(text)
    if target.is_absolute():
        ck.fail(where, f"'{text}' must be a path relative to the scenario file's folder")
        return None
    full = folder / target
    if not full.is_file():
        ck.fail(where, f"file '{text}' does not exist (looked at {full})")
        return None
    return str(full)


def _with_population(
    ck: Checker, top: dict[str, Any], aquarium: Aquarium, species: Mapping[str, Species]
) -> Aquarium:
    if "fish" not in top:
        return aquarium
    counts = ck.mapping(("fish",), "'fish'", optional=tuple(species))
    if counts is None:
        return aquarium
    wanted: dict[str, int] = {}
    for name in counts:
        if name not in species:
            continue
        value = ck.value(("fish", name))
        if (
            isinstance(value, bool)
            or not isinstance(value, int)
            or not 0 <= value <= (MAX_FISH_PER_SPECIES)
        ):
            ck.fail(
                ("fish", name),
                f"fish count of '{name}' must be a whole number "
                f"0 .. {MAX_FISH_PER_SPECIES}, got {value!r}",
            )
            continue
        wanted[name] = value
    population: list[PopulationEntry] = []
    for entry in aquarium.population:
        if entry.species in wanted:
            # the species' first entry takes the count, any further entries none
            entry = dataclasses.replace(entry, count=wanted.pop(entry.species))
        elif any(p.species == entry.species for p in population) and entry.species in counts:
            entry = dataclasses.replace(entry, count=0)
        population.append(entry)
    population.extend(PopulationEntry(name, count) for name, count in wanted.items())
    return dataclasses.replace(aquarium, population=tuple(population))


def _with_start_hour(ck: Checker, top: dict[str, Any], aquarium: Aquarium) -> Aquarium:
    if "start_hour" not in top:
        return aquarium
    hour = ck.number(("start_hour",), "'start_hour'", 0.0, 24.0)
    if hour is None:
        return aquarium
    clock = ClockSettings(day_length=aquarium.clock.day_length, start_hour=hour)
    return dataclasses.replace(aquarium, clock=clock)


def _tree_files(
    ck: Checker, top: dict[str, Any], folder: Path, species: Mapping[str, Species]
) -> dict[str, str]:
    if "trees" not in top:
        return {}
    mapping = ck.mapping(("trees",), "'trees'", optional=tuple(species))
    out: dict[str, str] = {}
    for name in mapping or {}:
        if name not in species:
            continue
        text = ck.text(("trees", name), f"tree of '{name}'")
        resolved = _resolve(ck, ("trees", name), text, folder) if text else None
        if resolved:
            out[name] = resolved
    return out


def _start_needs(
    ck: Checker, top: dict[str, Any], species: Mapping[str, Species]
) -> dict[str, dict[str, float]]:
    if "needs" not in top:
        return {}
    mapping = ck.mapping(("needs",), "'needs'", optional=tuple(species))
    out: dict[str, dict[str, float]] = {}
    for name in mapping or {}:
        if name not in species:
            continue
        levels = ck.mapping(("needs", name), f"needs of '{name}'", optional=NEED_NAMES)
        for need in levels or {}:
            if need in NEED_NAMES:
                value = ck.number(("needs", name, need), f"'{need}'", 0.0, 1.0)
                if value is not None:
                    out.setdefault(name, {})[need] = value
    return out


def _with_start_needs(aquarium: Aquarium, needs: Mapping[str, Mapping[str, float]]) -> Aquarium:
    """The population entries with the scenario's start need levels merged in."""
    if not needs:
        return aquarium
    population = []
    for entry in aquarium.population:
        levels = dict(entry.start)
        levels.update(needs.get(entry.species, {}))
        population.append(dataclasses.replace(entry, start=tuple(sorted(levels.items()))))
    return dataclasses.replace(aquarium, population=tuple(population))


def _seeds(ck: Checker, top: dict[str, Any]) -> tuple[int, ...] | None:
    if "seeds" not in top:
        return (0,)
    data = top["seeds"]
    if isinstance(data, list):
        seeds: list[int] = []
        for i, value in enumerate(data):
            if isinstance(value, bool) or not isinstance(value, int) or value < 0:
                ck.fail(("seeds", i), f"a seed must be a whole number >= 0, got {value!r}")
                return None
            seeds.append(value)
        if not seeds or len(seeds) > MAX_SEEDS:
            ck.fail(("seeds",), f"'seeds' must list 1 .. {MAX_SEEDS} seeds")
            return None
        return tuple(dict.fromkeys(seeds))
    if isinstance(data, bool) or not isinstance(data, int) or not 1 <= data <= MAX_SEEDS:
        ck.fail(
            ("seeds",), f"'seeds' must be a count 1 .. {MAX_SEEDS} or a list of seeds, got {data!r}"
        )
        return None
    return tuple(range(data))


def _expectations(
    ck: Checker, top: dict[str, Any], species: Mapping[str, Species], seconds: float
) -> list[Expectation]:
    if "expect" not in top:
        return []  # reported as a missing required key
    items = ck.sequence(("expect",), "'expect'")
    if items is None:
        return []
    if not items:
        ck.fail(("expect",), "'expect' must list at least one expectation")
    out: list[Expectation] = []
    for i in range(len(items)):
        parsed = _expectation(ck, ("expect", i), species, seconds)
        if parsed is not None:
            out.append(parsed)
    return out


def _expectation(
    ck: Checker, here: tuple[str | int, ...], species: Mapping[str, Species], seconds: float
) -> Expectation | None:
    raw = ck.mapping(here, "an expectation", required=("metric",), optional=_EXPECT_KEYS)
    if raw is None or "metric" not in raw:
        return None
    before = len(ck.problems)
    metric_name = ck.text((*here, "metric"), "'metric'", choices=tuple(METRICS))
    who = _who(ck, here, raw, species)
    comparators = [k for k in COMPARATORS if k in raw]
    if len(comparators) != 1:
        ck.fail(
            here,
            f"an expectation needs exactly one of {', '.join(COMPARATORS)}"
            f"{' (got ' + ', '.join(comparators) + ')' if comparators else ''}",
        )
        return None
    op = comparators[0]
    threshold = ck.limited((*here, op), f"'{op}'", limits.THRESHOLD)
    branch = None
    spec = METRICS.get(metric_name or "")
    if spec is not None:
        if spec.needs_branch:
            branch = ck.text((*here, "branch"), "'branch'") if "branch" in raw else None
            if "branch" not in raw:
                ck.fail(
                    here,
                    f"metric '{spec.name}' needs 'branch: NAME' (a top-level "
                    "branch of the tree, e.g. flee, feed, rest)",
                )
        elif "branch" in raw:
            ck.fail((*here, "branch"), f"metric '{spec.name}' takes no 'branch'", key=True)
        if spec.all_fish_only and who is not None:
            ck.fail(
                (*here, "species"),
                f"metric '{spec.name}' is counted over all fish: use 'all: true'",
            )
    window = _window(ck, here, raw, seconds)
    if len(ck.problems) > before or metric_name is None or threshold is None or window is None:
        return None
    label = raw.get("name")
    line, column = ck.located.where(here)
    return Expectation(
        metric=metric_name,
        species=who,
        op=op,
        threshold=threshold,
        window=window,
        branch=branch,
        name=label if isinstance(label, str) else "",
        line=line,
        column=column,
    )


def _who(
    ck: Checker, here: tuple[str | int, ...], raw: dict[str, Any], species: Mapping[str, Species]
) -> str | None:
    if ("species" in raw) == ("all" in raw):
        ck.fail(here, "an expectation names either 'species: NAME' or 'all: true'")
        return None
    if "all" in raw:
        if raw["all"] is not True:
            ck.fail((*here, "all"), f"'all' must be true, got {raw['all']!r}")
        return None
    name = ck.text((*here, "species"), "'species'")
    if name is not None and name not in species:
        ck.fail(
            (*here, "species"), f"unknown species '{name}' (known: {', '.join(sorted(species))})"
        )
    return name


def _window(
    ck: Checker, here: tuple[str | int, ...], raw: dict[str, Any], seconds: float
) -> Window | None:
    def seconds_at(key: str) -> float | None:
        return ck.number((*here, key), f"'{key}'", 0.0, MAX_SECONDS)

    if "to" in raw and "by" in raw:
        ck.fail((*here, "by"), "give 'to' or 'by', not both", key=True)
        return None
    if "after_event" in raw or "within" in raw:
        if "after_event" not in raw or "within" not in raw:
            ck.fail(here, "'after_event' and 'within' go together")
            return None
        if any(k in raw for k in ("from", "to", "by")):
            ck.fail(here, "a window after events takes no 'from', 'to' or 'by'")
            return None
        kind = ck.text((*here, "after_event"), "'after_event'", choices=EVENT_TYPES)
        within = ck.number((*here, "within"), "'within'", 0.0, MAX_SECONDS, exclusive_min=True)
        if kind is None or within is None:
            return None
        return Window(after_event=kind, within=within)
    start = seconds_at("from") if "from" in raw else 0.0
    end_key = "to" if "to" in raw else "by" if "by" in raw else None
    end = seconds_at(end_key) if end_key else None
    if start is None or (end_key and end is None):
        return None
    if end is not None and end <= start:
        ck.fail(
            (*here, end_key or "to"), f"the window ends ({end:g} s) before it starts ({start:g} s)"
        )
        return None
    if end is not None and end > seconds + 1e-9:
        ck.fail(
            (*here, end_key or "to"), f"the window ends at {end:g} s, after the run ({seconds:g} s)"
        )
        return None
    return Window(start=start, end=end)
