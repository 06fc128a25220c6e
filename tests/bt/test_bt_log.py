"""The ``Log`` decorator (FORMATS.md §2) and its records in ``btstudio trace`` (§3).

Each test checks the whole trace record of every tick, ``log`` key included: present
only on ticks where a Log node wrote, records in write order, ``message`` "" if unset.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from bt_support import M, N, build, make_registry

from btstudio.bt import RunLog, TreeRunner
from btstudio.bt.run_log import LogRecord
from btstudio.bt.trace import trace_records
from btstudio.doc.tree_data import NodeData

R, S, F, E = "RUNNING", "SUCCESS", "FAILED", "ERROR"


def _trace(root: NodeData, ticks: int) -> list[dict[str, Any]]:
    return list(trace_records(root, make_registry(), ticks))


def _rec(node: str, status: str, level: str = "info", message: str = "") -> dict[str, str]:
    return {"node": node, "status": status, "level": level, "message": message}


def test_when_change_writes_the_first_time_and_on_every_change() -> None:
    root = N("lg", "Log", M("a", R, R, S, S, F, by="tick"), message="swimming")
    assert _trace(root, 5) == [
        {
            "tick": 1,
            "time": 0.1,
            "status": R,
            "visited": [["lg", R], ["a", R]],
            "aborted": [],
            "log": [_rec("lg", R, message="swimming")],
        },
        {"tick": 2, "time": 0.2, "status": R, "visited": [["lg", R], ["a", R]], "aborted": []},
        {
            "tick": 3,
            "time": 0.3,
            "status": S,
            "visited": [["lg", S], ["a", S]],
            "aborted": [],
            "log": [_rec("lg", S, message="swimming")],
        },
        {"tick": 4, "time": 0.4, "status": S, "visited": [["lg", S], ["a", S]], "aborted": []},
        {
            "tick": 5,
            "time": 0.5,
            "status": F,
            "visited": [["lg", F], ["a", F]],
            "aborted": [],
            "log": [_rec("lg", F, message="swimming")],
        },
    ]


def test_when_tick_writes_every_time_with_its_level() -> None:
    root = N("lg", "Log", M("a", R, S), level="warning", when="tick")
    records = _trace(root, 3)
    assert [r["log"] for r in records] == [
        [_rec("lg", R, "warning")],
        [_rec("lg", S, "warning")],
        [_rec("lg", R, "warning")],  # the Mock (by run) starts again
    ]


def test_nested_logs_write_in_order_and_an_abort_does_not_reset_change() -> None:
    # outer log around a reevaluating selector: the guard g interrupts the inner
    # branch at tick 3 (aborting it); when the branch runs again at tick 4 its child
    # returns RUNNING as the last time it was ticked, so inner writes nothing
    root = N(
        "outer",
        "Log",
        N(
            "p",
            "PrioritySelector",
            M("g", F, F, S, F, by="tick"),
            N("inner", "Log", M("b", R), level="debug", message="b runs"),
        ),
        when="tick",
    )
    got = _trace(root, 4)
    assert got[0] == {
        "tick": 1,
        "time": 0.1,
        "status": R,
        "visited": [["outer", R], ["p", R], ["g", F], ["inner", R], ["b", R]],
        "aborted": [],
        "log": [_rec("inner", R, "debug", "b runs"), _rec("outer", R)],
    }
    assert got[1]["log"] == [_rec("outer", R)]
    assert got[2] == {
        "tick": 3,
        "time": 0.3,
        "status": S,
        "visited": [["outer", S], ["p", S], ["g", S]],
        "aborted": ["b", "inner"],
        "log": [_rec("outer", S)],
    }
    assert got[3] == {
        "tick": 4,
        "time": 0.4,
        "status": R,
        "visited": [["outer", R], ["p", R], ["g", F], ["inner", R], ["b", R]],
        "aborted": [],
        "log": [_rec("outer", R)],
    }


def test_change_is_per_agent() -> None:
    root = N("lg", "Log", M("a", R, S, F, by="tick"))
    runner = TreeRunner(build(root), 3)
    runner.tick(0.1, agents=[0, 1])
    runner.tick(0.1, agents=[0, 2])
    runner.tick(0.1, agents=[1, 2])
    got = [(r.tick, r.agent, r.status) for r in runner.drain_log()]
    # agent 0: R then S; agent 1: R, then S (its tick 2); agent 2: R, then S
    assert got == [(1, 0, R), (1, 1, R), (2, 0, S), (2, 2, R), (3, 1, S), (3, 2, S)]
    assert runner.drain_log() == []
    record = LogRecord(1, 0.1, 0, "lg", R, "info", "")
    assert record.to_dict() == _rec("lg", R)


def test_error_is_logged_and_passes_through() -> None:
    root = N("lg", "Log", M("a", E))
    assert _trace(root, 1)[0]["log"] == [_rec("lg", E)]
    assert _trace(root, 1)[0]["status"] == E


def test_the_run_log_is_bounded_and_counts_what_it_dropped() -> None:
    log = RunLog(capacity=3)
    for tick in range(1, 6):
        log.write(LogRecord(tick, tick / 10, 0, "lg", R, "info", ""))
    assert len(log) == 3 and log.dropped == 2
    assert [r.tick for r in log.drain()] == [3, 4, 5]
    assert len(log) == 0 and log.dropped == 2
    with pytest.raises(ValueError):
        RunLog(capacity=0)
    runner = TreeRunner(build(N("lg", "Log", M("a", R), when="tick")), 1)
    runner.ctx.log = RunLog(capacity=5)
    for _ in range(8):
        runner.tick(0.1)
    assert runner.log.dropped == 3
    assert [r.tick for r in runner.drain_log()] == [4, 5, 6, 7, 8]


def test_log_parameters_are_checked() -> None:
    from btstudio.bt import BuildError

    with pytest.raises(BuildError) as err:
        build(N("lg", "Log", M("a", R), when="sometimes"))
    assert str(err.value) == "node 'lg': 'when' must be one of change, tick, got 'sometimes'"
    with pytest.raises(BuildError) as err:
        build(N("lg", "Log", M("a", R), message=3))
    assert str(err.value) == "node 'lg': 'message' must be a text, got 3"


def test_btstudio_trace_prints_the_log_key(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from btstudio.cli.main import main

    path = tmp_path / "t.yaml"
    path.write_text(
        "btstudio: tree/1\nname: t\nroot:\n  id: lg\n  type: Log\n"
        "  children:\n    - {id: a, type: Mock, params: {statuses: [RUNNING, SUCCESS]}}\n",
        encoding="utf-8",
    )
    assert main(["trace", str(path), "--ticks", "3"]) == 0
    assert capsys.readouterr().out.splitlines() == [
        '{"tick": 1, "time": 0.1, "status": "RUNNING", "visited": [["lg", "RUNNING"], '
        '["a", "RUNNING"]], "aborted": [], "log": [{"node": "lg", "status": "RUNNING", '
        '"level": "info", "message": ""}]}',
        '{"tick": 2, "time": 0.2, "status": "SUCCESS", "visited": [["lg", "SUCCESS"], '
        '["a", "SUCCESS"]], "aborted": [], "log": [{"node": "lg", "status": "SUCCESS", '
        '"level": "info", "message": ""}]}',
        '{"tick": 3, "time": 0.3, "status": "RUNNING", "visited": [["lg", "RUNNING"], '
        '["a", "RUNNING"]], "aborted": [], "log": [{"node": "lg", "status": "RUNNING", '
        '"level": "info", "message": ""}]}',
    ]
