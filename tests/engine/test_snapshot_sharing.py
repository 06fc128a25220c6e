"""What makes the time machine's recording cheap changes nothing it restores: a snapshot
taken after an earlier one shares that one's unchanged entries, tuples and equal large
arrays, yet encodes exactly what a fresh capture does (the same hash) and restores the
same state, strictly (``True`` is not ``1``, ``-0.0`` is not ``0.0``); the branch's
memory count follows snapshots as they come and go; the history's force magnitudes are
``np.linalg.norm``'s, bit for bit."""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from btstudio.engine.session import Session
from btstudio.engine.snapshot import Snapshot, capture, restore
from btstudio.engine.state_hash import HASH_SKIP, snapshot_hash, state_hash
from btstudio.engine.tick_history import _magnitudes, take_record
from btstudio.engine.time_machine import Branch, TimeMachine


class Holder:
    """A small root with every kind of value the walk meets."""

    def __init__(self) -> None:
        self.count: Any = 1
        self.weight: Any = 0.0
        self.name = "a"
        self.shape = (3, 4)
        self.small = np.arange(4.0)
        self.large = np.zeros(4096)  # 32 kB: shared when unchanged
        self.child = Child()
        self.items: list[Any] = [1, 2.5, (1, "x")]
        self.table: dict[str, Any] = {"k": 1}


class Child:
    def __init__(self) -> None:
        self.flag: Any = False
        self.value = np.ones(3)


def _distinct_arrays(branch: Branch) -> int:
    seen: dict[int, int] = {}
    for snap in branch.snapshots.values():
        for array in snap.arrays:
            seen[id(array)] = array.nbytes
    return sum(seen.values())


def test_an_unchanged_entry_is_shared_and_a_changed_one_is_not() -> None:
    root = Holder()
    first = capture(root)
    second = capture(root, previous=first)
    assert [e is f for e, f in zip(first.entries, second.entries, strict=True)] == [True] * len(
        first.entries
    )
    large = dict(first.entries[0].items)["large"]
    assert large[0] == "a" and second.arrays[large[1]] is first.arrays[large[1]]  # shared
    small = dict(first.entries[0].items)["small"]
    assert second.arrays[small[1]] is not first.arrays[small[1]]  # small ones: copied
    assert second.new_bytes == sum(a.nbytes for a in second.arrays) - root.large.nbytes
    root.child.flag = True
    third = capture(root, previous=second)
    shared = [e is f for e, f in zip(second.entries, third.entries, strict=True)]
    paths = [e.path for e in third.entries]
    assert dict(zip(paths, shared, strict=True)) == {
        "": True,
        "child": False,
        "items": True,
        "table": True,
    }


def test_equal_but_different_values_are_not_taken_for_each_other() -> None:
    root = Holder()
    snaps: list[Snapshot] = []
    values: list[tuple[Any, Any, Any, Any]] = [
        (1, 0.0, False, 1),
        (True, -0.0, 0, 1.0),  # == the row before, but other types and signs
        (True, math.nan, 0.0, True),
        (True, math.nan, 0.0, True),  # another NaN object each time: never "the same"
    ]
    for count, weight, flag, item in values:
        root.count, root.weight, root.child.flag, root.items[0] = count, weight, flag, item
        root.weight = float(weight)
        snaps.append(capture(root, previous=snaps[-1] if snaps else None))
    for snap, (count, weight, flag, item) in zip(snaps, values, strict=True):
        restore(snap)
        assert type(root.count) is type(count) and root.count == count
        assert math.copysign(1.0, root.weight) == math.copysign(1.0, weight)
        assert math.isnan(root.weight) == math.isnan(weight)
        assert type(root.child.flag) is type(flag) and root.child.flag == flag
        assert type(root.items[0]) is type(item) and root.items[0] == item
        assert snapshot_hash(snap) == snapshot_hash(capture(root))


def test_a_session_snapshot_after_an_earlier_one_is_a_fresh_capture_and_restores_it() -> None:
    s = Session.from_files(seed=3, fish_count=20, animate=True)
    machine = TimeMachine(s, every=10)
    for _ in range(35):
        s.step(debug=True)
    snaps = machine.branch.snapshots
    assert sorted(snaps) == [0, 10, 20, 30]
    hashes = {}
    for tick in (10, 20, 30):
        restore(snaps[tick])
        hashes[tick] = state_hash(s)
        fresh = capture(s)  # no previous: nothing shared
        assert snapshot_hash(fresh) == snapshot_hash(snaps[tick])
        again = capture(s, HASH_SKIP, previous=snaps[tick])
        assert snapshot_hash(again) == hashes[tick]
    shared = sum(e is f for e, f in zip(snaps[20].entries, snaps[30].entries, strict=False))
    assert shared > len(snaps[30].entries) // 2
    machine.seek(20)
    assert state_hash(s) == hashes[20]
    machine.seek(34)
    machine.seek(30)
    assert state_hash(s) == hashes[30]


def test_the_branch_counts_its_distinct_arrays_as_snapshots_come_and_go() -> None:
    s = Session.from_files(seed=3, fish_count=12, animate=False)
    machine = TimeMachine(s, every=5)
    branch = machine.branch
    for _ in range(31):
        s.step()
        assert branch.snapshot_bytes == _distinct_arrays(branch)
    del branch.snapshots[min(branch.snapshots)]
    del branch.snapshots[15]
    assert branch.snapshot_bytes == _distinct_arrays(branch)
    branch.snapshots[15] = capture(s)  # replaced under the same tick
    assert branch.snapshot_bytes == _distinct_arrays(branch)
    machine.budget_bytes = 1
    s.step()
    s.step()
    s.step()
    s.step()
    s.step()  # a new snapshot: the budget trims to two
    assert len(branch.snapshots) == 2
    assert branch.snapshot_bytes == _distinct_arrays(branch)
    fork = machine.fork_now(20)
    assert fork.snapshot_bytes == _distinct_arrays(fork)


def test_the_history_force_magnitudes_are_linalg_norms_bit_for_bit() -> None:
    rng = np.random.default_rng(11)
    for n in (1, 5, 64):
        forces = {
            f"b{i}": rng.normal(size=(n, 3)) * 10.0 ** rng.uniform(-30, 30, size=(n, 1))
            for i in range(7)
        }
        forces["still"] = np.zeros((n, 3))
        got = _magnitudes(forces, n)
        assert list(got) == list(forces)
        for name, force in forces.items():
            want = np.linalg.norm(force, axis=1).astype(np.float32)
            assert got[name].tobytes() == want.tobytes()
    s = Session.from_files(seed=2, fish_count=9, animate=False)
    s.step(debug=True)
    record = take_record(s)
    assert s.last_debug is not None and record.forces
    for name, force in s.last_debug.forces.items():
        want = np.linalg.norm(force, axis=1).astype(np.float32)
        assert record.forces[name].tobytes() == want.tobytes()
    speed = np.linalg.norm(s.world.fish.velocity, axis=1).astype(np.float32)
    assert record.values[3].tobytes() == speed.tobytes()
