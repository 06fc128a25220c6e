"""StudioLink's debounce: behaviour edits schedule a hot reload, editor-only data does not."""

from __future__ import annotations

from btstudio.doc.document import TreeDocument
from btstudio.doc.tree_file import loads_tree
from btstudio.engine.node_types import make_registry
from btstudio.ui.aquarium.studio_link import StudioLink

TREE = """btstudio: tree/1
name: t
root:
  id: root
  type: Sequence
  children:
    - id: wait
      type: Mock
      params: {statuses: [RUNNING]}
"""


def test_only_behaviour_edits_schedule_a_reload(qtbot) -> None:  # type: ignore[no-untyped-def]
    registry = make_registry()
    doc = TreeDocument(loads_tree(TREE, registry, "t.yaml"), registry)
    link = StudioLink(None, source=None)
    link.follow(doc)
    assert link.pending  # following a new front document reloads it
    link.reload_now()  # no source: nothing runs
    link._timer.stop()
    doc.apply_ui("wait", "pos", [10.0, 20.0])
    doc.apply_ui("root", "collapsed", True)
    assert not link.pending
    doc.apply_param("wait", "statuses", ["SUCCESS"])
    assert link.pending
