"""Demo scripts: located errors, the director's exact ticks and clock, the tour's report."""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

from btstudio.engine.session import Session
from btstudio.project_files import DEFAULT_AQUARIUM
from btstudio.scenario.demo_run import DemoDirector, run_demo, shows
from btstudio.scenario.demo_script import DEFAULT_DEMO, load_demo
from btstudio.yamlio import LoadError


def _script(tmp_path: Path, body: str) -> Path:
    path = tmp_path / "demo.yaml"
    head = f"btstudio: demo/1\nname: small\naquarium: {DEFAULT_AQUARIUM}\n"
    path.write_text(head + textwrap.dedent(body))
    return path


SMALL = """\
behaviours:
  flee: [flee]
  eat: [feed]
chapters:
  - title: First - a drop at 0.5 s
    hour: 10
    seconds: 1
    follow: neon_tetra
    events:
      - {time: 0.5, type: drop_food, point: [0.6, 0.48, 0.2], count: 3}
  - title: Second - the clock runs from 22 to 2
    hour: 22
    to_hour: 2
    seconds: 2
    shows: [flee]
    events:
      - {time: 1, type: tap, point: [0.6, 0.25, 0.45], strength: 2}
"""


def test_every_problem_of_a_demo_script_is_located(tmp_path: Path) -> None:
    path = _script(
        tmp_path,
        """\
        behaviours:
          eat: feed
        chapters:
          - title: one
            hour: 25
            seconds: 2
            follow: shark
            shows: [eat, dance]
            overlays: [radar, xray]
            colour: red
            events:
              - {time: 3, type: tap, point: [0.6, 0.25, 0.45]}
        """,
    )
    with pytest.raises(LoadError) as info:
        load_demo(path)
    lines = info.value.lines()
    name = str(path)
    expected = [
        f"{name}:5:8: behaviour 'eat' must list the tree node ids that show it",
        f"{name}:13:5: unknown key 'colour' in a chapter (expected: events, follow, hour,"
        " overlays, seconds, shows, title, to_hour)",
        f"{name}:8:11: 'hour' must be <= 24, got 25",
        f"{name}:10:13: 'follow' must be one of bristlenose_pleco, dwarf_gourami,"
        " kuhli_loach, neon_tetra, ram_cichlid, got 'shark'",
        f"{name}:11:13: 'shows': 'eat' is not a behaviour of 'behaviours' ()",
        f"{name}:11:18: 'shows': 'dance' is not a behaviour of 'behaviours' ()",
    ]
    for line in expected:
        assert line in lines, (line, lines)
    assert f"{name}:15:16: event at 3 s is after the chapter's end (2 s)" in lines, lines
    xray = f"{name}:12:23: 'overlays': 'xray' is not an overlay ("
    assert any(line.startswith(xray) for line in lines), lines


def test_the_director_applies_events_on_their_tick_and_runs_the_clock(tmp_path: Path) -> None:
    script = load_demo(_script(tmp_path, SMALL))
    session = Session.from_files(DEFAULT_AQUARIUM, seed=3, fish_count=10)
    for _ in range(7):  # the demo starts wherever the run is
        session.step()
    director = DemoDirector(script, session)
    hours: list[float] = []
    announced: list[str] = []
    for _ in range(director.ticks):
        if director.before_step(session):
            announced.append(director.announcement())
        hours.append(session.world.clock.hour)
        session.step()
    director.before_step(session)
    assert director.done and director.announcement() == "Demo 'small' finished"
    assert announced == [
        "Demo 1/2: First - a drop at 0.5 s",
        "Demo 2/2: Second - the clock runs from 22 to 2",
    ]
    dt = session.world.dt
    assert [(e.type, e.tick) for e in session.events] == [
        ("drop_food", 7 + 15),  # 0.5 s into the first chapter
        ("tap", 7 + 30 + 30),  # 1 s into the second
    ]
    first = int(round(1 / dt))
    assert hours[0] == pytest.approx(10.0) and hours[first - 1] == pytest.approx(10.0)
    assert hours[first] == pytest.approx(22.0)
    # the fast clock: four hours over the 60 ticks of the second chapter, through midnight
    assert hours[first + 30] == pytest.approx(0.0, abs=1e-6) or hours[first + 30] == (
        pytest.approx(24.0)
    )
    assert hours[-1] == pytest.approx((22.0 + 4.0 * 59 / 60) % 24.0)


def test_species_qualified_ids_count_only_for_that_species() -> None:
    nodes = {"neon_tetra": {"wander", "feed"}, "bristlenose_pleco": {"rest"}}
    assert shows(nodes, ["feed"])
    assert shows(nodes, ["bristlenose_pleco:rest"])
    assert not shows(nodes, ["bristlenose_pleco:wander"])
    assert not shows(nodes, ["flee"])


def test_the_small_demo_report_says_what_each_chapter_showed(tmp_path: Path) -> None:
    script = load_demo(_script(tmp_path, SMALL))
    session = Session.from_files(DEFAULT_AQUARIUM, seed=3, fish_count=10)
    report = run_demo(script, session, 3)
    assert [c["title"] for c in report["chapters"]] == [c.title for c in script.chapters]
    assert [c["seconds"] for c in report["chapters"]] == [pytest.approx(1.0), pytest.approx(2.0)]
    assert report["events"] == 2 and report["fish"] == 10
    second = report["chapters"][1]
    assert second["to_hour"] == 2.0 and second["hour"] == 22.0
    assert "flee" in second["behaviours"] and second["missing"] == []
    assert report["behaviours"]["flee"]["chapters"] == [2]
    for chapter in report["chapters"]:
        for entry in chapter["species"].values():  # seconds per fish sum to the chapter's
            assert sum(entry["branch_seconds"].values()) == pytest.approx(
                chapter["seconds"], abs=0.02
            )
    assert report["chapters"][0]["followed_fish"] in np.flatnonzero(
        session.world.fish.species == session.world.species_names().index("neon_tetra")
    )


def test_the_shipped_tour_shows_every_behaviour_it_promises() -> None:
    script = load_demo(DEFAULT_DEMO)
    assert 90 <= script.seconds <= 150  # "the first two minutes"
    session = Session.from_files(script.aquarium_path, seed=0)
    report = run_demo(script, session, 0)
    kinds = [e.kind for e in session.events if e.type == "drop_food"]
    assert kinds == ["flakes", "pellets"]  # the feeding chapter drops both food kinds
    in_trees = {n.id for slot in session.trees.values() for n in slot.tree.nodes}
    present = {
        b for b, ids in script.behaviours.items() if any(i.split(":")[-1] in in_trees for i in ids)
    }
    assert {"school", "feed", "flee", "fight", "rest", "night_out", "courtship"} <= present
    assert set(report["not_seen"]).isdisjoint(present), report["behaviours"]
    for chapter in report["chapters"]:
        missing = set(chapter["missing"]) & present
        assert not missing, (chapter["title"], chapter["behaviours"])
