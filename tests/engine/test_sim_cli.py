"""``btstudio sim`` with trees and events: report fields, determinism, located errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from btstudio.cli.main import main
from btstudio.engine.user_events import load_events
from btstudio.yamlio import LoadError

BASE_FIELDS = {
    "seed",
    "seconds",
    "ticks",
    "dt",
    "fish",
    "wall_s",
    "ticks_per_s",
    "us_per_fish_tick",
    "nan_count",
    "outside_tank",
    "obstacle_penetrations",
    "max_corner_stuck_s",
    "species",
}
SPECIES_FIELDS = {
    "count",
    "polarization",
    "nnd_body_lengths",
    "depth_band_share",
    "branches",
    "food_eaten",
    "flee_events",
    "chases",
}
TIMING = ("wall_s", "ticks_per_s", "us_per_fish_tick")


def _sim(capsys: pytest.CaptureFixture[str], *args: str) -> dict:
    assert main(["sim", *args]) == 0
    return json.loads(capsys.readouterr().out)


def test_sim_runs_the_trees_and_reports_branches_and_counts(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    events = tmp_path / "events.yaml"
    events.write_text(
        "- {time: 0.5, type: drop_food, point: [0.6, 0.4, 0.22], count: 6}\n"
        "- {time: 1.0, type: tap, point: [0.35, 0.3, 0.45], strength: 1.5}\n",
        encoding="utf-8",
    )
    args = ("--seconds", "3", "--seed", "4", "--fish", "20", "--events", str(events))
    report = _sim(capsys, *args)
    assert set(report) >= BASE_FIELDS
    assert report["events"] == 2 and report["nan_count"] == 0
    for entry in report["species"].values():
        assert set(entry) >= SPECIES_FIELDS
        assert abs(sum(entry["branches"].values()) - 1.0) < 1e-3
    assert sum(e["flee_events"] for e in report["species"].values()) >= 3
    assert any(e["branches"].get("flee", 0) > 0 for e in report["species"].values())
    again = _sim(capsys, *args)
    for key in TIMING:
        report.pop(key), again.pop(key)
    assert again == report


def test_sim_with_a_bad_events_file_prints_located_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text('[{"time": 1, "type": "tap", "point": [0, 0]}]', encoding="utf-8")
    assert main(["sim", "--seconds", "1", "--events", str(bad)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"{bad}:1:38: event 'point' must be [x, y, z] in metres"]


def test_events_files_are_read_in_time_order_with_ticks(tmp_path: Path) -> None:
    path = tmp_path / "e.yaml"
    path.write_text(
        "- {time: 2.0, type: tap, point: [0.1, 0.2, 0.45]}\n"
        "- {time: 0.25, type: drop_food, point: [0.5, 0.4, 0.2], count: 3}\n",
        encoding="utf-8",
    )
    events = load_events(path, dt=0.1)
    assert [(e.tick, e.type, e.count) for e in events] == [(3, "drop_food", 3), (20, "tap", 5)]
    path.write_text("- {time: 1, type: feed, point: [0, 0, 0]}\n", encoding="utf-8")
    with pytest.raises(LoadError) as err:
        load_events(path, dt=0.1)
    assert str(err.value.problems[0]).endswith(
        "1:19: event type must be one of drop_food, tap, got 'feed'"
    )


def test_a_tree_whose_root_is_a_leaf_is_its_own_one_branch(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    tree = tmp_path / "idle.yaml"
    tree.write_text(
        "btstudio: tree/1\nname: idle\n"
        "root: {id: idle, type: Mock, params: {statuses: [RUNNING]}}\n",
        encoding="utf-8",
    )
    report = _sim(capsys, "--seconds", "0.5", "--fish", "10", "--tree", str(tree))
    assert {name: e["branches"] for name, e in report["species"].items() if e["count"]} == {
        name: {"idle": 1.0} for name, e in report["species"].items() if e["count"]
    }
