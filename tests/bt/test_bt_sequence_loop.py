"""Sequence and Loop: full per-tick traces (FORMATS.md §2)."""

from __future__ import annotations

from bt_support import M, N, trace


def test_sequence_succeeds_when_all_children_succeed() -> None:
    root = N("s", "Sequence", M("a", "SUCCESS"), M("b", "SUCCESS"))
    assert (
        trace(root, 2)
        == [
            ("SUCCESS", [("s", "SUCCESS"), ("a", "SUCCESS"), ("b", "SUCCESS")], []),
        ]
        * 2
    )


def test_sequence_returns_running_at_once_and_resumes_at_that_child() -> None:
    root = N(
        "s",
        "Sequence",
        M("a", "SUCCESS"),
        M("b", "RUNNING", "RUNNING", "SUCCESS"),
        M("c", "SUCCESS"),
    )
    assert trace(root, 4) == [
        ("RUNNING", [("s", "RUNNING"), ("a", "SUCCESS"), ("b", "RUNNING")], []),
        ("RUNNING", [("s", "RUNNING"), ("b", "RUNNING")], []),
        ("SUCCESS", [("s", "SUCCESS"), ("b", "SUCCESS"), ("c", "SUCCESS")], []),
        ("RUNNING", [("s", "RUNNING"), ("a", "SUCCESS"), ("b", "RUNNING")], []),
    ]


def test_sequence_fails_at_once_and_restarts_at_first_child() -> None:
    root = N("s", "Sequence", M("a", "SUCCESS"), M("b", "RUNNING", "FAILED"), M("c", "SUCCESS"))
    assert trace(root, 3) == [
        ("RUNNING", [("s", "RUNNING"), ("a", "SUCCESS"), ("b", "RUNNING")], []),
        ("FAILED", [("s", "FAILED"), ("b", "FAILED")], []),
        ("RUNNING", [("s", "RUNNING"), ("a", "SUCCESS"), ("b", "RUNNING")], []),
    ]


def test_sequence_error_returns_error_at_once() -> None:
    root = N("s", "Sequence", M("a", "ERROR"), M("b", "SUCCESS"))
    assert trace(root, 1) == [("ERROR", [("s", "ERROR"), ("a", "ERROR")], [])]


def test_loop_restarts_after_last_child_and_reports_running() -> None:
    root = N("l", "Loop", M("a", "SUCCESS"), M("b", "SUCCESS"))
    assert (
        trace(root, 2)
        == [
            ("RUNNING", [("l", "RUNNING"), ("a", "SUCCESS"), ("b", "SUCCESS")], []),
        ]
        * 2
    )


def test_loop_with_count_succeeds_after_that_many_rounds() -> None:
    root = N("l", "Loop", M("a", "RUNNING", "SUCCESS"), M("b", "SUCCESS"), count=2)
    assert trace(root, 5) == [
        ("RUNNING", [("l", "RUNNING"), ("a", "RUNNING")], []),
        ("RUNNING", [("l", "RUNNING"), ("a", "SUCCESS"), ("b", "SUCCESS")], []),
        ("RUNNING", [("l", "RUNNING"), ("a", "RUNNING")], []),
        ("SUCCESS", [("l", "SUCCESS"), ("a", "SUCCESS"), ("b", "SUCCESS")], []),
        # a fresh start: the round counter was reset
        ("RUNNING", [("l", "RUNNING"), ("a", "RUNNING")], []),
    ]


def test_loop_fails_when_a_child_fails_and_errors_on_error() -> None:
    failing = N("l", "Loop", M("a", "SUCCESS"), M("b", "SUCCESS", "FAILED", by="tick"))
    assert trace(failing, 2) == [
        ("RUNNING", [("l", "RUNNING"), ("a", "SUCCESS"), ("b", "SUCCESS")], []),
        ("FAILED", [("l", "FAILED"), ("a", "SUCCESS"), ("b", "FAILED")], []),
    ]
    erring = N("l", "Loop", M("a", "ERROR"), M("b", "SUCCESS"))
    assert trace(erring, 1) == [("ERROR", [("l", "ERROR"), ("a", "ERROR")], [])]


def test_loop_by_tick_mock_counts_ticks_of_the_run() -> None:
    root = N("l", "Loop", M("a", "SUCCESS", "SUCCESS", "FAILED", by="tick"), count=5)
    assert [t[0] for t in trace(root, 4)] == ["RUNNING", "RUNNING", "FAILED", "FAILED"]
