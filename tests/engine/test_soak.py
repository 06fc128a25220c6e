"""Issue 15: a five-minute soak of the default aquarium stays physical (``make soak``
runs the hour-long and the 500-fish versions), and the largest tap pushes nobody
through glass or decoration."""

from __future__ import annotations

import math

from btstudio.engine.loading import load_session_inputs
from btstudio.engine.session import Session
from btstudio.engine.sim_report import run_session_report
from btstudio.engine.soak import MAX_CORNER_S, SoakRun, soak_problems, soak_report
from btstudio.engine.user_events import UserEvent
from btstudio.yamlio.limits import TAP_STRENGTH


def test_five_minutes_of_the_default_aquarium_stay_physical() -> None:
    report = soak_report(SoakRun("5 min", 300.0, 35))
    assert report["nan_count"] == report["outside_tank"] == 0
    assert report["obstacle_penetrations"] == 0
    assert report["max_corner_stuck_s"] <= MAX_CORNER_S  # seed 7: 0 s (no fish gets into one)
    assert soak_problems(report) == []
    assert soak_problems({**report, "max_corner_stuck_s": 3.5}) == [
        "max_corner_stuck_s = 3.5 (must be <= 3)"
    ]


def test_taps_of_the_largest_strength_push_no_fish_through_glass_or_decoration() -> None:
    aquarium, species, trees, _ = load_session_inputs()
    dt = aquarium.dt
    points = [(0.3, 0.1, 0.45), (1.19, 0.2, 0.3), (0.6, 0.05, 0.45), (0.01, 0.3, 0.1)]
    events = [
        UserEvent(int(round((1.0 + 1.5 * k) / dt)), "tap", p, strength=TAP_STRENGTH.high)
        for k, p in enumerate(points * 2)
    ]
    session = Session(aquarium, species, trees, animate=False, events=events)
    report = run_session_report(session, 14.0)
    assert report["events"] == len(events)
    assert sum(sp["flee_events"] for sp in report["species"].values()) > 20
    assert report["outside_tank"] == report["obstacle_penetrations"] == 0
    assert report["nan_count"] == 0


def test_tap_glass_refuses_a_strength_outside_its_documented_range() -> None:
    aquarium, species, trees, _ = load_session_inputs()
    session = Session(aquarium, species, trees, animate=False)
    point = (0.3, 0.2, 0.45)
    for bad, shown in (
        (TAP_STRENGTH.high * 1.5, "15"),
        (0.0, "0"),
        (-1.0, "-1"),
        (math.nan, "nan"),
    ):
        assert session.tap_glass(point, bad) == (
            f"tap strength must be a number in (0, 10], got {shown}"
        )
    assert session.events == [] and session.fish_world.threats.taps == []
    assert session.tap_glass(point, TAP_STRENGTH.high) is None
    assert len(session.events) == 1 and session.events[0].strength == TAP_STRENGTH.high
