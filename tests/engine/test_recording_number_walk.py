"""The number rule over a recording's manifest (issue 15): every numeric field of a real
``recording.yaml`` (seed, dt, ticks, seconds, fish, each event's tick, point, strength
and count, snapshot and focus ticks) gets NaN, ±inf, 1e308, −1, 0 and one past its
documented limit. Each value is refused in one line located at that field, or the
recording loads and replays to its end with every fish finite."""

from __future__ import annotations

import math
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import yaml

from btstudio.engine.recording import MANIFEST, load_recording
from btstudio.engine.replay import Recorder, Replayer, read_sources, session_from_recording
from btstudio.engine.session import Session
from btstudio.engine.user_events import UserEvent
from btstudio.yamlio import LoadError, limits, loads_located

HOSTILE: tuple[float, ...] = (math.nan, math.inf, -math.inf, 1e308, -1, 0)
# the documented limit of each manifest field, by its last key
LIMIT = {
    "seed": limits.SEED,
    "dt": limits.DT,
    "ticks": limits.RUN_TICKS,
    "seconds": limits.RUN_SECONDS,
    "fish": limits.FISH,
    "strength": limits.TAP_STRENGTH,
    "count": limits.DROP,
}


def _leaves(data: Any, path: tuple[Any, ...] = ()) -> list[tuple[Any, ...]]:
    if isinstance(data, dict):
        return [p for k, v in data.items() for p in _leaves(v, (*path, k))]
    if isinstance(data, list):
        return [p for i, v in enumerate(data) for p in _leaves(v, (*path, i))]
    if isinstance(data, int | float) and not isinstance(data, bool):
        return [path]
    return []


def _put(data: Any, path: tuple[Any, ...], value: Any) -> Any:
    if not path:
        return value
    out = data.copy()
    out[path[0]] = _put(data[path[0]], path[1:], value)
    return out


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, dict[str, Any]]:
    """A short recording with a tap, a flakes drop, a snapshot and a focus."""
    session = Session.from_files(fish_count=6, seed=3)
    recorder = Recorder(session, read_sources(), every=4)
    session.pending = [
        UserEvent(2, "tap", (0.3, 0.25, 0.2), 1.5),
        UserEvent(3, "drop_food", (0.6, 0.45, 0.2), 1.0, 3, "flakes"),
    ]
    for _ in range(6):
        recorder.step()
    rec = recorder.recording(seconds=0.2)
    rec.focus_tick, rec.focus_note = 5, "here"
    path = tmp_path_factory.mktemp("rec") / "ok.btrec"
    rec.save(path)
    with zipfile.ZipFile(path) as z:
        manifest = yaml.safe_load(z.read(MANIFEST))
    return path, manifest


def _with_manifest(src: Path, dst: Path, text: str) -> Path:
    with zipfile.ZipFile(src) as old, zipfile.ZipFile(dst, "w") as new:
        for info in old.infolist():
            new.writestr(info, text.encode() if info.filename == MANIFEST else old.read(info))
    return dst


def test_the_recording_has_a_number_in_every_field_kind(
    recorded: tuple[Path, dict[str, Any]],
) -> None:
    _, manifest = recorded
    kinds = {p[-1] if isinstance(p[-1], str) else p[-2] for p in _leaves(manifest)}
    assert kinds == {"version", "seed", "dt", "ticks", "seconds", "fish", "tick", "point"} | {
        "strength",
        "count",
    }


def test_every_manifest_number_is_refused_located_or_replays_finite(
    recorded: tuple[Path, dict[str, Any]], tmp_path: Path
) -> None:
    src, manifest = recorded
    unlocated: list[str] = []
    replayed = 0
    for where in _leaves(manifest):
        item = LIMIT.get(where[-1]) if isinstance(where[-1], str) else None
        values = list(HOSTILE)
        if item is not None:
            values.append(int(item.high) + 1 if item.whole else item.high * 2 + 1)
        for value in values:
            text = yaml.safe_dump(_put(manifest, where, value), sort_keys=False)
            bad = _with_manifest(src, tmp_path / "walk.btrec", text)
            try:
                rec = load_recording(bad)
            except LoadError as exc:
                lines = exc.lines()
                doc = loads_located(text, "x")
                places = {doc.where(where[:n]) for n in range(1, len(where) + 1)}
                first = exc.problems[0]
                # fewer 'ticks' than the events' ticks: refused at the event, naming 'ticks'
                bound = where == ("ticks",) and "('ticks')" in first.message and first.line > 0
                if len(lines) != 1 or not ((first.line, first.column) in places or bound):
                    unlocated.append(f"{where} = {value}: {lines}")
                continue
            assert value in (-1, 0), f"{where} = {value} was accepted"
            session = session_from_recording(rec, str(bad))
            replayer = Replayer(session, rec, str(bad))
            for _ in range(rec.ticks):
                replayer.step()
            assert np.isfinite(session.world.fish.position).all(), (where, value)
            replayed += 1
    assert unlocated == [], "\n".join(unlocated)
    assert replayed > 0  # e.g. seed 0, an event at tick 0, a point at x = 0 (clamped)
