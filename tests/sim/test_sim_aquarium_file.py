"""aquarium/1 files: the shipped community tank loads; bad files give located errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.sim import DECORATION_KINDS, REST_KINDS, World
from btstudio.sim.aquarium import PopulationEntry, scaled_counts
from btstudio.sim.aquarium_file import check_aquarium_file, load_aquarium
from btstudio.yamlio import LoadError

ROOT = Path(__file__).resolve().parents[2]
COMMUNITY = ROOT / "resources" / "aquariums" / "community.yaml"


def test_community_aquarium_is_decorated_and_mixed() -> None:
    a = load_aquarium(COMMUNITY)
    assert a.name == "community" and a.seed == 7
    assert (a.tank.width, a.tank.height, a.tank.depth) == (1.2, 0.5, 0.45)
    assert 30 <= a.fish_count <= 50
    assert len(a.population) == 5
    assert {d.kind for d in a.decorations} == {"rock", "root", "plant"}
    assert {d.kind for d in a.decorations} <= set(DECORATION_KINDS)
    assert {r.kind for r in a.rest_places} >= {"bottom", "plants", "crevice", "shade"}
    assert {r.kind for r in a.rest_places} <= set(REST_KINDS)
    assert check_aquarium_file(COMMUNITY) == []


def test_world_from_community_spawns_fish_clear_of_obstacles_in_their_bands() -> None:
    w = World.from_aquarium(load_aquarium(COMMUNITY))
    f = w.fish
    assert f.n == 35
    assert w.obstacles.penetration(f.position, f.radius).max() == 0.0
    assert not w.tank.body_outside(f.position, f.radius).any()
    y = f.position[:, 1] / w.tank.height
    assert ((y >= f.band_low - 0.05) & (y <= f.band_high + 0.05)).all()
    assert len(w.obstacles) == sum(len(d.spheres) for d in w.obstacles.decorations)


def test_population_scaling_keeps_the_mix() -> None:
    pop = (PopulationEntry("a", 20), PopulationEntry("b", 6), PopulationEntry("c", 2))
    assert scaled_counts(pop, 28) == [20, 6, 2]
    assert scaled_counts(pop, 56) == [40, 12, 4]
    assert sum(scaled_counts(pop, 1000)) == 1000
    assert scaled_counts(pop, 0) == [0, 0, 0]
    w = World.from_aquarium(load_aquarium(COMMUNITY), fish_count=70)
    assert w.fish.n == 70


BASE = """\
btstudio: aquarium/1
name: t
tank: {width: 1.0, height: 0.5, depth: 0.4}
"""

BAD = [
    (
        "btstudio: aquarium/2\nname: t\ntank: {width: 1, height: 1, depth: 1}\n",
        "t.yaml:1:11: expected 'btstudio: aquarium/1', got 'aquarium/2'",
    ),
    (
        BASE + "tanks: 3\n",
        "t.yaml:4:1: unknown key 'tanks' in an aquarium file (expected: "
        "btstudio, clock, decoration, description, dt, name, population, rest_places, seed, "
        "tank)",
    ),
    (
        "btstudio: aquarium/1\nname: t\ntank: {width: -1, height: 0.5, depth: 0.4}\n",
        "t.yaml:3:15: tank width must be a number in [0.1, 100] m, got -1",
    ),
    (
        BASE + "decoration:\n  - {id: r, kind: boulder, spheres: [{at: [0.5, 0, 0.2], "
        "radius: 0.1}]}\n",
        "t.yaml:5:19: decoration 'kind' must be one of rock, root, plant, ornament, got 'boulder'",
    ),
    (
        BASE + "decoration:\n  - {id: r, kind: rock, spheres: [{at: [0.5, 0, 0.2], radius: 0}]}\n",
        "t.yaml:5:63: sphere radius must be a number in (0, 10] m, got 0",
    ),
    (
        BASE
        + "decoration:\n  - {id: r, kind: rock, spheres: [{at: [1.5, 0, 0.2], radius: 0.1}]}\n",
        "t.yaml:5:40: sphere centre x = 1.5 is outside the tank (0 .. 1)",
    ),
    (
        BASE + "decoration:\n  - {id: r, kind: rock, spheres: []}\n",
        "t.yaml:5:34: 'spheres' needs at least one sphere",
    ),
    (
        BASE + "rest_places:\n  - {id: a, kind: bed, at: [0.5, 0, 0.2]}\n",
        "t.yaml:5:19: rest place 'kind' must be one of bottom, plants, crevice, shade, surface, "
        "stone, got 'bed'",
    ),
    (
        BASE + "rest_places:\n  - {id: a, kind: bottom, at: [0.5, 0, 0.2]}\n"
        "  - {id: a, kind: shade, at: [0.5, 0, 0.2]}\n",
        "t.yaml:6:10: duplicate id 'a' (first used at line 5, column 10)",
    ),
    (
        BASE + "population:\n  - {species: shark, count: 3}\n",
        "t.yaml:5:15: unknown species 'shark' (known: bristlenose_pleco, dwarf_gourami, "
        "kuhli_loach, neon_tetra, ram_cichlid)",
    ),
    (
        BASE + "population:\n  - {species: neon_tetra, count: -3}\n",
        "t.yaml:5:34: 'count' must be a whole number in [0, 10000] fish, got -3",
    ),
    (
        BASE + "clock: {day_length: 0}\n",
        "t.yaml:4:21: clock day_length must be a number in [1, 10000000] s, got 0",
    ),
]


@pytest.mark.parametrize(("text", "message"), BAD, ids=[m.split(": ", 1)[1][:40] for _, m in BAD])
def test_located_errors(tmp_path: Path, text: str, message: str) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(LoadError) as info:
        load_aquarium(path)
    lines = [line.replace(str(tmp_path) + "/", "") for line in info.value.lines()]
    assert lines == [message]
    assert [str(p).replace(str(tmp_path) + "/", "") for p in check_aquarium_file(path)] == lines


def test_unknown_species_accepted_when_the_caller_knows_them(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text(BASE + "population:\n  - {species: shark, count: 3}\n", encoding="utf-8")
    assert load_aquarium(path, known_species={"shark"}).population[0].count == 3


def test_missing_file_is_one_located_problem(tmp_path: Path) -> None:
    problems = check_aquarium_file(tmp_path / "nope.yaml")
    assert len(problems) == 1 and "cannot read file" in problems[0].message


def test_species_files_of_the_project_are_known(tmp_path: Path) -> None:
    (tmp_path / "species").mkdir()
    (tmp_path / "species" / "shark.yaml").write_text("btstudio: species/1\nname: shark\n")
    (tmp_path / "aquariums").mkdir()
    path = tmp_path / "aquariums" / "t.yaml"
    path.write_text(BASE + "population:\n  - {species: shark, count: 3}\n", encoding="utf-8")
    assert check_aquarium_file(path) == []
    assert load_aquarium(path).population[0].species == "shark"
