"""Session snapshots and state hashes: rewind / step back / step forward round trips,
hot reloads and user events inside the rewound range, forks, file payloads."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.engine.session import Session
from btstudio.engine.snapshot import capture, restore
from btstudio.engine.snapshot_file import SnapshotError, read_payload, restore_payload, to_payload
from btstudio.engine.state_hash import state_hash


def _session(animate: bool = True, fish: int = 24) -> Session:
    return Session.from_files(seed=5, fish_count=fish, animate=animate)


def _edited(session: Session) -> object:
    data = session.trees["schooling_fish"].data.clone()
    wander = data.find("wander")
    assert wander is not None
    wander.children = wander.children[:1]
    return data


def test_same_inputs_hash_the_same_and_one_bit_changes_it() -> None:
    a, b = _session(), _session()
    for s in (a, b):
        for _ in range(20):
            s.step()
    assert state_hash(a) == state_hash(b)
    assert len(state_hash(a)) == 64
    b.world.fish.position[3, 1] = np.nextafter(b.world.fish.position[3, 1], 1.0)
    assert state_hash(a) != state_hash(b)
    b.world.fish.position[3, 1] = a.world.fish.position[3, 1]
    assert state_hash(a) == state_hash(b)
    b.world.rng.random()  # the generator's state is part of the world
    assert state_hash(a) != state_hash(b)


def test_a_per_step_cache_built_or_not_hashes_the_same() -> None:
    """Perception's nearest-mates table is built only when a leaf asks for many fish at
    once: whether it was built this step is not state (issue 10's few-fish path)."""
    session = _session(animate=False, fish=120)
    for _ in range(3):
        session.step()
    perception = session.fish_world.perception
    perception._all = None
    before = state_hash(session)
    perception.nearest_mates_all(4)
    assert perception._all is not None
    assert state_hash(session) == before


def test_rewind_then_step_forward_again_is_bit_identical() -> None:
    s = _session()
    for _ in range(15):
        s.step()
    snap = capture(s)
    at_snap = state_hash(s)
    hashes = []
    for i in range(25):
        if i == 5:
            s.drop_food([0.5, 0.4, 0.3])
        if i == 9:
            s.tap_glass([0.3, 0.25, 0.45], strength=1.5)
        s.step()
        hashes.append(state_hash(s))
    restore(snap)
    assert s.tick == 15 and state_hash(s) == at_snap
    assert len(s.events) == 0  # the events after the snapshot are undone too
    for i in range(25):
        if i == 5:
            s.drop_food([0.5, 0.4, 0.3])
        if i == 9:
            s.tap_glass([0.3, 0.25, 0.45], strength=1.5)
        s.step()
        assert state_hash(s) == hashes[i], f"drift at step {i}"


def test_step_back_one_tick_and_forward_again() -> None:
    s = _session()
    snaps = []
    for _ in range(10):
        snaps.append((capture(s), state_hash(s)))
        s.step()
    final = state_hash(s)
    snap, h = snaps[-1]  # one tick back
    restore(snap)
    assert s.tick == 9 and state_hash(s) == h
    s.step()
    assert state_hash(s) == final
    pose = s.pose_of_species(0)
    assert pose is not None and np.isfinite(pose.joints).all()


def test_rewind_across_a_hot_reload_brings_back_the_old_tree() -> None:
    s = _session(animate=False)
    for _ in range(10):
        s.step()
    snap = capture(s)
    old_tree = s.trees["schooling_fish"].tree
    s.reload_tree(_edited(s))  # type: ignore[arg-type]
    assert s.trees["schooling_fish"].tree is not old_tree
    for _ in range(10):
        s.step()
    after_edit = state_hash(s)
    restore(snap)
    assert s.trees["schooling_fish"].tree is old_tree and s.reloads == []
    # replaying the same edit at the same tick gives the same run
    s.reload_tree(_edited(s))  # type: ignore[arg-type]
    for _ in range(10):
        s.step()
    assert state_hash(s) == after_edit


def test_a_fork_after_an_edit_keeps_the_old_branch() -> None:
    s = _session(animate=False)
    for _ in range(10):
        s.step()
    fork_point = capture(s)
    for _ in range(10):
        s.step()
    old_end, old_hash = capture(s), state_hash(s)
    restore(fork_point)
    s.reload_tree(_edited(s))  # type: ignore[arg-type]
    for _ in range(10):
        s.step()
    new_hash = state_hash(s)
    assert new_hash != old_hash
    restore(old_end)  # the old branch is still there, untouched
    assert state_hash(s) == old_hash and s.reloads == []


def test_snapshots_share_unchanged_arrays_with_the_previous_one() -> None:
    s = _session()
    s.step()
    first = capture(s)
    s.step()
    second = capture(s, previous=first)
    assert 0 < second.new_bytes < first.new_bytes
    shared = {id(a) for a in first.arrays} & {id(a) for a in second.arrays}
    assert shared  # constant arrays (spring matrices, species tables) are not copied again
    restore(first)
    assert s.tick == 1


def test_payload_round_trip_into_a_fresh_session() -> None:
    s = _session()
    s.drop_food([0.5, 0.4, 0.3])
    s.tap_glass([0.3, 0.25, 0.45])
    for _ in range(12):
        s.step()
    payload = to_payload(capture(s))
    fresh = _session()
    assert restore_payload(payload, fresh) == 12
    assert state_hash(fresh) == state_hash(s)
    for _ in range(8):
        s.step()
        fresh.step()
    assert state_hash(fresh) == state_hash(s)


def test_payload_refuses_inconsistent_arrays_and_pickles() -> None:
    s = _session(animate=False)
    s.step()
    index, arrays = read_payload(to_payload(capture(s)))
    position = next(
        item[1][1]
        for entry in index["entries"]
        if entry[0] == "world.fish"
        for item in entry[3]
        if item[0] == "position"
    )
    arrays[position] = arrays[position][:3]

    import io
    import json

    out = io.BytesIO()
    named = {f"a{i}": a for i, a in enumerate(arrays)}
    named["index"] = np.frombuffer(json.dumps(index).encode(), dtype=np.uint8)
    np.savez(out, **named)  # type: ignore[arg-type]
    with pytest.raises(SnapshotError, match=r"'world.fish.position' has 3 rows, this world 24"):
        restore_payload(out.getvalue(), _session(animate=False))
    pickled = io.BytesIO()
    np.savez(pickled, index=np.frombuffer(b"{}", dtype=np.uint8), a0=np.array([{}], dtype=object))
    with pytest.raises(SnapshotError, match="cannot be read"):
        read_payload(pickled.getvalue())
