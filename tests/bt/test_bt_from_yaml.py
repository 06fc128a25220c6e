"""The same tree built from Python data and from a YAML file behaves the same."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from bt_support import M, N, make_registry

from btstudio.bt import Tree, TreeRunner
from btstudio.doc.tree_file import load_expanded_tree, loads_tree

YAML = """\
btstudio: tree/1
name: equivalence
root:
  id: root
  type: PrioritySelector
  params: {mode: resume}
  children:
    - id: guard
      type: Cooldown
      params: {period: 0.3}
      children:
        - {id: alarm, type: Mock, params: {statuses: [FAILED, SUCCESS, FAILED], by: tick}}
    - id: work
      type: Loop
      params: {count: 3}
      children:
        - id: pick
          type: RandomSelector
          params: {weights: [1, 2]}
          children:
            - {id: left, type: Mock, params: {statuses: [RUNNING, SUCCESS]}}
            - {id: right, type: Mock, params: {statuses: [SUCCESS]}}
        - id: retry
          type: Retry
          params: {attempts: 2}
          children:
            - {id: try, type: Mock, params: {statuses: [FAILED, SUCCESS], by: tick}}
"""

PYTHON = N(
    "root",
    "PrioritySelector",
    N("guard", "Cooldown", M("alarm", "FAILED", "SUCCESS", "FAILED", by="tick"), period=0.3),
    N(
        "work",
        "Loop",
        N(
            "pick",
            "RandomSelector",
            M("left", "RUNNING", "SUCCESS"),
            M("right", "SUCCESS"),
            weights=[1, 2],
        ),
        N("retry", "Retry", M("try", "FAILED", "SUCCESS", by="tick"), attempts=2),
        count=3,
    ),
    mode="resume",
)


def _run(tree: Tree) -> list[np.ndarray]:
    runner = TreeRunner(tree, 16, seed=5)
    out = []
    for _ in range(12):
        summary = runner.tick(0.1)
        out.append(np.stack([summary.node_status, summary.aborted.astype(np.int8)]))
    return out


def test_python_and_yaml_trees_give_identical_population_runs() -> None:
    registry = make_registry()
    from_yaml = Tree.build(loads_tree(YAML, registry).root, registry)
    from_python = Tree.build(PYTHON, registry)
    assert from_yaml.ids == from_python.ids
    assert [n.params for n in from_yaml.nodes] == [n.params for n in from_python.nodes]
    for a, b in zip(_run(from_yaml), _run(from_python), strict=True):
        assert np.array_equal(a, b)


def test_shipped_example_trees_build() -> None:
    from btstudio.engine.node_types import make_registry as full_registry

    registry = full_registry()
    trees = sorted(Path(__file__).resolve().parents[2].joinpath("trees").glob("*.yaml"))
    assert trees
    for path in trees:
        data = load_expanded_tree(path, registry)  # SubTree nodes resolved
        assert len(Tree.build(data.root, registry).nodes) > 1
        runner = TreeRunner(Tree.build(data.root, registry, world_free_only=True), 3)
        for _ in range(5):
            assert len(runner.tick().statuses) == 3
