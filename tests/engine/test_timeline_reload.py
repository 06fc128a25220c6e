"""A hot reload that changes the tree keeps the timeline of the nodes that remain."""

from __future__ import annotations

import numpy as np
from scenarios import TREE, build_session

from btstudio.doc.tree_data import NodeData
from btstudio.engine.session_debugger import SessionDebugger


def test_nodes_that_remain_keep_their_history_and_new_nodes_start_empty() -> None:
    s = build_session([("dwarf_gourami", 4)], seed=2)
    debugger = SessionDebugger.attach(s)
    s.run(0.5)
    timeline, agent = debugger.timeline(1)
    before_ticks = timeline.ticks.copy()
    ids = [n.id for n in timeline.runner.tree.nodes]
    before = {i: timeline.node(i, agent).copy() for i in ids}
    assert len(before_ticks) >= 5
    edited = TREE.clone()
    edited.root.children.append(NodeData("late_idle", "Mock", params={"statuses": ["RUNNING"]}))
    s.reload_tree(edited)
    timeline, agent = debugger.timeline(1)
    assert np.array_equal(timeline.ticks, before_ticks)  # not wiped
    for node_id, history in before.items():
        assert np.array_equal(timeline.node(node_id, agent), history), node_id
    assert not timeline.node("late_idle", agent).any()
    s.step()
    assert len(timeline.ticks) == len(before_ticks) + 1
