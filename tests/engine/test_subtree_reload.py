"""Hot reload through an included file (FORMATS.md §2.1): editing a tree file that
running trees include rebuilds every one of them, keeping node state by prefixed id;
trees that do not include it are untouched."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from scenarios import REGISTRY, build_session

from btstudio.doc.tree_file import load_tree
from btstudio.yamlio import LoadError

ROAM = """btstudio: tree/1
name: roam
root:
  id: solo_roam
  type: RandomSelector
  params: {weights: [0.75, 0.25]}
  children:
    - {id: wander_about, type: Wander, params: {profile: pause}}
    - {id: pause, type: Pause, params: {profile: pause, min_duration: 2.0, max_duration: 6.0}}
"""

MAIN = """btstudio: tree/1
name: {name}
root:
  id: root
  type: PrioritySelector
  children:
    - id: flee
      type: Sequence
      children:
        - {{id: panic_check, type: IsPanicking}}
        - {{id: flee_threat, type: Flee, params: {{profile: flee}}}}
    - {{id: roam, type: SubTree, params: {{file: common/roam.yaml}}}}
"""

OTHER = """btstudio: tree/1
name: other
root: {id: pause, type: Pause, params: {profile: pause, min_duration: 2.0, max_duration: 6.0}}
"""


def _files(folder: Path) -> dict[str, Path]:
    (folder / "common").mkdir()
    paths = {
        "roam": folder / "common" / "roam.yaml",
        "a": folder / "a.yaml",
        "b": folder / "b.yaml",
        "other": folder / "other.yaml",
    }
    paths["roam"].write_text(ROAM)
    paths["a"].write_text(MAIN.format(name="a"))
    paths["b"].write_text(MAIN.format(name="b"))
    paths["other"].write_text(OTHER)
    return paths


def test_editing_an_included_file_reloads_every_tree_using_it(tmp_path: Path) -> None:
    paths = _files(tmp_path)
    trees = {name: load_tree(paths[name], REGISTRY) for name in ("a", "b", "other")}
    s = build_session(
        [("neon_tetra", 4), ("dwarf_gourami", 2), ("kuhli_loach", 2)],
        trees=trees,
        tree_for={"neon_tetra": "a", "dwarf_gourami": "b", "kuhli_loach": "other"},
    )
    for _ in range(40):
        s.step()
    a = s.trees["a"]
    assert a.uses(paths["roam"]) and not s.trees["other"].uses(paths["roam"])
    assert "roam/pause" in a.tree.by_id and "roam/solo_roam" in a.tree.by_id
    before = {
        tree: {
            n.id: s.trees[tree].runner.state.running[n.index].copy()
            for n in s.trees[tree].tree.nodes
        }
        for tree in ("a", "b")
    }
    assert any(before["a"][i].any() for i in ("roam/pause", "roam/wander_about"))
    other_tree = s.trees["other"].tree

    edited = load_tree(paths["roam"], REGISTRY)
    pause = edited.find("pause")
    assert pause is not None
    pause.params["max_duration"] = 9.0
    assert s.reload_included(paths["roam"], edited) == {"a": [], "b": []}

    for tree in ("a", "b"):
        slot = s.trees[tree]
        assert slot.tree.node("roam/pause").leaf.params["max_duration"] == 9.0
        for node in slot.tree.nodes:  # same ids, same shape: every agent keeps its state
            assert np.array_equal(slot.runner.state.running[node.index], before[tree][node.id])
    assert s.trees["other"].tree is other_tree
    assert paths["roam"].read_text() == ROAM  # nothing was written
    s.step()

    # a later edit of the including tree itself still sees the edited include
    a_doc = s.trees["a"].data.clone()
    s.reload_tree(a_doc)
    assert s.trees["a"].tree.node("roam/pause").leaf.params["max_duration"] == 9.0


def test_an_edit_that_removes_a_running_node_resets_those_agents(tmp_path: Path) -> None:
    paths = _files(tmp_path)
    trees = {"a": load_tree(paths["a"], REGISTRY)}
    s = build_session([("neon_tetra", 6)], trees=trees, tree_for={"neon_tetra": "a"})
    for _ in range(40):
        s.step()
    slot = s.trees["a"]
    pausing = np.flatnonzero(slot.runner.state.running[slot.tree.node("roam/pause").index])
    edited = load_tree(paths["roam"], REGISTRY)
    edited.root.children = edited.root.children[:1]
    edited.root.params = {}
    vanished = s.reload_included(paths["roam"], edited)
    assert vanished == {"a": ["roam/pause"]}
    assert not s.trees["a"].runner.state.running[:, pausing].any()


def test_a_broken_edit_of_an_included_file_is_refused_and_the_run_goes_on(
    tmp_path: Path,
) -> None:
    paths = _files(tmp_path)
    trees = {"a": load_tree(paths["a"], REGISTRY)}
    s = build_session([("neon_tetra", 2)], trees=trees, tree_for={"neon_tetra": "a"})
    s.step()
    tree = s.trees["a"].tree
    edited = load_tree(paths["roam"], REGISTRY)
    edited.root.type = "Wandr"
    with pytest.raises(LoadError, match="unknown node type 'Wandr'"):
        s.reload_included(paths["roam"], edited)
    assert s.trees["a"].tree is tree and not s.trees["a"].overrides
    s.step()


def test_a_recording_carries_the_files_its_trees_include(tmp_path: Path) -> None:
    from btstudio.engine.recording import load_recording
    from btstudio.engine.replay import read_sources, session_from_recording

    paths = _files(tmp_path)
    _aquarium, _species, trees, tree = read_sources(trees_dir=tmp_path)
    assert [t.member for t in trees] == [
        "trees/a.yaml",
        "trees/b.yaml",
        "trees/common/roam.yaml",
        "trees/other.yaml",
    ]
    assert tree is None
    _a, _s, alone, only = read_sources(tree_path=paths["a"])
    assert [t.member for t in alone] == ["trees/a.yaml", "trees/common/roam.yaml"]
    assert only == "trees/a.yaml"
    from btstudio.engine.replay import Recorder
    from btstudio.engine.session import Session

    s = Session.from_files(tree_path=paths["a"], fish_count=4, animate=False)

    recorder = Recorder(s, read_sources(tree_path=paths["a"]))
    for _ in range(3):
        s.step()
    out = tmp_path / "run.btrec"
    recorder.recording().save(out)
    replayed = session_from_recording(load_recording(out), str(out))
    assert "roam/pause" in replayed.trees["a"].tree.by_id
