"""Command-line edges of issue 15: overflowing options are usage errors (exit 2), a run
is bounded in steps, ``shot`` output problems exit 1 in one line, and an empty
population runs in ``sim`` and ``shot``."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from btstudio.cli.main import main
from btstudio.render.png import decode_png

ROOT = Path(__file__).resolve().parents[2]
COMMUNITY = ROOT / "resources" / "aquariums" / "community.yaml"


def _empty_aquarium(folder: Path) -> Path:
    """The community tank (decoration, rest places) with ``population: []``."""
    text = COMMUNITY.read_text(encoding="utf-8").split("population:")[0]
    path = folder / "empty.yaml"
    path.write_text(text + "population: []\n", encoding="utf-8")
    return path


def _err(capsys: pytest.CaptureFixture[str]) -> list[str]:
    return capsys.readouterr().err.strip().splitlines()


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (
            ["--seconds", "1e308"],
            "btstudio: usage error: --seconds must be a number in [0, 10000000] s, got 1e+308",
        ),
        (
            ["--seconds", "inf"],
            "btstudio: usage error: --seconds must be a number in [0, 10000000] s, got inf",
        ),
        (
            ["--seconds", "nan"],
            "btstudio: usage error: --seconds must be a number in [0, 10000000] s, got nan",
        ),
        (
            ["--seconds", "-1"],
            "btstudio: usage error: --seconds must be a number in [0, 10000000] s, got -1",
        ),
        (
            ["--fish", "10001"],
            "btstudio: usage error: --fish must be a whole number in [0, 10000] fish, got 10001",
        ),
        (
            ["--fish", "9" * 400],
            "btstudio: usage error: --fish must be a whole number in [0, 10000] fish, got a"
            " 400-digit number",
        ),
        (["--fish", "1e30"], "btstudio: usage error: argument --fish: invalid int value: '1e30'"),
        (
            ["--seed", str(2**64)],
            "btstudio: usage error: --seed must be a whole number in [0, 9223372036854775807],"
            " got a 20-digit number",
        ),
    ],
)
def test_overflowing_sim_options_are_usage_errors(
    capsys: pytest.CaptureFixture[str], argv: list[str], message: str
) -> None:
    try:
        code = main(["sim", *argv])
    except SystemExit as exc:  # argparse's own type errors
        code = int(exc.code or 0)
    assert code == 2
    assert _err(capsys) == [message]


def test_a_run_longer_than_the_step_limit_is_a_usage_error(
    capsys: pytest.CaptureFixture[str],
) -> None:
    assert main(["sim", "--seconds", "9000000"]) == 2  # 270 million steps of 1/30 s
    assert _err(capsys) == [
        "btstudio: usage error: --seconds 9e+06 is 270000000 steps of 0.0333333 s; a run is"
        " at most 100000000 steps"
    ]


def test_an_empty_population_runs_in_sim_and_reports_no_fish(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    events = tmp_path / "events.yaml"
    events.write_text(
        "- {time: 0.2, type: drop_food, point: [0.6, 0.45, 0.2]}\n"
        "- {time: 0.3, type: tap, point: [0.3, 0.25, 0.45]}\n",
        encoding="utf-8",
    )
    aquarium = str(_empty_aquarium(tmp_path))
    species = str(ROOT / "species")
    base = ["sim", "--aquarium", aquarium, "--species", species, "--seconds", "1"]
    for extra in ([], ["--events", str(events), "--animate"], ["--steering-only"]):
        assert main([*base, *extra]) == 0, capsys.readouterr().err
        report = json.loads(capsys.readouterr().out)
        assert (report["fish"], report["ticks"], report["nan_count"]) == (0, 30, 0)
        assert report["species"] == {} and report["us_per_fish_tick"] is None


def _shot(*args: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "PYOPENGL_PLATFORM")}
    return subprocess.run(
        [sys.executable, "-m", "btstudio", "shot", *args],
        cwd=ROOT,
        env=env,
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_shot_renders_an_empty_tank(tmp_path: Path) -> None:
    out = tmp_path / "empty.png"
    aquarium = str(_empty_aquarium(tmp_path))
    result = _shot(str(out), "--aquarium", aquarium, "--seconds", "0.3", "--size", "320x180")
    assert result.returncode == 0, result.stderr
    image = decode_png(out.read_bytes())
    assert image.shape == (180, 320, 3) and image.std() > 15  # the tank, sand, decoration


@pytest.mark.parametrize(
    ("name", "message"),
    [
        ("folder.png", "btstudio shot: {out}: is a directory (give a .png file name)"),
        ("missing/x.png", "btstudio shot: {out}: the folder '{parent}' does not exist"),
    ],
)
def test_shot_output_problems_exit_1_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], name: str, message: str
) -> None:
    (tmp_path / "folder.png").mkdir()
    out = tmp_path / name
    assert main(["shot", str(out), "--seconds", "0"]) == 1
    assert _err(capsys) == [message.format(out=out, parent=out.parent)]


def test_one_fish_of_each_species_runs(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    text = COMMUNITY.read_text(encoding="utf-8").split("population:")[0]
    names = sorted(p.stem for p in (ROOT / "species").glob("*.yaml"))
    rows = "".join(f"  - {{species: {name}, count: 1}}\n" for name in names)
    aquarium = tmp_path / "one_each.yaml"
    aquarium.write_text(text + "population:\n" + rows, encoding="utf-8")
    argv = ["sim", "--aquarium", str(aquarium), "--species", str(ROOT / "species")]
    assert main([*argv, "--seconds", "2", "--animate"]) == 0, capsys.readouterr().err
    report = json.loads(capsys.readouterr().out)
    assert report["fish"] == len(names) == 5 and report["nan_count"] == 0
    assert {name: entry["count"] for name, entry in report["species"].items()} == dict.fromkeys(
        names, 1
    )
    assert report["outside_tank"] == 0 and report["leaf_errors"] == 0
