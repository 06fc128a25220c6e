"""The session's Log records and ``btstudio sim --log FILE`` (FORMATS.md §2, §3)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from btstudio.cli.main import main
from btstudio.engine.session import Session
from btstudio.engine.tree_log import SessionLog, SessionLogRecord

TREE = """\
btstudio: tree/1
name: logged
root:
  id: lg
  type: Log
  params: {level: warning, message: roaming}
  children:
    - id: roam
      type: Wander
      params: {profile: roam, min_duration: 0.3, max_duration: 0.3}
"""


def _session(tmp_path: Path) -> Session:
    tree = tmp_path / "logged.yaml"
    tree.write_text(TREE, encoding="utf-8")
    return Session.from_files(tree_path=tree, seed=2, fish_count=6, animate=False)


def test_each_fish_gets_a_record_when_its_status_changes(tmp_path: Path) -> None:
    session = _session(tmp_path)
    dt = session.world.dt
    steps = round(0.3 / dt) + 4
    for _ in range(steps):
        session.step()
    records = session.log.records()
    fish = sorted({r.fish for r in records})
    assert fish == list(range(6))
    for f in fish:
        mine = [r for r in records if r.fish == f]
        # RUNNING on the first tick, SUCCESS when the 0.3 s are up, RUNNING again
        assert [r.status for r in mine][:3] == ["RUNNING", "SUCCESS", "RUNNING"]
        assert mine[0].tick == 1 and mine[0].time == pytest.approx(dt)
        assert mine[1].tick == mine[2].tick - 1
        assert {(r.tree, r.node, r.level, r.message) for r in mine} == {
            ("logged", "lg", "warning", "roaming")
        }
    ticks = [r.tick for r in records]
    assert ticks == sorted(ticks)  # write order
    assert session.log.dropped == 0


def test_the_session_log_is_bounded(tmp_path: Path) -> None:
    session = _session(tmp_path)
    session.log = SessionLog(capacity=4)
    seen: list[SessionLogRecord] = []
    session.log.sinks.append(seen.append)
    session.step()
    assert len(seen) == 6  # sinks see every record
    assert [r.fish for r in session.log.records()] == [2, 3, 4, 5]
    assert session.log.dropped == 2


def test_sim_log_writes_json_lines(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    tree = tmp_path / "logged.yaml"
    tree.write_text(TREE, encoding="utf-8")
    out = tmp_path / "log.jsonl"
    args = ["sim", "--seconds", "1", "--seed", "2", "--fish", "4", "--tree", str(tree)]
    assert main([*args, "--log", str(out)]) == 0
    capsys.readouterr()
    lines = [json.loads(line) for line in out.read_text(encoding="utf-8").splitlines()]
    assert lines, "the Log node wrote records"
    assert all(
        list(line) == ["tick", "time", "fish", "tree", "node", "status", "level", "message"]
        for line in lines
    )
    first = [line for line in lines if line["tick"] == 1]
    assert sorted(line["fish"] for line in first) == [0, 1, 2, 3]
    assert {(line["node"], line["status"], line["level"], line["message"]) for line in first} == {
        ("lg", "RUNNING", "warning", "roaming")
    }
    assert main([*args, "--log", str(tmp_path / "no" / "such" / "dir.jsonl")]) == 1
    assert "cannot write" in capsys.readouterr().err
