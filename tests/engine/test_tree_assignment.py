"""Run on: a tree assigned to species or single fish at run time drives exactly those
fish; the others keep their trees; fish given back run their species' tree again."""

from __future__ import annotations

import numpy as np
from scenarios import build_session

from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.engine.session_debugger import SessionDebugger
from btstudio.engine.tree_assignment import owners, release_tree


def probe_tree() -> TreeData:
    """A tree whose only leaf is easy to spot in ``action_of``."""
    leaf = NodeData("probe_wander", "Wander", params={"profile": "roam"})
    return TreeData("probe", NodeData("probe_root", "Sequence", children=[leaf]))


def session():  # type: ignore[no-untyped-def]
    return build_session([("neon_tetra", 4), ("dwarf_gourami", 3)], seed=5)


def _species(s, name: str) -> list[int]:  # type: ignore[no-untyped-def]
    index = s.world.species_names().index(name)
    return np.flatnonzero(s.world.fish.species == index).tolist()


def test_the_chosen_species_fish_run_the_new_trees_leaves() -> None:
    s = session()
    s.run(0.5)
    neons, gouramis = _species(s, "neon_tetra"), _species(s, "dwarf_gourami")
    by_tree = s.assign_tree(probe_tree(), species=["dwarf_gourami"])
    assert by_tree["probe"] == gouramis
    s.step()
    assert [s.action_of(f) for f in gouramis] == ["probe_wander"] * len(gouramis)
    assert all(s.action_of(f) not in (None, "probe_wander") for f in neons)
    assert owners(s) == [("probe" if f in gouramis else "community_fish") for f in range(7)]


def test_a_single_fish_and_giving_the_fish_back() -> None:
    s = session()
    s.run(0.3)
    default = s.tree_of_species[0]
    s.assign_tree(probe_tree(), fish=[2])
    s.step()
    assert s.action_of(2) == "probe_wander"
    assert s.action_of(1) != "probe_wander"
    assert s.trees[default].fish.tolist() == [0, 1, 3, 4, 5, 6]
    release_tree(s, "probe")
    assert "probe" not in s.trees and sorted(s.trees[default].fish.tolist()) == list(range(7))
    s.step()
    assert s.action_of(2) != "probe_wander"


def test_reassigning_moves_the_fish_not_chosen_any_more_back() -> None:
    s = session()
    s.assign_tree(probe_tree(), species=["neon_tetra"])
    s.assign_tree(probe_tree(), species=["dwarf_gourami"])
    assert s.trees["probe"].fish.tolist() == _species(s, "dwarf_gourami")
    assert sorted(s.trees["community_fish"].fish.tolist()) == _species(s, "neon_tetra")


def test_a_tree_left_without_fish_stops_and_can_be_given_fish_again() -> None:
    s = session()
    s.assign_tree(probe_tree(), fish=range(7))
    assert list(s.trees) == ["probe"]
    s.step()
    release_tree(s, "probe")
    assert list(s.trees) == ["community_fish"]
    s.step()
    assert all(s.action_of(f) != "probe_wander" for f in range(7))


def test_same_assignment_same_run() -> None:
    runs = []
    for _ in range(2):
        s = session()
        s.run(0.3)
        s.assign_tree(probe_tree(), species=["neon_tetra"])
        s.run(0.5)
        runs.append(s.world.fish.position.copy())
    assert np.array_equal(runs[0], runs[1])


def test_with_a_debugger_attached_the_new_tree_is_debuggable() -> None:
    s = session()
    debugger = SessionDebugger.attach(s)
    s.assign_tree(probe_tree(), fish=[1, 4])
    debugger.break_before("probe", "probe_wander", fish=[4])
    s.step()
    assert debugger.in_step
    location = debugger.location
    assert location is not None and location.node_id == "probe_wander" and 4 in location.fish
    debugger.resume()
    assert not debugger.paused
    release_tree(s, "probe")
    assert "probe" not in debugger.debuggers
    s.step()
