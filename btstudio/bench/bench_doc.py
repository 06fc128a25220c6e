"""Editor benchmarks (``ui.editor.*``): open + lay out + draw a 500-node tree, one edit.

Goals (issue 6): open + layout <= 300 ms, one edit + relayout <= 30 ms. The edit's
baseline is rebuilding every canvas item after the edit (what an editor without
fine-grained document events has to do); ratio = baseline time / ours.
"""

from __future__ import annotations

from collections.abc import Iterator

from btstudio.bench.harness import BenchContext, Record, benchmark
from btstudio.doc.command_stack import CommandStack
from btstudio.doc.commands import AddNode, SetParam
from btstudio.doc.document import TreeDocument
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import dump_tree, loads_tree
from btstudio.engine.node_types import make_registry


def synthetic_tree(size: int) -> TreeData:
    """A bushy tree of ``size`` nodes: selectors, sequences, retries and Mock leaves."""
    count = 1
    root = NodeData("n0", "PrioritySelector", name="Root")
    frontier = [root]
    while count < size:
        grown = []
        for parent in frontier:
            for k in range(4):
                if count >= size:
                    break
                node_id = f"n{count}"
                count += 1
                if k == 3:
                    node = NodeData(node_id, "Mock", params={"statuses": ["RUNNING", "SUCCESS"]})
                elif k == 1:
                    node = NodeData(node_id, "Sequence", name=f"Step {count}")
                else:
                    node = NodeData(node_id, "PrioritySelector", params={"mode": "resume"})
                parent.children.append(node)
                grown.append(node)
            if count >= size:
                break
        frontier = [n for n in grown if n.type != "Mock"]
    for node in root.walk():  # composites without children get a leaf, so the tree is valid
        if node.type != "Mock" and not node.children:
            node.type = "Mock"
            node.params = {"statuses": ["SUCCESS"]}
    return TreeData("bench", root)


@benchmark("ui.editor")
def bench_editor(ctx: BenchContext) -> Iterator[Record]:
    from btstudio.ui import bench_support

    bench_support.ensure_app()
    registry = make_registry()
    size = 500
    text = dump_tree(synthetic_tree(size))

    def open_layout_draw() -> None:
        doc = TreeDocument(loads_tree(text, registry, "bench.yaml"), registry)
        scene = bench_support.build_scene(doc)
        bench_support.draw(scene)
        scene.close()

    t_open = ctx.median_seconds(open_layout_draw, repeats=3 if ctx.quick else 5)
    yield Record(f"ui.editor.open_layout_draw_{size}", t_open * 1000, "ms", goal="<= 300 ms")
    loaded = TreeDocument(loads_tree(text, registry, "bench.yaml"), registry)

    def layout_draw() -> None:  # the editor's own share: cards, layout, edges, paint
        scene = bench_support.build_scene(loaded)
        bench_support.draw(scene)
        scene.close()

    t_scene = ctx.median_seconds(layout_draw, repeats=3 if ctx.quick else 5)
    yield Record(
        f"ui.editor.layout_draw_{size}", t_scene * 1000, "ms", goal="part of open <= 300 ms"
    )

    doc = TreeDocument(loads_tree(text, registry, "bench.yaml"), registry)
    stack = CommandStack(doc)
    scene = bench_support.build_scene(doc)
    leaf = next(n.id for n in doc.nodes() if n.type == "Mock")
    parent = next(n.id for n in doc.nodes() if n.type == "Sequence")
    flip = [0]

    def edit() -> None:
        flip[0] += 1
        statuses = ["RUNNING"] * (1 + flip[0] % 3)  # changes the card's width
        stack.push(SetParam(leaf, "statuses", statuses))

    # the baseline's editor does not follow events: the same edit on its own document,
    # then every card made again (so our incremental update is not counted in it too)
    base_doc = TreeDocument(loads_tree(text, registry, "bench.yaml"), registry)
    base_stack = CommandStack(base_doc)
    base_scene = bench_support.build_scene(base_doc)
    base_scene.close()  # stops listening to document events

    def edit_then_rebuild() -> None:
        flip[0] += 1
        base_stack.push(SetParam(leaf, "statuses", ["RUNNING"] * (1 + flip[0] % 3)))
        base_scene.rebuild()

    def add_and_undo() -> None:
        stack.push(
            AddNode(parent, NodeData("bench_new", "Mock", params={"statuses": ["SUCCESS"]}), 0)
        )
        stack.undo()

    t_edit = ctx.median_seconds(edit, repeats=9 if ctx.quick else 21)
    t_rebuild = ctx.median_seconds(edit_then_rebuild, repeats=3 if ctx.quick else 7)
    yield Record(
        f"ui.editor.edit_relayout_{size}",
        t_edit * 1000,
        "ms",
        baseline="full scene rebuild",
        baseline_value=t_rebuild * 1000,
        ratio=t_rebuild / t_edit,
        goal="<= 30 ms",
    )
    t_add = ctx.median_seconds(add_and_undo, repeats=9 if ctx.quick else 21)
    yield Record(
        f"ui.editor.add_undo_relayout_{size}", t_add * 1000 / 2, "ms/edit", goal="<= 30 ms"
    )
    scene.close()
