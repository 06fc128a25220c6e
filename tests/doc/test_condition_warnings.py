"""Breakpoint conditions in tree files: a mistyped status is a located error, a constant
condition a located warning (the tree still loads; ``validate`` exits 0)."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.cli.main import main
from btstudio.doc.tree_file import load_tree, validate_tree
from btstudio.doc.tree_validate import Locator, condition_warnings
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import Problem

TREE = """btstudio: tree/1
name: guarded
root:
  id: root
  type: Sequence
  children:
    - id: stop
      type: Breakpoint
      params:
        condition: {condition}
      children:
        - id: leaf
          type: Mock
          params:
            statuses: [RUNNING]
"""


def _tree(tmp_path: Path, condition: str) -> Path:
    path = tmp_path / "guarded.yaml"
    path.write_text(TREE.format(condition=condition), encoding="utf-8")
    return path


def _validate(capsys: pytest.CaptureFixture[str], path: Path) -> tuple[int, str, str]:
    code = main(["validate", str(path)])
    out, err = capsys.readouterr()
    return code, out, err


def test_mistyped_status_is_a_located_error_with_a_suggestion(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _tree(tmp_path, "\"status == 'runing'\"")
    assert _validate(capsys, path) == (
        1,
        f"{path}:10:20: [node 'stop'] condition \"status == 'runing'\": 'runing' is not a "
        "status; did you mean 'RUNNING'? (statuses: SUCCESS, FAILED, RUNNING, ERROR, NONE) "
        "(at column 11)\n",
        "btstudio validate: 1 problem in 1 of 1 file\n",
    )


@pytest.mark.parametrize("shown", ["5", "True", "1 < 2", "not 0"])
def test_constant_condition_is_a_located_warning(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], shown: str
) -> None:
    path = _tree(tmp_path, f"'{shown}'")
    code, out, err = _validate(capsys, path)
    assert (code, err) == (0, "btstudio validate: 1 warning in 1 of 1 file\n")
    assert out == (
        f"{path}:10:20: [node 'stop'] warning: condition {shown!r} is constant: it is always "
        "true, as it names none of agent, time, tick, dt, status\n"
    )
    assert load_tree(path, make_registry()).find("stop") is not None  # it still loads


def test_condition_on_a_variable_is_silent(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    assert _validate(capsys, _tree(tmp_path, "'tick > 30 and status == RUNNING'")) == (0, "", "")


def test_in_memory_warning_names_node_and_field(tmp_path: Path) -> None:
    registry = make_registry()
    tree = load_tree(_tree(tmp_path, "'RUNNING == 1'"), registry)
    assert validate_tree(tree, registry) == []  # not an error
    assert condition_warnings(tree, registry, Locator("<tree>")) == [
        Problem(
            "<tree>",
            0,
            0,
            "condition 'RUNNING == 1' is constant: it is never true, as it names none of "
            "agent, time, tick, dt, status",
            "stop",
            "params.condition",
            "warning",
        )
    ]
