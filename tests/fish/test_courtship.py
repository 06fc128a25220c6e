"""Courtship at dawn (beyond the thesis): in the community aquarium each ram pair displays
to its partner, the two tail-beat side by side, and the pair on the flat stone cleans it."""

from __future__ import annotations

import dataclasses
from pathlib import Path

import numpy as np
import pytest

from btstudio.engine.loading import load_session_inputs
from btstudio.engine.session import Session

ROOT = Path(__file__).resolve().parents[2]
COURT = {"court_display", "tail_beat", "clean_stone"}


def _rams_at(hour: float, seed: int = 0) -> Session:
    aquarium, species, trees, tree_for = load_session_inputs(
        ROOT / "resources" / "aquariums" / "community.yaml", None, None, None
    )
    population = tuple(
        dataclasses.replace(p, count=4 if p.species == "ram_cichlid" else 0)
        for p in aquarium.population
    )
    clock = dataclasses.replace(aquarium.clock, start_hour=hour)
    aquarium = dataclasses.replace(aquarium, population=population, seed=seed, clock=clock)
    s = Session(aquarium, species, trees, tree_for=tree_for, animate=True)
    s.fish_world.needs.hunger[:] = 0.1
    s.fish_world.needs.fatigue[:] = 0.1
    return s


@pytest.fixture(scope="module")
def dawn() -> dict:
    s = _rams_at(7.0)
    fw, f = s.fish_world, s.world.fish
    ram = [sp.name for sp in s.species].index("ram_cichlid")
    rams = np.flatnonzero(f.species == ram)
    stone = next(i for i, p in enumerate(s.world.rest_places) if p.kind == "stone")
    seen = {"court_display": [], "tail_beat": [], "clean_stone": []}
    branch_ticks = 0
    for _ in range(int(45.0 / s.world.dt)):
        s.step()
        acts = s.actions()
        pose = s.pose_of_species(ram)  # rows in the rams' order
        for a, b in ((rams[0], rams[1]), (rams[2], rams[3])):
            if acts[a] == acts[b] and acts[a] in seen:
                d = float(np.linalg.norm(f.position[a] - f.position[b]))
                aligned = float(np.dot(f.forward[a], f.forward[b]))
                seen[acts[a]].append((a, d, aligned, fw.display[a], fw.display[b]))
        for r in rams:
            branch_ticks += acts[r] in COURT
            if acts[r] == "clean_stone":
                snout = f.position[r] + f.forward[r] * 0.5 * f.body_length[r]
                gap = np.linalg.norm(snout - s.world.rest_places[stone].position)
                seen.setdefault("stone_gap", []).append(float(gap))
        if pose is not None and acts[rams[0]] == "court_display" and fw.display[rams[0]] > 0.9:
            seen.setdefault("pectoral", []).append(float(pose.fins.pectoral_left[0]))
    return {
        "s": s,
        "rams": rams,
        "stone": stone,
        "seen": seen,
        "share": branch_ticks / (4 * int(45.0 / s.world.dt)),
    }


def test_the_first_pair_holds_the_flat_stone_the_second_another_bottom_spot(dawn) -> None:
    s, rams, stone = dawn["s"], dawn["rams"], dawn["stone"]
    fw = s.fish_world
    assert list(fw.partner[rams]) == [rams[1], rams[0], rams[3], rams[2]]
    assert np.allclose(fw.home[rams[:2]], s.world.rest_places[stone].position)
    assert np.linalg.norm(fw.home[rams[2]] - fw.home[rams[0]]) > 0.4  # far apart


def test_at_dawn_the_pairs_court_display_tail_beat_and_clean_the_stone(dawn) -> None:
    s, rams, seen = dawn["s"], dawn["rams"], dawn["seen"]
    assert dawn["share"] > 0.3  # a large part of the dawn goes to courtship
    assert np.all(s.fish_world.counters["courtships"][rams] >= 1)
    display = seen["court_display"]
    assert display and min(d for _, d, *_ in display) < 0.12  # circling each other
    assert max(min(da, db) for *_, da, db in display) > 0.9  # both with fins spread
    assert np.degrees(np.median(seen["pectoral"])) > 60.0  # the pose shows it
    beat = [(d, al) for _, d, al, *_ in seen["tail_beat"]]
    side_by_side = [d for d, al in beat if d < 0.07 and al > 0.8]  # close, heading alike
    assert len(side_by_side) > 20
    assert seen["stone_gap"] and min(seen["stone_gap"]) < 0.03  # picking at the stone


def test_at_noon_there_is_no_courtship() -> None:
    s = _rams_at(12.0)
    for _ in range(int(20.0 / s.world.dt)):
        s.step()
        assert not set(s.actions()) & COURT
