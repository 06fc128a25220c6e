"""The number rule, walked over every numeric field (issue 15's property test).

Not a hand list: the fields come from the shipped files of every format (every int or
float leaf of every tree, species, aquarium, scenario and events document — steering
rows, spine, fins, appearance included) and from the tables the loaders check against
(the node registry's parameters, the species sections' ParamSpecs, the documented
limits). Into each field go NaN, ±inf, 1e308, −1, 0 (and the maximum + 1 where the
table has one). Each value must be refused with a located line — at the field itself or
at a mapping or list that holds it — or be accepted; the accepted values of all fields
then run together (one world per value, a few steps): 0 NaN, 0 leaf errors.
"""

from __future__ import annotations

import copy
import math
import shutil
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from btstudio.cli.cmd_validate import validate_file
from btstudio.engine.node_types import make_registry
from btstudio.engine.user_events import parse_events
from btstudio.fish.species import SECTIONS
from btstudio.registry import ParamError, ParamType
from btstudio.yamlio import Problem, limits, loads_located

ROOT = Path(__file__).resolve().parents[1]
HOSTILE: tuple[float, ...] = (math.nan, math.inf, -math.inf, 1e308, -1, 0)
NEVER = (math.nan, math.inf, -math.inf, 1e308)  # no field may accept these
EVENTS = (
    "- {time: 0.5, type: drop_food, point: [0.6, 0.45, 0.2], count: 5}\n"
    "- {time: 1.0, type: tap, point: [0.35, 0.3, 0.45], strength: 1.5}\n"
)
Path_ = tuple[Any, ...]


def numeric_leaves(data: Any, path: Path_ = ()) -> Iterator[tuple[Path_, float]]:
    """Every int or float (not bool) in a plain YAML document, with its key path."""
    if isinstance(data, dict):
        for key, value in data.items():
            yield from numeric_leaves(value, (*path, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield from numeric_leaves(value, (*path, i))
    elif isinstance(data, int | float) and not isinstance(data, bool):
        yield path, data


def put(data: Any, path: Path_, value: Any) -> Any:
    """A copy of ``data`` with ``value`` at ``path`` (only the containers on the path are
    copied; the rest is shared)."""
    if not path:
        return value
    out = copy.copy(data)
    out[path[0]] = put(data[path[0]], path[1:], value)
    return out


def dump(data: Any) -> str:
    dumper = getattr(yaml, "CSafeDumper", yaml.SafeDumper)  # libyaml when there: fast
    return yaml.dump(data, Dumper=dumper, sort_keys=False, allow_unicode=True, width=10_000)


def located_at(problems: list[Problem], text: str, path: Path_) -> bool:
    """One of ``problems`` is located at ``path`` or at a mapping / list holding it."""
    doc = loads_located(text, "x")
    places = {doc.where(path[:n]) for n in range(1, len(path) + 1)}
    keys = {doc.where(path[:n], key=True) for n in range(1, len(path) + 1)}
    return any(p.line >= 1 and (p.line, p.column) in places | keys for p in problems)


def _try_batch(
    path: Path,
    data: Any,
    batch: list[Path_],
    value: float,
    registry: Any,
    accepted: dict[float, dict[Path, list[Path_]]],
    unlocated: list[str],
) -> None:
    """Put ``value`` into every field of ``batch`` at once: the fields the problems name
    are refused located; the rest go again together until they validate (all accepted);
    problems that name none of them split the batch in halves, down to one field."""
    todo = list(batch)
    while todo:
        mutated = data
        for where in todo:
            mutated = put(mutated, where, value)
        text = dump(mutated)
        problems = _problems(path, text, registry)
        if not problems:  # every remaining field accepts the value
            assert value not in NEVER, f"{path.name} {todo} accept {value}"
            accepted[value].setdefault(path, []).extend(todo)
            return
        doc = loads_located(text, "x")
        marks = {(p.line, p.column) for p in problems}
        named = [w for w in todo if doc.where(w) in marks]
        if named:
            todo = [w for w in todo if w not in named]
            continue
        if len(todo) == 1:
            if not located_at(problems, text, todo[0]) and not _elsewhere(problems):
                unlocated.append(f"{path.name} {todo[0]} = {value}: {problems[0]}")
            return
        half = len(todo) // 2
        for part in (todo[:half], todo[half:]):
            _try_batch(path, data, part, value, registry, accepted, unlocated)
        return


def _elsewhere(problems: list[Problem]) -> bool:
    """A located refusal about two places at once: a steering profile shared by two tree
    files (SubTree) must be the same in both, so changing one is reported at the SubTree
    node that brings in the other."""
    return all(p.line >= 1 and "is defined differently in" in p.message for p in problems)


class Project:
    """A copy of the project's files in a temporary folder, the layout the loaders find."""

    def __init__(self, root: Path) -> None:
        self.root = root
        for folder in ("species", "trees"):
            shutil.copytree(ROOT / folder, root / folder)
        shutil.copytree(ROOT / "resources", root / "resources")

    def files(self) -> list[Path]:
        return sorted(
            [
                *self.root.glob("species/*.yaml"),
                *self.root.glob("trees/**/*.yaml"),
                *self.root.glob("resources/aquariums/*.yaml"),
                *self.root.glob("resources/scenarios/*.yaml"),
            ]
        )


def _problems(path: Path, text: str, registry: Any) -> list[Problem]:
    original = path.read_text(encoding="utf-8")
    path.write_text(text, encoding="utf-8")
    try:
        return validate_file(str(path), registry)
    finally:
        path.write_text(original, encoding="utf-8")


@pytest.fixture(scope="module")
def project(tmp_path_factory: pytest.TempPathFactory) -> Project:
    return Project(tmp_path_factory.mktemp("walk"))


def _batches(paths: list[Path_]) -> list[list[Path_]]:
    """Fields in groups with no two in one mapping or list (a loader that stops at the
    first bad value of an entry then still reports each)."""
    groups: list[tuple[set[Path_], list[Path_]]] = []
    for where in paths:
        for parents, members in groups:
            if where[:-1] not in parents and len(members) < 40:
                parents.add(where[:-1])
                members.append(where)
                break
        else:
            groups.append(({where[:-1]}, [where]))
    return [members for _, members in groups]


@pytest.fixture(scope="module")
def walk(project: Project) -> dict[float, dict[Path, list[Path_]]]:
    """Validate every hostile value in every numeric field of every shipped file; the
    accepted (value → file → paths) are returned for the run. Fields are mutated a batch
    at a time (each must then be reported at its place); a field the batch's report does
    not name is tried alone."""
    registry = make_registry()
    accepted: dict[float, dict[Path, list[Path_]]] = {v: {} for v in HOSTILE if v in (-1, 0)}
    unlocated: list[str] = []
    fields = 0
    for path in project.files():
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
        assert _problems(path, dump(data), registry) == [], path
        leaves = [where for where, _ in numeric_leaves(data)]
        fields += len(leaves)
        for value in HOSTILE:
            for batch in _batches(leaves):
                _try_batch(path, data, batch, value, registry, accepted, unlocated)
    assert fields > 500  # every shipped file's numbers (today about 750)
    assert unlocated == [], "\n".join(unlocated)
    return accepted


def test_every_numeric_field_refuses_non_finite_and_huge_values_located(
    walk: dict[float, dict[Path, list[Path_]]],
) -> None:
    assert set(walk) == {-1, 0}


@pytest.mark.parametrize("value", [0, -1])
def test_the_accepted_values_run_together_with_no_nan(
    project: Project, walk: dict[float, dict[Path, list[Path_]]], value: float, tmp_path: Path
) -> None:
    """All fields that accept ``value`` set to it at once (fields whose combination is
    refused — e.g. swarming needs m > n — are dropped until the files validate), then a
    few steps of the world with animation."""
    from btstudio.engine.session import Session

    registry = make_registry()
    run = Project(tmp_path / "run")
    for original, found in walk[value].items():
        # population counts stay: all 0 is the empty world, run by test_cli_number_edges
        paths = [w for w in found if w[:1] != ("population",)]
        target = run.root / original.relative_to(project.root)
        data = yaml.safe_load(target.read_text(encoding="utf-8"))
        todo = list(paths)
        for _ in range(len(paths) + 1):
            mutated = data
            for where in todo:
                mutated = put(mutated, where, value)
            text = dump(mutated)
            problems = _problems(target, text, registry)
            if not problems:
                break
            hit = [w for w in todo if located_at(problems[:1], text, w)]
            drop = hit or todo[-1:]  # the fields the first problem is about, else the last
            todo = [w for w in todo if w not in drop]
        target.write_text(text, encoding="utf-8")
    _revert_inconsistent(run, project, registry)
    session = Session.from_files(
        run.root / "resources" / "aquariums" / "community.yaml",
        species_dir=run.root / "species",
        trees_dir=run.root / "trees",
        animate=True,
        seed=3,
    )
    for _ in range(15):
        session.step()
    fish = session.world.fish
    assert fish.n > 0
    assert np.isfinite(fish.position).all() and np.isfinite(fish.velocity).all()
    assert list(session.errors) == []


def _revert_inconsistent(run: Project, project: Project, registry: Any) -> None:
    """Files valid alone may disagree together (a steering profile shared by two tree
    files): put back the files the remaining problems name."""
    for _ in range(20):
        problems = [p for f in run.files() for p in validate_file(str(f), registry)]
        if not problems:
            return
        for f in run.files():
            if any(str(f) in p.message or p.file == str(f) for p in problems):
                original = project.root / f.relative_to(run.root)
                f.write_text(original.read_text(encoding="utf-8"), encoding="utf-8")
    pytest.fail("the mutated files do not validate together")


def test_every_numeric_node_parameter_refuses_hostile_values() -> None:
    """The registry's tables: every number-typed parameter of every node type and of
    every steering behaviour refuses non-finite and huge values, and its maximum + 1."""
    from btstudio.steering.catalogue import BEHAVIOURS

    numeric = {ParamType.INT, ParamType.FLOAT, ParamType.DURATION, ParamType.FLOAT_LIST}
    specs = [(s.type_name, p) for s in make_registry() for p in s.params]
    specs += [(name, p) for name, b in BEHAVIOURS.items() for p in b.params]
    specs += [(section, p) for section, params in SECTIONS.items() for p in params]
    checked = 0
    for owner, p in specs:
        if p.type not in numeric:
            continue
        checked += 1
        wrap = (lambda v: [v]) if p.type is ParamType.FLOAT_LIST else (lambda v: v)
        bad = [*NEVER, 10**400]
        if p.maximum is not None:
            bad.append(p.maximum + 1)
        for value in bad:
            if p.type is ParamType.INT and isinstance(value, float) and math.isfinite(value):
                value = int(value) if value == int(value) else value
            with pytest.raises(ParamError):
                p.check(wrap(value))
                pytest.fail(f"{owner}.{p.name} accepted {value!r}")
    assert checked > 80


def test_every_event_number_refuses_hostile_values_located() -> None:
    data = yaml.safe_load(EVENTS)
    assert parse_events(loads_located(EVENTS, "e.yaml"), 1 / 30)[1] == []
    for where, _ in numeric_leaves(data):
        for value in HOSTILE:
            text = dump(put(data, where, value))
            events, problems = parse_events(loads_located(text, "e.yaml"), 1 / 30)
            if problems:
                assert located_at(problems, text, where), (where, value, problems)
            else:
                assert value not in NEVER and len(events) == 2


def test_every_documented_limit_refuses_one_past_its_bounds() -> None:
    for item in limits.LIMITS.values():
        assert item.problem(item.high + 1, "x") is not None, item.key
        below = item.low if item.low_open else item.low - 1
        assert item.problem(below, "x") is not None, item.key
        for value in NEVER:
            assert item.problem(value, "x") is not None, item.key
