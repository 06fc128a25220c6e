"""``btstudio sim``: the report fields, determinism, scaling, errors."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from btstudio.cli.main import main

FIELDS = [
    "aquarium",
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
]
TIMING = ("wall_s", "ticks_per_s", "us_per_fish_tick")


def _run(capsys, *args: str) -> dict:
    assert main(["sim", *args]) == 0
    return json.loads(capsys.readouterr().out)


@pytest.mark.parametrize("mode", [[], ["--steering-only"]], ids=["trees", "steering-only"])
def test_report_fields_and_same_seed_same_report(capsys, tmp_path: Path, mode) -> None:
    out = tmp_path / "r.json"
    a = _run(capsys, *mode, "--seconds", "2", "--seed", "3", "--fish", "12", "--json", str(out))
    assert set(FIELDS) <= set(a)
    assert a["ticks"] == 60 and a["fish"] == 12 and a["seed"] == 3
    assert a["nan_count"] == 0 and a["outside_tank"] == 0 and a["obstacle_penetrations"] == 0
    assert sum(s["count"] for s in a["species"].values()) == 12
    for s in a["species"].values():
        assert {"count", "polarization", "nnd_body_lengths", "depth_band_share"} <= set(s)
    assert json.loads(out.read_text()) == a
    b = _run(capsys, *mode, "--seconds", "2", "--seed", "3", "--fish", "12")
    c = _run(capsys, *mode, "--seconds", "2", "--seed", "4", "--fish", "12")
    strip = lambda r: {k: v for k, v in r.items() if k not in TIMING}  # noqa: E731
    assert strip(a) == strip(b)
    assert strip(a) != strip(c)


def test_bad_aquarium_is_a_located_one_line_error(capsys, tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text("btstudio: aquarium/1\nname: x\ntank: {width: 1, height: 1}\n")
    assert main(["sim", "--steering-only", "--aquarium", str(bad), "--seconds", "1"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [f"{bad}:3:7: 'tank' is missing required key 'depth'"]


@pytest.mark.parametrize(
    "args", [["--seconds", "-1"], ["--seconds", "inf"], ["--seconds", "nan"], ["--fish", "-2"]]
)
def test_bad_numbers_are_usage_errors(capsys, args: list[str]) -> None:
    assert main(["sim", *args]) == 2
    assert "usage error" in capsys.readouterr().err
