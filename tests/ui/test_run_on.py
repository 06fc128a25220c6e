"""Run on: a tree tab chooses the species or fish that run it; the window says what
runs where; Save As names a tree after its new file."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import save_tree

ROOT = Path(__file__).resolve().parents[2]
THESIS = ROOT / "trees" / "community_fish.yaml"  # the default aquarium runs species trees


@pytest.fixture
def studio(make_window, tmp_path: Path):  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.run_on import RunOn

    window = make_window()
    window.open_file(ROOT / "trees" / "community_fish.yaml")
    src = SessionSource.from_files(tree=THESIS, seed=4, fish_count=10)  # for every species
    panel = install(window, src, threaded=False)
    panel.view.pause()  # the test steps the run itself
    window.run_on = RunOn(window, src, panel.view.run_on_source, window.split.header)
    window.run_on.timer.stop()
    leaf = NodeData("probe_wander", "Wander", params={"profile": "roam"})
    path = tmp_path / "probe.yaml"
    save_tree(path, TreeData("probe", NodeData("probe_root", "Sequence", children=[leaf])))
    return window, src, path


def _choose(window, name: str) -> None:  # type: ignore[no-untyped-def]
    menu = window.run_on.menu
    menu.aboutToShow.emit()
    action = next(a for a in menu.actions() if a.objectName() == name)
    action.trigger()


def test_a_tree_that_runs_nowhere_says_so_then_runs_on_the_chosen_species(studio) -> None:  # type: ignore[no-untyped-def]
    window, src, path = studio
    tab = window.open_file(path)
    index = window.tabs.indexOf(tab)
    assert window.tabs.tabText(index).endswith("runs nowhere")
    assert "runs nowhere" in window.tabs.tabToolTip(index)
    assert "runs-nowhere" in window.notices.standing
    species = src.world.species_names()[1]
    _choose(window, f"runOn.{species}")
    assert "runs nowhere" not in window.tabs.tabText(index)
    assert f"runs on {species}" in window.tabs.tabToolTip(index)
    assert "runs-nowhere" not in window.notices.standing
    assert f"<b>probe</b> ← {species}" in window.split.header.text()
    members = np.flatnonzero(src.world.fish.species == 1).tolist()
    assert members and src.session.trees["probe"].fish.tolist() == members
    src.session.step()
    assert [src.session.action_of(f) for f in members] == ["probe_wander"] * len(members)
    others = [f for f in range(src.world.fish.n) if f not in members]
    assert all(src.session.action_of(f) != "probe_wander" for f in others)
    _choose(window, "runOn.release")  # back to the species' own trees
    assert "probe" not in src.session.trees
    assert window.tabs.tabText(index).endswith("runs nowhere")


def test_the_selected_fish_alone(studio) -> None:  # type: ignore[no-untyped-def]
    window, src, path = studio
    window.open_file(path)
    window.select_fish(3)
    _choose(window, "runOn.selected")
    assert src.session.trees["probe"].fish.tolist() == [3]
    assert "fish #3" in window.run_on.describe("probe")


def test_a_tree_that_cannot_run_is_a_notice(studio) -> None:  # type: ignore[no-untyped-def]
    window, src, _path = studio
    window.new_document()  # an empty root: not a valid tree yet
    _choose(window, f"runOn.{src.world.species_names()[0]}")
    assert any("cannot run in the aquarium" in t for t in window.notices.banner_texts())
    assert "untitled" not in src.session.trees


def test_the_default_mapping_comes_from_the_species_files(studio) -> None:  # type: ignore[no-untyped-def]
    window, src, _path = studio
    tab = window.tab()
    tip = window.tabs.tabToolTip(window.tabs.indexOf(tab))
    names = src.world.species_names()
    present = [n for s, n in enumerate(names) if np.any(src.world.fish.species == s)]
    assert f"runs on {', '.join(present)} (10 fish)" in tip
    assert "runs nowhere" not in window.tabs.tabText(window.tabs.indexOf(tab))
    assert window.split.header.text() == "runs: <b>community_fish</b> ← all species"
    assert window.bottom.collapsed  # nothing wrong: the bottom strip stays folded


def test_save_as_names_the_tree_after_the_file_unless_the_designer_named_it(
    window, dialogs, tmp_path: Path
) -> None:  # type: ignore[no-untyped-def]
    tab = window.new_document()
    dialogs.save_path = str(tmp_path / "reef_patrol.yaml")
    assert window.save_as_dialog(tab)
    assert tab.doc.tree.name == "reef_patrol"
    assert "name: reef_patrol" in (tmp_path / "reef_patrol.yaml").read_text(encoding="utf-8")
    named = window.tab(0)  # 'sample', named by its designer (file sample.yaml)...
    named.doc.path = tmp_path / "other.yaml"  # ...saved under another name before
    dialogs.save_path = str(tmp_path / "copy.yaml")
    assert window.save_as_dialog(named)
    assert named.doc.tree.name == "sample"
