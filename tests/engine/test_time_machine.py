"""The time machine: always-on recording, seek/step back with hash round trips, branch
replay with its events and reloads, forks that keep the old branch, bounded memory."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from btstudio.engine.session import Session
from btstudio.engine.session_debugger import SessionDebugger
from btstudio.engine.state_hash import state_hash
from btstudio.engine.tick_history import SERIES
from btstudio.engine.time_machine import TimeMachine


def _session(fish: int = 16) -> Session:
    return Session.from_files(seed=4, fish_count=fish, animate=True)


def _edit(session: Session) -> object:
    data = session.trees["schooling_fish"].data.clone()
    wander = data.find("wander")
    assert wander is not None
    wander.children = wander.children[:1]
    return data


def _run_with_inputs(s: Session, ticks: int, edit_at: int | None = None) -> list[str]:
    hashes = []
    for _ in range(ticks):
        if s.tick == 7:
            s.drop_food([0.5, 0.4, 0.3])
        if s.tick == 13:
            s.tap_glass([0.3, 0.25, 0.45], strength=1.5)
        s.step()
        if edit_at is not None and s.tick == edit_at:  # an edit right after a step ends
            s.reload_tree(_edit(s))  # type: ignore[arg-type]
        hashes.append(state_hash(s))
    return hashes


def test_seek_back_and_forward_reproduce_every_tick() -> None:
    s = _session()
    machine = TimeMachine(s, every=10)
    hashes = _run_with_inputs(s, 40, edit_at=18)
    assert machine.branch.head == 40 and sorted(machine.branch.snapshots) == [0, 10, 20, 30, 40]
    for target in (25, 5, 17, 19, 40, 1):
        steps = machine.seek(target)
        assert s.tick == target and steps < 10
        assert state_hash(s) == hashes[target - 1], f"tick {target}"
    # replay from a rewound tick runs the recorded branch: events and the edit come back
    machine.seek(3)
    for tick in range(4, 41):
        s.step()
        assert state_hash(s) == hashes[tick - 1], f"replayed tick {tick}"
    assert len(machine.branches) == 1 and len(s.events) == 2 and len(s.reloads) == 1


def test_step_back_then_forward_is_a_round_trip() -> None:
    s = _session()
    machine = TimeMachine(s, every=10)
    hashes = _run_with_inputs(s, 23)
    machine.step_back()
    assert s.tick == 22 and state_hash(s) == hashes[21]
    machine.step_back()
    assert s.tick == 21 and state_hash(s) == hashes[20]
    s.step()
    s.step()
    assert state_hash(s) == hashes[22]


def test_an_edit_while_rewound_forks_and_the_old_branch_stays() -> None:
    s = _session()
    machine = TimeMachine(s, every=10)
    old_hashes = _run_with_inputs(s, 30)
    old = machine.branch
    machine.seek(15)
    s.reload_tree(_edit(s))  # type: ignore[arg-type]
    machine.sync()
    assert machine.branch is not old and machine.branch.start == 15
    assert [b.head for b in machine.branches] == [30, 15]
    for _ in range(10):
        s.step()
    assert state_hash(s) != old_hashes[24]
    new = machine.branch
    machine.switch(old)
    assert s.tick == 30 and state_hash(s) == old_hashes[29]
    machine.seek(12)
    assert state_hash(s) == old_hashes[11]
    machine.switch(new)
    assert s.tick == 25 and len(s.reloads) == 1
    machine.discard(old)
    assert machine.branches == [new]


def test_a_user_event_while_rewound_forks_too() -> None:
    s = _session()
    machine = TimeMachine(s, every=10)
    _run_with_inputs(s, 20)
    machine.seek(9)
    s.drop_food([0.2, 0.3, 0.2])
    s.step()
    assert len(machine.branches) == 2 and machine.branch.start == 9
    assert [e.tick for e in machine.branch.events] == [7, 9]  # the tap at 13 is not here


def test_history_records_what_the_engine_holds() -> None:
    s = _session()
    machine = TimeMachine(s, every=10)
    for _ in range(12):
        s.step(debug=True)
    record = machine.branch.history.get(12)
    assert record is not None
    np.testing.assert_array_equal(
        record.values[SERIES.index("hunger")], s.fish_world.needs.hunger.astype(np.float32)
    )
    np.testing.assert_array_equal(
        record.statuses["schooling_fish"], s.trees["schooling_fish"].runner.last_summary.node_status
    )
    assert record.forces and all(f.shape == (16,) for f in record.forces.values())
    ticks, speed = machine.branch.history.series("speed", 3)
    assert ticks.tolist() == list(range(13)) and np.isfinite(speed[1:]).all()


def test_memory_budget_drops_the_oldest_snapshots() -> None:
    s = _session()
    machine = TimeMachine(s, every=5, budget_bytes=1)
    for _ in range(30):
        s.step()
    assert len(machine.branch.snapshots) == 2 and machine.branch.first == 25
    assert machine.branch.history.ticks()[0] == 25
    machine.seek(0)
    assert s.tick == 25


def test_step_back_one_node_event_with_the_debugger() -> None:
    s = _session()
    machine = TimeMachine(s, every=10)
    debugger = SessionDebugger.attach(s)
    for _ in range(12):
        s.step()
    debugger.pause()
    debugger.step_node()
    debugger.step_node()
    debugger.step_node()
    third = debugger.location
    debugger.step_node()
    assert debugger.in_step and debugger.location != third
    machine.step_back_event()
    assert debugger.in_step and debugger.location == third and s.tick == 12
    machine.step_back_event()
    machine.step_back_event()
    first_event = debugger.location
    assert first_event is not None and debugger.in_step
    machine.step_back_event()  # back from the first event: the step's start
    assert s.tick == 12 and not debugger.in_step
    machine.step_back_event()  # and from there: the last event of the previous step
    assert s.tick == 11 and debugger.in_step and debugger.location != first_event


def test_log_records_are_kept_once_per_tick_and_a_fork_forgets_the_old_future(
    tmp_path: object,
) -> None:
    from btstudio.doc.tree_data import NodeData

    thesis = Path(__file__).resolve().parents[2] / "trees" / "community_fish.yaml"
    s = Session.from_files(seed=4, fish_count=4, animate=True, tree_path=thesis)  # all fish
    data = s.trees["community_fish"].data.clone()
    data.root.children[0] = NodeData(
        "flee_log",
        "Log",
        params={"when": "tick", "level": "info"},
        children=[data.root.children[0]],
    )
    s.reload_tree(data)
    machine = TimeMachine(s, every=5)
    for _ in range(10):
        s.step()
    rows = list(machine.log.entries)
    assert len(rows) == 40 and [r.tick for r in rows[::4]] == list(range(1, 11))
    assert {r.fish for r in rows} == {0, 1, 2, 3} and {r.node for r in rows} == {"flee_log"}
    machine.seek(3)
    s.step()
    s.step()  # ticks 4 and 5 again: not logged twice
    assert len(machine.log.entries) == 40
    s.drop_food([0.4, 0.4, 0.3])
    machine.sync()  # an event while rewound: a fork at tick 5
    assert machine.branch.start == 5 and max(r.tick for r in machine.log.entries) == 5
    s.step()
    assert max(r.tick for r in machine.log.entries) == 6 and len(machine.log.entries) == 24


def test_an_opened_recording_seeks_from_its_file_snapshots(tmp_path: object) -> None:
    from pathlib import Path

    from btstudio.engine.recording import load_recording
    from btstudio.engine.replay import Recorder, read_sources

    s = Session.from_files(seed=2, fish_count=10)
    recorder = Recorder(s, read_sources(), every=20)
    hashes = {}
    for _ in range(50):
        if s.tick == 17:
            s.drop_food([0.5, 0.4, 0.3])
        if s.tick == 31:
            s.reload_tree(_edit(s))  # type: ignore[arg-type]
        recorder.step()
        hashes[s.tick] = state_hash(s)
    path = Path(str(tmp_path)) / "run.btrec"
    recorder.recording().save(path)
    machine = TimeMachine.of_recording(load_recording(path), str(path), every=1000)
    assert machine.branch.head == 50 and sorted(machine.branch.files) == [20, 40]
    for tick in (45, 23, 41, 8, 50, 33):
        steps = machine.seek(tick)
        assert steps < 20, tick
        assert state_hash(machine.session) == hashes[tick], tick
    assert len(machine.branches) == 1
