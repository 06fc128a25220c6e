"""Issue 15: the two radar methods give the same run - the same report, the same hash."""

from __future__ import annotations

import json

import pytest

from btstudio.cli.main import main

TIMING = ("wall_s", "ticks_per_s", "us_per_fish_tick")


def test_grid_and_kdtree_radars_give_the_same_report(capsys: pytest.CaptureFixture[str]) -> None:
    reports = []
    for method in ("kdtree", "grid"):
        assert main(["sim", "--seconds", "4", "--fish", "60", "--radar", method]) == 0
        report = json.loads(capsys.readouterr().out)
        for key in TIMING:
            report.pop(key)
        reports.append(report)
    assert reports[0]["species"]["neon_tetra"]["polarization"] is not None
    assert reports[0] == reports[1]
