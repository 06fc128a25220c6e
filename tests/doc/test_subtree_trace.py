"""SubTree at run time (FORMATS.md §2.1): full per-tick traces through ``btstudio trace``'s
records — nesting with prefixed ids, two instances of one file, aborts inside a subtree."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from subtree_files import write

from btstudio.bt.trace import trace_records
from btstudio.cli.main import main
from btstudio.doc.tree_file import load_expanded_tree, load_tree
from btstudio.engine.node_types import make_registry

REGISTRY = make_registry()


def trace(path: Path, ticks: int) -> list[dict[str, Any]]:
    tree = load_expanded_tree(path, REGISTRY)
    return list(trace_records(tree.root, REGISTRY, ticks=ticks))


def test_nested_subtrees_run_in_place_with_prefixed_ids(tmp_path: Path) -> None:
    write(
        tmp_path,
        "sub/leaf.yaml",
        "root: {id: leaf, type: Mock, params: {statuses: [SUCCESS]}}\n",
    )
    write(
        tmp_path,
        "sub/mid.yaml",
        "root:\n  id: root\n  type: Sequence\n  children:\n"
        "    - {id: x, type: Mock, params: {statuses: [RUNNING, SUCCESS]}}\n"
        "    - {id: inner, type: SubTree, params: {file: leaf.yaml}}\n",
    )
    main_file = write(
        tmp_path,
        "main.yaml",
        "root:\n  id: root\n  type: Sequence\n  children:\n"
        "    - {id: a, type: Mock, params: {statuses: [SUCCESS]}}\n"
        "    - {id: s1, type: SubTree, params: {file: sub/mid.yaml}}\n",
    )
    records = trace(main_file, 3)
    assert [(r["status"], r["visited"], r["aborted"]) for r in records] == [
        (
            "RUNNING",
            [
                ["root", "RUNNING"],
                ["a", "SUCCESS"],
                ["s1", "RUNNING"],
                ["s1/root", "RUNNING"],
                ["s1/x", "RUNNING"],
            ],
            [],
        ),
        (
            "SUCCESS",
            [
                ["root", "SUCCESS"],
                ["s1", "SUCCESS"],
                ["s1/root", "SUCCESS"],
                ["s1/x", "SUCCESS"],
                ["s1/inner", "SUCCESS"],
                ["s1/inner/leaf", "SUCCESS"],
            ],
            [],
        ),
        (
            "RUNNING",
            [
                ["root", "RUNNING"],
                ["a", "SUCCESS"],
                ["s1", "RUNNING"],
                ["s1/root", "RUNNING"],
                ["s1/x", "RUNNING"],
            ],
            [],
        ),
    ]
    # the file as written keeps the SubTree node a leaf
    written = load_tree(main_file, REGISTRY)
    s1 = written.find("s1")
    assert s1 is not None and s1.children == []


def test_two_subtree_nodes_naming_one_file_are_independent_instances(tmp_path: Path) -> None:
    write(
        tmp_path,
        "common/step.yaml",
        "root: {id: m, type: Mock, params: {statuses: [RUNNING, SUCCESS]}}\n",
    )
    main_file = write(
        tmp_path,
        "main.yaml",
        "root:\n  id: root\n  type: Sequence\n  children:\n"
        "    - {id: p, type: SubTree, params: {file: common/step.yaml}}\n"
        "    - {id: q, type: SubTree, params: {file: common/step.yaml}}\n",
    )
    visited = [r["visited"] for r in trace(main_file, 3)]
    assert visited == [
        [["root", "RUNNING"], ["p", "RUNNING"], ["p/m", "RUNNING"]],
        [
            ["root", "RUNNING"],
            ["p", "SUCCESS"],
            ["p/m", "SUCCESS"],
            ["q", "RUNNING"],
            ["q/m", "RUNNING"],  # its own state: it starts now, at the first entry
        ],
        [["root", "SUCCESS"], ["q", "SUCCESS"], ["q/m", "SUCCESS"]],
    ]


def test_an_abort_reaches_the_running_nodes_inside_a_subtree(tmp_path: Path) -> None:
    write(
        tmp_path,
        "run.yaml",
        "root:\n  id: seq\n  type: Sequence\n  children:\n"
        "    - {id: r, type: Mock, params: {statuses: [RUNNING]}}\n",
    )
    main_file = write(
        tmp_path,
        "main.yaml",
        "root:\n  id: root\n  type: PrioritySelector\n  children:\n"
        "    - {id: g, type: Mock, params: {statuses: [FAILED, SUCCESS, FAILED], by: tick}}\n"
        "    - {id: s, type: SubTree, params: {file: run.yaml}}\n",
    )
    records = trace(main_file, 3)
    assert [(r["visited"], sorted(r["aborted"])) for r in records] == [
        (
            [
                ["root", "RUNNING"],
                ["g", "FAILED"],
                ["s", "RUNNING"],
                ["s/seq", "RUNNING"],
                ["s/r", "RUNNING"],
            ],
            [],
        ),
        ([["root", "SUCCESS"], ["g", "SUCCESS"]], ["s", "s/r", "s/seq"]),
        (
            [
                ["root", "RUNNING"],
                ["g", "FAILED"],
                ["s", "RUNNING"],
                ["s/seq", "RUNNING"],
                ["s/r", "RUNNING"],
            ],
            [],
        ),
    ]


def test_btstudio_trace_runs_a_tree_with_subtrees(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    write(tmp_path, "leaf.yaml", "root: {id: m, type: Mock, params: {statuses: [FAILED]}}\n")
    main_file = write(
        tmp_path,
        "main.yaml",
        "root:\n  id: inv\n  type: ForceStatus\n  params: {status: SUCCESS}\n  children:\n"
        "    - {id: s, type: SubTree, params: {file: leaf.yaml}}\n",
    )
    assert main(["trace", str(main_file), "--ticks", "1"]) == 0
    assert capsys.readouterr().out == (
        '{"tick": 1, "time": 0.1, "status": "SUCCESS", "visited": [["inv", "SUCCESS"], '
        '["s", "FAILED"], ["s/m", "FAILED"]], "aborted": []}\n'
    )


def test_a_log_inside_a_subtree_writes_records_with_its_prefixed_id(tmp_path: Path) -> None:
    write(
        tmp_path,
        "common/logged.yaml",
        "root:\n  id: lg\n  type: Log\n  params: {message: inner}\n  children:\n"
        "    - {id: m, type: Mock, params: {statuses: [RUNNING, RUNNING, SUCCESS]}}\n",
    )
    main_file = write(
        tmp_path,
        "main.yaml",
        "root:\n  id: root\n  type: Sequence\n  children:\n"
        "    - {id: one, type: SubTree, params: {file: common/logged.yaml}}\n"
        "    - {id: two, type: SubTree, params: {file: common/logged.yaml}}\n",
    )
    records = trace(main_file, 4)
    assert [r["visited"] for r in records] == [
        [["root", "RUNNING"], ["one", "RUNNING"], ["one/lg", "RUNNING"], ["one/m", "RUNNING"]],
        [["root", "RUNNING"], ["one", "RUNNING"], ["one/lg", "RUNNING"], ["one/m", "RUNNING"]],
        [
            ["root", "RUNNING"],
            ["one", "SUCCESS"],
            ["one/lg", "SUCCESS"],
            ["one/m", "SUCCESS"],
            ["two", "RUNNING"],
            ["two/lg", "RUNNING"],
            ["two/m", "RUNNING"],
        ],
        [["root", "RUNNING"], ["two", "RUNNING"], ["two/lg", "RUNNING"], ["two/m", "RUNNING"]],
    ]
    record = {"level": "info", "message": "inner"}
    assert [r.get("log") for r in records] == [
        [{"node": "one/lg", "status": "RUNNING", **record}],
        None,  # when: change - the same status again writes nothing
        [
            {"node": "one/lg", "status": "SUCCESS", **record},
            {"node": "two/lg", "status": "RUNNING", **record},  # its own instance's first
        ],
        None,
    ]
