"""``btstudio test`` and ``btstudio sweep`` from the command line: lines, exit codes,
JUnit XML valid against the format's schema, the sweep's CSV and plots."""

from __future__ import annotations

import csv
from pathlib import Path

import pytest
from scenario_helpers import ONLY_TETRAS, write_scenario

from btstudio.cli.main import main

DATA = Path(__file__).resolve().parents[1] / "data"
BODY = f"""fish: {ONLY_TETRAS}
seconds: 2
seeds: [0, 1]
events:
  - {{time: 0.5, type: tap, point: [0.6, 0.3, 0.45], strength: 2}}
expect:
  - {{name: they flee, species: neon_tetra, metric: flee_events, at_least: 1, after_event: tap,
     within: 1}}
  - {{name: impossible, species: neon_tetra, metric: food_eaten, at_least: 100}}
"""


def test_lines_exit_code_and_junit(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = write_scenario(tmp_path, BODY, "flight.yaml")
    junit = tmp_path / "report.xml"
    code = main(["test", str(path), "--workers", "1", "--junit", str(junit)])
    out = capsys.readouterr().out.splitlines()
    assert code == 1
    assert out[0].startswith("PASS flight [they flee]: neon_tetra flee_events >= 1 (within 1 s")
    assert out[0].endswith("2/2 seeds")
    assert out[1] == (
        "FAIL flight [impossible]: neon_tetra food_eaten >= 100 (whole run): "
        "worst 0 (seed 0), 0/2 seeds"
    )
    assert out[2] == "1 passed, 1 failed (1 scenarios, 2 runs)"
    xmlschema = pytest.importorskip("xmlschema")
    schema = xmlschema.XMLSchema(str(DATA / "junit.xsd"))
    schema.validate(str(junit))
    doc = schema.to_dict(str(junit))
    suite = doc["testsuite"][0]
    assert (suite["@name"], suite["@tests"], suite["@failures"]) == ("flight", 2, 1)
    failed = [c for c in suite["testcase"] if "failure" in c]
    assert [c["@name"] for c in failed] == ["impossible"]
    assert failed[0]["failure"][0]["$"] == "seed 0: 0.0, seed 1: 0.0"


def test_all_passing_exits_zero_and_seeds_override(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    body = BODY.split("  - {name: impossible")[0]
    path = write_scenario(tmp_path, body, "ok.yaml")
    assert main(["test", str(tmp_path), "--seeds", "3", "--workers", "1"]) == 0
    out = capsys.readouterr().out.splitlines()
    assert out[0].endswith("3/3 seeds") and out[-1] == "1 passed, 0 failed (1 scenarios, 3 runs)"
    assert path.exists()


@pytest.mark.parametrize(
    ("args", "message", "code"),
    [
        (["--seeds", "0"], "btstudio: usage error: --seeds must be 1 .. 10000", 2),
        (["--workers", "0"], "btstudio: usage error: --workers must be 1 .. 256", 2),
        (
            ["--workers", "2", "--scheduler", "tcp://127.0.0.1:1"],
            "btstudio: usage error: give --workers or --scheduler, not both",
            2,
        ),
    ],
)
def test_usage_errors(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str, code: int
) -> None:
    path = write_scenario(tmp_path, BODY)
    assert main(["test", str(path), *args]) == code
    assert capsys.readouterr().err.strip() == message


def test_a_broken_scenario_or_path_is_one_located_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_scenario(tmp_path, "expect:\n  - {all: true, metric: nope, equals: 0}\n")
    assert main(["test", str(path)]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and err[0].startswith(f"{path}:4:25: 'metric' must be one of")
    assert main(["test", str(tmp_path / "none.yaml")]) == 1
    assert (
        capsys.readouterr().err.strip()
        == f"btstudio test: '{tmp_path / 'none.yaml'}' does not exist"
    )


def test_sweep_writes_csv_plots_and_the_best_setting(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    pytest.importorskip("matplotlib")
    path = write_scenario(tmp_path, BODY.replace("seeds: [0, 1]", "seeds: [3]"), "sw.yaml")
    out_dir = tmp_path / "out"
    code = main(
        [
            "sweep",
            str(path),
            "--vary",
            "species.neon_tetra.max_speed=0.08:0.2:2",
            "--workers",
            "1",
            "--out",
            str(out_dir),
        ]
    )
    assert code == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[0].startswith(
        "best for neon_tetra flee_events >= 1 (within 1 s after each tap): "
        "species.neon_tetra.max_speed="
    )
    rows = list(csv.DictReader((out_dir / "sw-sweep.csv").open(encoding="utf-8")))
    assert [float(r["species.neon_tetra.max_speed"]) for r in rows] == [0.08, 0.2]
    assert {
        "seed",
        "they flee",
        "they flee.held",
        "impossible",
        "polarization.neon_tetra",
        "share_in_branch[flee].neon_tetra",
        "outside_tank.all",
    } <= set(rows[0])
    assert rows[0]["polarization.neon_tetra"] != rows[1]["polarization.neon_tetra"]
    png = out_dir / "sw-they_flee.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and png.stat().st_size > 5000
    assert (out_dir / "sw-impossible.png").exists()


def test_sweep_refuses_unknown_parameters(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = write_scenario(tmp_path, BODY)
    assert main(["sweep", str(path), "--vary", "species.neon_tetra.wings=1:2:2"]) == 1
    assert capsys.readouterr().err.strip() == (
        "btstudio sweep: 'species.neon_tetra.wings': species files have no field 'wings'"
    )
    assert main(["sweep", str(path), "--vary", "steering.school.cohesion=1:2"]) == 2
    assert "must read KEY=LO:HI:STEPS" in capsys.readouterr().err


def test_record_failures_writes_a_recording_that_replays_to_the_failing_value(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from btstudio.engine.recording import load_recording
    from btstudio.engine.replay import Replayer, session_from_recording
    from btstudio.scenario.evaluate import evaluate
    from btstudio.scenario.probe import Probe
    from btstudio.scenario.scenario_file import load_scenario

    body = f"""fish: {ONLY_TETRAS}
seconds: 2
seeds: [1]
needs: {{neon_tetra: {{hunger: 0.7}}}}
start_hour: 23
events:
  - {{time: 0.5, type: tap, point: [0.6, 0.3, 0.45], strength: 2}}
expect:
  - {{species: neon_tetra, metric: flee_events, at_least: 1}}
  - {{name: low flee share, species: neon_tetra, metric: share_in_branch, branch: flee,
     at_most: 0}}
"""
    path = write_scenario(tmp_path, body, "rec.yaml")
    folder = tmp_path / "failures"
    assert main(["test", str(path), "--workers", "1", "--record-failures", str(folder)]) == 1
    out = capsys.readouterr().out.splitlines()
    failed = [line for line in out if line.startswith("FAIL")]
    assert len(failed) == 1 and "low flee share" in failed[0]
    recorded = folder / "rec-seed1.btrec"
    assert out[-1] == f"recording of a failing run: {recorded}"
    rec = load_recording(recorded)
    assert rec.focus_tick == 60 and "low flee share" in rec.focus_note  # end of the 2 s window
    session = session_from_recording(rec, str(recorded))
    assert session.aquarium.clock.start_hour == 23
    assert float(session.fish_world.needs.hunger.min()) == 0.7
    replayer = Replayer(session, rec, str(recorded))
    probe = Probe(session)
    for _ in range(rec.ticks):
        replayer.step()
        probe.sample()
    scenario = load_scenario(path)
    value = evaluate(scenario.expectations[1], probe.series())
    worst = failed[0].split("worst ")[1].split(" (seed")[0]
    assert value is not None and f"{value:g}" == worst


def test_validate_and_the_json_schema_know_scenario_files(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    import json

    import jsonschema
    import yaml

    from btstudio.scenario.shipped import SCENARIOS_DIR

    assert main(["validate", str(SCENARIOS_DIR)]) == 0
    bad = write_scenario(tmp_path, "expect:\n  - {all: true, metric: nope, equals: 0}\n")
    assert main(["validate", str(bad)]) == 1
    assert capsys.readouterr().out.startswith(f"{bad}:4:25: 'metric' must be one of")
    assert main(["schema", "--scenario"]) == 0
    schema = json.loads(capsys.readouterr().out)
    for path in sorted(SCENARIOS_DIR.glob("*.yaml")):
        jsonschema.validate(yaml.safe_load(path.read_text(encoding="utf-8")), schema)
    with pytest.raises(jsonschema.ValidationError):
        jsonschema.validate(yaml.safe_load(bad.read_text(encoding="utf-8")), schema)
