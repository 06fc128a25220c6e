"""The benchmark's tree: 30 nodes, and the py_trees baseline behaves exactly alike."""

from __future__ import annotations

from btstudio.bench.bench_bt import build_ours, check_equivalence


def test_bench_tree_has_thirty_nodes() -> None:
    assert len(build_ours().nodes) == 30


def test_py_trees_baseline_is_equivalent() -> None:
    check_equivalence(ticks=150)
