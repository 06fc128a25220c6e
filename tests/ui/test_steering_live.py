"""The steering table's live column: the selected fish's force per row this step, and
the rows the combiner's budget cut off greyed."""

from __future__ import annotations

from pathlib import Path
from types import SimpleNamespace

import numpy as np
from PySide6.QtCore import Qt

from btstudio.steering.debug import StepDebug
from btstudio.steering.profile import BehaviourEntry, SteeringProfile
from btstudio.ui.steering_live import LiveFeed, LiveRow, SteeringLive, steering_live
from btstudio.ui.steering_table import COLUMNS

ROOT = Path(__file__).resolve().parents[2]
THESIS = ROOT / "trees" / "community_fish.yaml"  # the default aquarium runs species trees


def _fake_session() -> SimpleNamespace:
    profile = SteeringProfile(
        "tree/roam",
        (
            BehaviourEntry.of("containment", weight=2.0),
            BehaviourEntry.of("seek", weight=1.5),
            BehaviourEntry.of("wander", weight=1.0),
        ),
    )
    record = StepDebug.empty(2)
    record.profile[:] = 0
    record.record_force("containment", np.array([1]), np.array([[0.3, 0.4, 0.0]]))
    record.record_force("seek", np.array([1]), np.array([[0.0, 0.0, 2.0]]))
    record.computed["wander"] = np.zeros(2, dtype=bool)  # budget spent before wander
    record.forces["wander"] = np.zeros((2, 3))
    session = SimpleNamespace(
        last_debug=record,
        world=SimpleNamespace(fish=SimpleNamespace(n=2)),
        steering=SimpleNamespace(profiles=[profile]),
        tick=7,
    )
    session.steering_debug = lambda: session.last_debug  # Session.steering_debug
    return session


def test_live_rows_are_the_weighted_forces_and_the_rows_cut_off() -> None:
    live = steering_live(_fake_session(), 1)
    assert live is not None and live.profile == "roam" and live.tick == 7
    assert live.rows == (
        LiveRow("containment", 1.0, False),  # |(0.3, 0.4, 0)| * 2
        LiveRow("seek", 3.0, False),
        LiveRow("wander", 0.0, True),
    )
    assert steering_live(_fake_session(), 5) is None


def test_per_slot_records_are_used_when_the_step_has_them() -> None:
    session = _fake_session()
    session.last_debug.row_force = np.array([[np.nan] * 3, [0.5, 0.25, np.nan]])
    session.last_debug.row_cut = np.array([[False] * 3, [False, True, True]])
    live = steering_live(session, 1)
    assert live is not None
    assert [(r.force, r.cut) for r in live.rows] == [(0.5, False), (0.25, True), (0.0, True)]


def test_the_table_shows_the_selected_fishs_forces_and_greys_cut_rows(window) -> None:  # type: ignore[no-untyped-def]
    tab = window.tab()
    editor = window.steering
    window.show_panel("steering")
    editor.new_profile("roam")
    for name in ("seek", "wander"):
        editor.add_behaviour(name)
    order = editor.model.order()
    rows = tuple(LiveRow(name, float(k + 1), name == "wander") for k, name in enumerate(order))
    editor.show_profile(tab.doc.profile_names()[0])
    editor.set_live(SteeringLive(3, 40, "roam", rows))
    assert editor.current == "roam"  # follows the fish's profile
    model, now = editor.model, COLUMNS.index("now")
    shown = [model.index(r, now).data() for r in range(model.rowCount())]
    assert shown == [("cut" if n == "wander" else f"{k + 1:g} N") for k, n in enumerate(order)]
    wander = order.index("wander")
    grey = model.index(wander, COLUMNS.index("behaviour")).data(Qt.ItemDataRole.ForegroundRole)
    assert grey is not None and grey.name() == "#6b7280"
    assert model.index(0, 1).data(Qt.ItemDataRole.ForegroundRole) is None
    assert "fish #3" in editor.live_label.text()
    editor.set_live(None)
    assert model.index(0, now).data() == ""


def test_the_feed_follows_the_selected_fish_of_the_live_session(make_window) -> None:  # type: ignore[no-untyped-def]
    from btstudio.ui.aquarium.panel import install
    from btstudio.ui.aquarium.session_source import SessionSource

    window = make_window()
    window.open_file(ROOT / "trees" / "community_fish.yaml")
    src = SessionSource.from_files(tree=THESIS, seed=4, fish_count=6)  # for every species
    panel = install(window, src, threaded=False)
    panel.view.pause()
    src.run(0.5)
    shown: list[SteeringLive | None] = []
    feed = LiveFeed(window, src, lambda call: call(), shown.append, lambda: True)
    feed.timer.stop()
    panel.view.select(2)
    feed.poll()
    feed.poll()
    live = shown[-1]
    assert live is not None and live.fish == 2 and live.tick == src.session.tick
    expected = steering_live(src.session, 2)
    assert expected is not None and live.rows == expected.rows
    assert any(not r.cut and r.force > 0 for r in live.rows)  # something steers the fish
