"""Help ▸ Demo: the script's chapters announced above the aquarium, its events on their
ticks, the view following the chapter's fish with the chapter's overlays."""

from __future__ import annotations

from pathlib import Path

from PySide6.QtGui import QAction

from btstudio.project_files import DEFAULT_AQUARIUM

SCRIPT = f"""\
btstudio: demo/1
name: studio
aquarium: {DEFAULT_AQUARIUM}
behaviours:
  flee: [flee]
chapters:
  - title: Food for the tetras
    hour: 10
    seconds: 0.5
    follow: neon_tetra
    overlays: [target, velocity]
    events:
      - {{time: 0.2, type: drop_food, point: [0.6, 0.48, 0.2], count: 4}}
  - title: Night for the plecos
    hour: 23
    seconds: 0.5
    follow: bristlenose_pleco
    overlays: [feelers]
"""


def test_the_demo_plays_in_the_studio_aquarium(make_window, tmp_path: Path) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource
    from btstudio.ui.demo_player import start_demo

    script = tmp_path / "studio.yaml"
    script.write_text(SCRIPT)
    window = make_window()
    source = SessionSource.from_files(seed=5, fish_count=12)
    panel = install(window, source, threaded=False)
    view = panel.view
    player = start_demo(window, str(script))
    assert player is not None and player.playing
    view.pause()  # the test steps the run itself
    view.loop.flush()  # the director attaches between two steps
    assert panel.announcement.isVisible()
    start = source.tick
    species = source.world.species_names()
    for _ in range(15):
        source.step()
    player.poll()
    assert panel.announcement.text() == "Demo 1/2: Food for the tetras"
    assert view.selection().enabled == frozenset({"target", "velocity"})
    assert view.selected is not None
    assert species[int(source.world.fish.species[view.selected])] == "neon_tetra"
    assert [(e.type, e.tick) for e in source.events] == [("drop_food", start + 6)]
    for _ in range(15):
        source.step()
    player.poll()
    assert panel.announcement.text() == "Demo 2/2: Night for the plecos"
    assert species[int(source.world.fish.species[view.selected])] == "bristlenose_pleco"
    assert view.selection().enabled == frozenset({"feelers"})
    assert abs(source.hour - 23.0) < 0.05
    for _ in range(15):
        source.step()
    player.poll()
    assert not player.playing
    assert panel.announcement.text() == "Demo 'studio' finished"
    assert view.selection().enabled == frozenset()  # the overlays the user had before
    view.loop.flush()
    assert source.before_step is None  # stepping on is a plain run again
    # the Help menu has the entry that plays the shipped tour
    demo = [a for a in window.findChildren(QAction) if a.objectName() == "demo"]
    assert len(demo) == 1 and "Demo" in demo[0].text()
