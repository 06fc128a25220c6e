"""Scenario files: what a valid one means, and a located one-line error for each mistake."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.project_files import DEFAULT_AQUARIUM, RESOURCES_DIR
from btstudio.scenario.scenario_file import Window, load_scenario
from btstudio.yamlio import LoadError


def _write(tmp_path: Path, text: str) -> Path:
    path = tmp_path / "s.yaml"
    path.write_text(text, encoding="utf-8")
    return path


def _rel_aquarium(tmp_path: Path) -> str:
    import os

    return os.path.relpath(DEFAULT_AQUARIUM, tmp_path)


def test_a_full_scenario_loads_with_overrides_and_windows(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        f"""btstudio: scenario/1
name: full
aquarium: {_rel_aquarium(tmp_path)}
fish: {{neon_tetra: 7, kuhli_loach: 0}}
start_hour: 22.5
needs: {{neon_tetra: {{hunger: 0.75}}}}
seconds: 12
seeds: [4, 2, 4]
events:
  - {{time: 1.0, type: tap, point: [0.6, 0.3, 0.45], strength: 2}}
expect:
  - {{species: neon_tetra, metric: food_eaten, at_least: 2, by: 10}}
  - {{species: neon_tetra, metric: share_in_branch, branch: flee, at_least: 0.5,
     after_event: tap, within: 2}}
  - {{all: true, metric: outside_tank, equals: 0, from: 2, to: 12, name: inside}}
""",
    )
    sc = load_scenario(path)
    counts = {p.species: p.count for p in sc.aquarium.population}
    assert counts["neon_tetra"] == 7 and counts["kuhli_loach"] == 0
    assert counts["ram_cichlid"] == 4  # untouched
    tetra = next(p for p in sc.aquarium.population if p.species == "neon_tetra")
    assert tetra.start == (("hunger", 0.75),)
    assert sc.aquarium.clock.start_hour == 22.5
    assert sc.seeds == (4, 2)
    assert sc.seconds == 12
    assert [(e.type, e.point, e.strength) for e in sc.events] == [("tap", (0.6, 0.3, 0.45), 2.0)]
    first, second, third = sc.expectations
    assert (first.metric, first.species, first.op, first.threshold) == (
        "food_eaten",
        "neon_tetra",
        "at_least",
        2,
    )
    assert first.window == Window(0.0, 10.0)
    assert second.window == Window(after_event="tap", within=2.0) and second.branch == "flee"
    assert third.species is None and third.window == Window(2.0, 12.0) and third.name == "inside"
    assert (first.line, second.line, third.line) == (12, 13, 15)
    assert first.describe() == "neon_tetra food_eaten >= 2 (by 10 s)"
    assert second.describe() == (
        "neon_tetra share_in_branch[flee] >= 0.5 (within 2 s after each tap)"
    )


def test_seed_count_means_seeds_zero_to_n_minus_one(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        "btstudio: scenario/1\nname: n\nseeds: 3\nexpect:\n"
        "  - {all: true, metric: nan_count, equals: 0}\n",
    )
    sc = load_scenario(path)
    assert sc.seeds == (0, 1, 2) and sc.seconds == 60.0
    assert Path(sc.aquarium_path) == DEFAULT_AQUARIUM


BAD = [
    (
        "expect:\n  - {species: neon, metric: food_eaten, at_least: 1}\n",
        "s.yaml:4:15: unknown species 'neon' (known: bristlenose_pleco, dwarf_gourami, "
        "kuhli_loach, neon_tetra, ram_cichlid)",
    ),
    (
        "expect:\n  - {all: true, metric: eaten, at_least: 1}\n",
        "s.yaml:4:25: 'metric' must be one of food_eaten, flee_events, chases, feints, displays, "
        "courtships, share_in_branch, seconds_in_branch, polarization, nnd_body_lengths, "
        "depth_band_share, hunger, stress, fatigue, outside_tank, obstacle_penetrations, "
        "nan_count, max_corner_stuck_s, count, got 'eaten'",
    ),
    (
        "expect:\n  - {all: true, metric: count, at_least: 1, at_most: 3}\n",
        "s.yaml:4:5: an expectation needs exactly one of at_least, at_most, equals "
        "(got at_least, at_most)",
    ),
    (
        "expect:\n  - {all: true, metric: share_in_branch, at_least: 1}\n",
        "s.yaml:4:5: metric 'share_in_branch' needs 'branch: NAME' (a top-level branch of "
        "the tree, e.g. flee, feed, rest)",
    ),
    (
        "expect:\n  - {species: neon_tetra, metric: outside_tank, equals: 0}\n",
        "s.yaml:4:15: metric 'outside_tank' is counted over all fish: use 'all: true'",
    ),
    (
        "seconds: 10\nexpect:\n  - {all: true, metric: nan_count, equals: 0, by: 20}\n",
        "s.yaml:5:51: the window ends at 20 s, after the run (10 s)",
    ),
    (
        "expect:\n  - {all: true, metric: nan_count, equals: 0, from: 5, to: 2}\n",
        "s.yaml:4:60: the window ends (2 s) before it starts (5 s)",
    ),
    (
        "expect:\n  - {all: true, metric: nan_count, equals: 0, after_event: tap}\n",
        "s.yaml:4:5: 'after_event' and 'within' go together",
    ),
    (
        "expect:\n  - {all: true, metric: nan_count, equals: .nan}\n",
        "s.yaml:4:44: 'equals' must be a number in [-1000000000, 1000000000], got nan",
    ),
    (
        "seeds: 0\nexpect:\n  - {all: true, metric: nan_count, equals: 0}\n",
        "s.yaml:3:8: 'seeds' must be a count 1 .. 10000 or a list of seeds, got 0",
    ),
    (
        "fish: {neon_tetra: 1.5}\nexpect:\n  - {all: true, metric: count, equals: 0}\n",
        "s.yaml:3:20: fish count of 'neon_tetra' must be a whole number 0 .. 5000, got 1.5",
    ),
    (
        "needs: {neon_tetra: {hunger: 2}}\nexpect:\n  - {all: true, metric: count, equals: 0}\n",
        "s.yaml:3:30: 'hunger' must be <= 1, got 2",
    ),
    (
        "aquarium: /etc/passwd\nexpect:\n  - {all: true, metric: count, equals: 0}\n",
        "s.yaml:3:11: '/etc/passwd' must be a path relative to the scenario file's folder",
    ),
    (
        "aquarium: missing.yaml\nexpect:\n  - {all: true, metric: count, equals: 0}\n",
        "s.yaml:3:11: file 'missing.yaml' does not exist",
    ),
    (
        "events:\n  - {time: -1, type: tap, point: [0, 0, 0]}\n"
        "expect:\n  - {all: true, metric: count, equals: 0}\n",
        "s.yaml:4:12: event 'time' must be a number in [0, 10000000] s, got -1",
    ),
    (
        "speed: 3\nexpect:\n  - {all: true, metric: count, equals: 0}\n",
        "s.yaml:3:1: unknown key 'speed' in a scenario file",
    ),
]


@pytest.mark.parametrize(("body", "message"), BAD)
def test_each_mistake_is_one_located_line(tmp_path: Path, body: str, message: str) -> None:
    path = _write(tmp_path, "btstudio: scenario/1\nname: bad\n" + body)
    with pytest.raises(LoadError) as err:
        load_scenario(path)
    lines = [line.replace(str(tmp_path) + "/", "") for line in err.value.lines()]
    assert any(line.startswith(message) for line in lines), lines


def test_a_wrong_format_tag_and_hostile_yaml_are_refused(tmp_path: Path) -> None:
    path = _write(tmp_path, "btstudio: tree/1\nname: x\nexpect: []\n")
    with pytest.raises(LoadError) as err:
        load_scenario(path)
    lines = err.value.lines()
    assert any("expected format tag 'scenario/1', got 'tree/1'" in line for line in lines)
    assert any("'expect' must list at least one expectation" in line for line in lines)
    path = _write(tmp_path, "btstudio: !!python/object:os.system scenario/1\nname: x\n")
    with pytest.raises(LoadError) as err:
        load_scenario(path)
    assert len(err.value.lines()) == 1 and "s.yaml:1:" in err.value.lines()[0]


def test_every_shipped_scenario_is_valid() -> None:
    files = sorted((RESOURCES_DIR / "scenarios").glob("*.yaml"))
    assert len(files) >= 8
    names = {load_scenario(f).name for f in files}
    assert {"feeding", "tap and flight", "schooling", "night rest", "no escapes"} <= names
