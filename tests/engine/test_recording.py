"""Recordings: ``sim --record`` -> ``replay`` reports, ``--until`` hashes, hot reloads and
events replayed exactly, snapshots in the file, hostile files refused in one located line."""

from __future__ import annotations

import io
import json
import zipfile
from pathlib import Path

import pytest

from btstudio.cli.main import main
from btstudio.doc.tree_save import dump_tree
from btstudio.engine.recording import load_recording
from btstudio.engine.replay import Recorder, Replayer, read_sources, session_from_recording
from btstudio.engine.session import Session
from btstudio.engine.state_hash import state_hash
from btstudio.yamlio import LoadError

TIMING = ("wall_s", "ticks_per_s", "us_per_fish_tick")
EVENTS = """\
- {time: 0.5, type: drop_food, point: [0.6, 0.45, 0.2]}
- {time: 1.0, type: tap, point: [0.3, 0.25, 0.45], strength: 1.5}
"""


def _run(capsys: pytest.CaptureFixture[str], *args: str) -> dict:
    assert main(list(args)) == 0
    report = json.loads(capsys.readouterr().out)
    for key in TIMING:
        report.pop(key)
    return report


def test_record_then_replay_prints_the_same_report(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    events = tmp_path / "events.yaml"
    events.write_text(EVENTS)
    rec = tmp_path / "run.btrec"
    common = ("--seconds", "2", "--fish", "20", "--events", str(events), "--animate")
    recorded = _run(capsys, "sim", *common, "--record", str(rec))
    assert recorded["events"] == 2 and len(recorded["state_hash"]) == 64
    assert _run(capsys, "replay", str(rec)) == recorded
    assert _run(capsys, "sim", *common) == recorded  # recording does not change the run
    loaded = load_recording(rec)
    assert loaded.ticks == recorded["ticks"] and loaded.state_hash == recorded["state_hash"]
    assert sorted(loaded.snapshots) == [60]


def test_replay_until_hashes_like_a_fresh_sim_stopped_there(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    events = tmp_path / "events.yaml"
    events.write_text(EVENTS)
    rec = tmp_path / "run.btrec"
    _run(
        capsys,
        "sim",
        "--seconds",
        "2",
        "--fish",
        "15",
        "--events",
        str(events),
        "--record",
        str(rec),
    )
    until = _run(capsys, "replay", str(rec), "--until", "1.2")
    fresh = _run(capsys, "sim", "--seconds", "1.2", "--fish", "15", "--events", str(events))
    assert until["state_hash"] == fresh["state_hash"]
    assert until == fresh
    full = _run(capsys, "replay", str(rec))
    assert full["state_hash"] != until["state_hash"]


def test_hot_reloads_and_live_events_in_a_recording_replay_exactly(tmp_path: Path) -> None:
    session = Session.from_files(seed=9, fish_count=16)
    recorder = Recorder(session, read_sources(), every=10)
    for _ in range(12):
        recorder.step()
    session.drop_food([0.4, 0.4, 0.3])
    for _ in range(5):
        recorder.step()
    edited = session.trees["schooling_fish"].data.clone()
    wander = edited.find("wander")
    assert wander is not None
    wander.children = wander.children[:1]
    session.reload_tree(edited)
    for _ in range(9):
        recorder.step()
    session.tap_glass([0.3, 0.25, 0.45])
    for _ in range(6):
        recorder.step()
    end_hash = state_hash(session)
    path = tmp_path / "live.btrec"
    recorder.recording().save(path)
    rec = load_recording(path)
    assert [(r.tick, r.tree) for r in rec.reloads] == [(17, "schooling_fish")]
    assert [(e.tick, e.type) for e in rec.events] == [(12, "drop_food"), (26, "tap")]
    assert rec.reloads[0].text == dump_tree(edited)
    replay = session_from_recording(rec, str(path))
    replayer = Replayer(replay, rec, str(path))
    for _ in range(rec.ticks):
        replayer.step()
    assert state_hash(replay) == end_hash == rec.state_hash
    # a file snapshot after the reload restores into a fresh session given the edited tree
    fresh = session_from_recording(rec)
    fresh_replayer = Replayer(fresh, rec)
    assert fresh_replayer.restore_payload(rec.snapshots[20]) == 20
    assert (
        fresh.trees["schooling_fish"].tree.by_id.keys()
        == replay.trees["schooling_fish"].tree.by_id.keys()
    )
    for _ in range(rec.ticks - 20):
        fresh_replayer.step()
    assert state_hash(fresh) == end_hash


def _valid(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> Path:
    rec = tmp_path / "ok.btrec"
    _run(capsys, "sim", "--seconds", "0.2", "--fish", "5", "--record", str(rec))
    return rec


def _rewrite(src: Path, dst: Path, manifest: str | None = None, drop: str = "") -> Path:
    with zipfile.ZipFile(src) as old, zipfile.ZipFile(dst, "w") as new:
        for info in old.infolist():
            if info.filename == drop:
                continue
            data = old.read(info)
            if info.filename == "recording.yaml" and manifest is not None:
                data = manifest.encode()
            new.writestr(info, data)
    return dst


def _manifest(src: Path) -> str:
    with zipfile.ZipFile(src) as z:
        return z.read("recording.yaml").decode()


@pytest.mark.parametrize(
    ("edit", "expected"),
    [
        (("version: 1", "version: 7"), r"!recording.yaml:2:10: unsupported recording version 7"),
        (
            ("ticks: 6", "ticks: 99999999999"),
            r"!recording.yaml:\d+:8: 'ticks' must be a whole number in \[0, 100000000\] steps,"
            " got 99999999999$",
        ),
        (("seed: 7", "seed: !!python/object:os.system x"), r"!recording.yaml:\d+:\d+: .*tag"),
        (
            ("dt: 0.0333333333", "dt: .nan"),
            r"!recording.yaml:4:5: 'dt' must be a number in \[0.0001, 1\] s, got nan$",
        ),
        (
            ("tree: null", "tree: trees/../../etc/passwd"),
            r"!recording.yaml:\d+:\d+: 'tree' must be one of",
        ),
        (("format: btstudio-recording", "format: zip"), r"!recording.yaml:1:9: not a recording"),
    ],
)
def test_hostile_manifests_are_refused_in_one_located_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], edit: tuple[str, str], expected: str
) -> None:
    src = _valid(tmp_path, capsys)
    text = _manifest(src)
    assert edit[0] in text
    bad = _rewrite(src, tmp_path / "bad.btrec", text.replace(edit[0], edit[1], 1))
    assert main(["replay", str(bad)]) == 1
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "Traceback" not in err
    assert err.startswith(str(bad))
    import re

    assert re.search(expected, err), err


def test_truncated_and_incomplete_recordings_are_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = _valid(tmp_path, capsys)
    truncated = tmp_path / "cut.btrec"
    truncated.write_bytes(src.read_bytes()[:-200])
    assert main(["replay", str(truncated)]) == 1
    err = capsys.readouterr().err
    assert err.startswith(f"{truncated}:0:0: not a recording") and err.count("\n") == 1
    missing = _rewrite(src, tmp_path / "missing.btrec", drop="trees/community_fish.yaml")
    assert main(["replay", str(missing)]) == 1
    assert capsys.readouterr().err == (
        f"{missing}!trees/community_fish.yaml:0:0: member is missing from the archive\n"
    )
    text = _manifest(src).replace("events: []", "events:\n" + "- {tick: 1}\n" * 3)
    bad = _rewrite(src, tmp_path / "events.btrec", text)
    assert main(["replay", str(bad)]) == 1
    assert "!recording.yaml:" in capsys.readouterr().err


def test_a_broken_tree_text_inside_a_recording_is_located_in_the_archive(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    src = _valid(tmp_path, capsys)
    bad = tmp_path / "tree.btrec"
    with zipfile.ZipFile(src) as old, zipfile.ZipFile(bad, "w") as new:
        for info in old.infolist():
            data = old.read(info)
            if info.filename == "trees/community_fish.yaml":
                data = b"name: community_fish\nroot: [\n"
            new.writestr(info, data)
    with pytest.raises(LoadError) as caught:
        session_from_recording(load_recording(bad), str(bad))
    assert str(caught.value).startswith(f"{bad}!trees/community_fish.yaml:")
    assert main(["replay", str(bad)]) == 1
    assert capsys.readouterr().err.startswith(f"{bad}!trees/community_fish.yaml:")


def test_not_a_zip_and_nan_in_a_snapshot_index(tmp_path: Path) -> None:
    junk = tmp_path / "junk.btrec"
    junk.write_text("hello")
    with pytest.raises(LoadError, match=r"junk.btrec:0:0: not a recording"):
        load_recording(junk)
    import numpy as np

    from btstudio.engine.snapshot_file import SnapshotError, read_payload

    out = io.BytesIO()
    np.savez(out, index=np.frombuffer(b'{"entries": [], "tick": NaN}', dtype=np.uint8))
    with pytest.raises(SnapshotError, match="NaN, which JSON does not allow"):
        read_payload(out.getvalue())


def test_a_flakes_drop_replays_as_flakes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    events = tmp_path / "events.yaml"
    events.write_text(
        "- {time: 0.3, type: drop_food, point: [0.6, 0.45, 0.2], count: 4, kind: flakes}\n"
    )
    rec = tmp_path / "flakes.btrec"
    recorded = _run(capsys, "sim", "--seconds", "1", "--events", str(events), "--record", str(rec))
    assert "kind: flakes" in _manifest(rec)
    (event,) = load_recording(rec).events
    assert (event.kind, event.count) == ("flakes", 4)
    assert _run(capsys, "replay", str(rec)) == recorded


def test_a_replay_that_diverges_says_so_and_exits_1(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    events = tmp_path / "events.yaml"
    events.write_text("- {time: 0.3, type: drop_food, point: [0.6, 0.45, 0.2], count: 4}\n")
    rec = tmp_path / "run.btrec"
    recorded = _run(capsys, "sim", "--seconds", "1", "--events", str(events), "--record", str(rec))
    text = _manifest(rec)
    assert "count: 4" in text
    bad = _rewrite(rec, tmp_path / "edited.btrec", text.replace("count: 4", "count: 9", 1))
    assert main(["replay", str(bad)]) == 1
    out, err = capsys.readouterr()
    replayed = json.loads(out)
    assert replayed["state_hash"] != recorded["state_hash"]
    assert err == (
        f"{bad}: the replay diverged from the recording: tick 30 ends in state"
        f" {replayed['state_hash'][:12]}, recorded {recorded['state_hash'][:12]}\n"
    )
