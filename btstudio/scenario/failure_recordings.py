"""``btstudio test --record-failures DIR``: a recording of every failing scenario run.

Each failing (scenario, seed) is run again through a
:class:`~btstudio.engine.replay.Recorder`, and saved as ``DIR/<scenario>-seed<N>.btrec``
with its ``focus`` at the earliest failure tick, so ``btstudio studio --recording F``
opens at the moment it failed. The recording carries the inputs as the scenario ran
them: the aquarium text with the scenario's population, start hour and start needs
written in, and the species texts with the scenario's tree choices — so it replays to
the failing value without the scenario file.
"""

from __future__ import annotations

import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from btstudio.doc.tree_file import load_tree
from btstudio.engine.node_types import make_registry
from btstudio.engine.recording import SourceFile
from btstudio.engine.replay import Recorder, read_sources
from btstudio.scenario.results import ExpectationVerdict, ScenarioError
from btstudio.scenario.run import build_session
from btstudio.scenario.scenario_file import Scenario
from btstudio.sim.aquarium import Aquarium


def aquarium_text(original: str, aquarium: Aquarium) -> str:
    """The aquarium file's text with the scenario's population and clock written in."""
    data: dict[str, Any] = yaml.safe_load(original)
    data["population"] = [
        {"species": p.species, "count": p.count, **({"start": dict(p.start)} if p.start else {})}
        for p in aquarium.population
    ]
    clock = dict(data.get("clock") or {})
    clock["day_length"] = aquarium.clock.day_length
    clock["start_hour"] = aquarium.clock.start_hour
    data["clock"] = clock
    return yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)


def scenario_sources(
    scenario: Scenario,
) -> tuple[SourceFile, list[SourceFile], list[SourceFile], str | None]:
    """The texts a recording of ``scenario`` needs (see the module docstring)."""
    aquarium, species, trees, _ = read_sources(scenario.aquarium_path, scenario.species_dir)
    aquarium = SourceFile(aquarium.member, aquarium_text(aquarium.text, scenario.aquarium))
    if not scenario.tree_files:
        return aquarium, species, trees, None
    registry = make_registry()
    names = {member.member for member in trees}
    tree_of: dict[str, str] = {}
    for species_name, path in scenario.tree_files.items():
        tree_of[species_name] = load_tree(path, registry).name
        member = f"trees/{Path(path).name}"
        if member not in names:
            trees.append(SourceFile(member, Path(path).read_text(encoding="utf-8")))
            names.add(member)
    rewritten = []
    for source in species:
        data = yaml.safe_load(source.text)
        if isinstance(data, dict) and data.get("name") in tree_of:
            data["tree"] = tree_of[data["name"]]
            text = yaml.safe_dump(data, sort_keys=False, default_flow_style=None, width=100)
            source = SourceFile(source.member, text)
        rewritten.append(source)
    return aquarium, rewritten, trees, None


def record_run(scenario: Scenario, seed: int, path: Path, focus_tick: int, note: str) -> Path:
    """Run ``scenario`` on ``seed`` through a recorder and save it at ``path``."""
    session = build_session(scenario, seed)
    recorder = Recorder(session, scenario_sources(scenario))
    for _ in range(int(round(scenario.seconds / session.world.dt))):
        recorder.step()
    recording = recorder.recording(seconds=scenario.seconds)
    recording.focus_tick = min(focus_tick, recording.ticks)
    recording.focus_note = note
    recording.save(path)
    return path


def recording_name(scenario: Scenario, seed: int) -> str:
    """``<scenario name>-seed<N>.btrec`` with the name made file-safe."""
    return f"{re.sub(r'[^A-Za-z0-9_.-]+', '_', scenario.name)}-seed{seed}.btrec"


def record_failures(
    groups: Sequence[tuple[Scenario, list[ExpectationVerdict], list[ScenarioError]]],
    folder: Path,
) -> dict[tuple[str, int], Path]:
    """One recording per failing (scenario, seed), focused on its earliest failure;
    by (scenario source, seed)."""
    folder.mkdir(parents=True, exist_ok=True)
    written: dict[tuple[str, int], Path] = {}
    for scenario, verdicts, _ in groups:
        failing: dict[int, tuple[int, str]] = {}
        for v in verdicts:
            for seed in v.failed_seeds:
                tick = v.failure_ticks.get(seed) or 0
                note = f"{v.line()} (seed {seed}: {v.values.get(seed)})"
                if seed not in failing or tick < failing[seed][0]:
                    failing[seed] = (tick, note)
        for seed, (tick, note) in sorted(failing.items()):
            path = folder / recording_name(scenario, seed)
            written[(scenario.source, seed)] = record_run(scenario, seed, path, tick, note)
    return written
