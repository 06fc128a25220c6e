"""Tidy layout: no overlaps, parents centred, orientation, collapse, manual positions."""

from __future__ import annotations

import itertools

from btstudio.doc.layout import Orientation, tidy_layout
from btstudio.doc.tree_data import NodeData


def tree() -> NodeData:
    return NodeData(
        "r",
        "S",
        children=[
            NodeData("a", "S", children=[NodeData(f"a{i}", "M") for i in (1, 2, 3)]),
            NodeData("b", "M"),
            NodeData("c", "S", children=[NodeData("c1", "M", children=[NodeData("c11", "M")])]),
        ],
    )


def size(node: NodeData) -> tuple[float, float]:
    return (60.0 + 10 * len(node.id), 40.0)


def overlaps(r1, r2, gap=0.0) -> bool:  # type: ignore[no-untyped-def]
    return not (
        r1[0] + r1[2] + gap <= r2[0]
        or r2[0] + r2[2] + gap <= r1[0]
        or r1[1] + r1[3] <= r2[1]
        or r2[1] + r2[3] <= r1[1]
    )


def test_top_down_exact_positions_and_no_overlap() -> None:
    res = tidy_layout(tree(), size, sibling_gap=20, level_gap=50)
    rects = res.rects
    assert rects["r"][1] == 0 and rects["a"][1] == 90 and rects["a1"][1] == 180
    a1, a2, a3 = rects["a1"], rects["a2"], rects["a3"]
    assert a2[0] - (a1[0] + a1[2]) == 20 and a3[0] - (a2[0] + a2[2]) == 20
    centre = lambda r: r[0] + r[2] / 2  # noqa: E731
    assert centre(rects["a"]) == (centre(a1) + centre(a3)) / 2
    assert centre(rects["r"]) == (centre(rects["a"]) + centre(rects["c"])) / 2
    for k1, k2 in itertools.combinations(rects, 2):
        assert not overlaps(rects[k1], rects[k2], gap=19.9), (k1, k2)


def test_left_right_swaps_axes() -> None:
    res = tidy_layout(tree(), size, Orientation.LEFT_RIGHT, sibling_gap=10, level_gap=30)
    rects = res.rects
    assert rects["r"][0] == 0
    assert rects["a"][0] == max(size(n)[0] for n in [NodeData("r", "S")]) + 30
    ys = [rects[i][1] for i in ("a1", "a2", "a3")]
    assert ys == sorted(ys) and ys[1] - ys[0] == 50


def test_collapse_hides_descendants() -> None:
    root = tree()
    root.children[0].ui["collapsed"] = True
    res = tidy_layout(root, size)
    assert res.hidden == {"a1", "a2", "a3"}
    assert set(res.rects) == {"r", "a", "b", "c", "c1", "c11"}


def test_manual_position_moves_subtree() -> None:
    root = tree()
    auto = tidy_layout(root, size).rects
    root.children[2].ui["pos"] = [500, 400]
    res = tidy_layout(root, size).rects
    assert res["c"][:2] == (500, 400)
    dx, dy = 500 - auto["c"][0], 400 - auto["c"][1]
    assert res["c11"][:2] == (auto["c11"][0] + dx, auto["c11"][1] + dy)
    assert res["a"] == auto["a"]
    assert tidy_layout(root, size, use_manual=False).rects == auto


def test_deep_wide_tree_lays_out_without_overlap() -> None:
    root = NodeData("n0", "S")
    frontier = [root]
    count = 1
    while count < 500:
        nxt = []
        for node in frontier:
            for _ in range(3):
                child = NodeData(f"n{count}", "S")
                node.children.append(child)
                nxt.append(child)
                count += 1
        frontier = nxt
    rects = tidy_layout(root, lambda n: (80, 30)).rects
    assert len(rects) == count
    by_row: dict[float, list] = {}
    for r in rects.values():
        by_row.setdefault(r[1], []).append(r)
    for row in by_row.values():
        row.sort()
        for left, right in itertools.pairwise(row):
            assert right[0] - (left[0] + left[2]) >= 24 - 1e-9


def test_cache_gives_the_same_layout_after_edits() -> None:
    from btstudio.doc.layout import LayoutCache

    root = tree()
    widths = {n.id: 60.0 + 10 * len(n.id) for n in root.walk()}

    def sized(node: NodeData) -> tuple[float, float]:
        return (widths.setdefault(node.id, 70.0), 40.0)

    def ancestors_of(node_id: str) -> list[str]:
        chain: list[str] = []

        def walk(node: NodeData, path: list[str]) -> bool:
            if node.id == node_id:
                chain.extend([node.id, *reversed(path)])
                return True
            return any(walk(c, [*path, node.id]) for c in node.children)

        walk(root, [])
        return chain

    cache = LayoutCache()
    assert tidy_layout(root, sized, cache=cache).rects == tidy_layout(root, sized).rects
    widths["a2"] = 300.0  # a card grew
    cache.invalidate(ancestors_of("a2"))
    assert tidy_layout(root, sized, cache=cache).rects == tidy_layout(root, sized).rects
    root.children[2].children.append(NodeData("c2", "M"))  # a child added
    cache.invalidate(ancestors_of("c"))
    assert tidy_layout(root, sized, cache=cache).rects == tidy_layout(root, sized).rects
    root.children[0].ui["collapsed"] = True
    cache.invalidate(ancestors_of("a"))
    widths["a3"] = 500.0  # changed while hidden
    cache.invalidate(ancestors_of("a3"))
    assert tidy_layout(root, sized, cache=cache).rects == tidy_layout(root, sized).rects
    root.children[0].ui.pop("collapsed")
    cache.invalidate(ancestors_of("a"))
    fresh = tidy_layout(root, sized).rects
    assert tidy_layout(root, sized, cache=cache).rects == fresh
    assert fresh["a3"][2] == 500.0
    assert (
        tidy_layout(root, sized, Orientation.LEFT_RIGHT, cache=cache).rects
        == tidy_layout(root, sized, Orientation.LEFT_RIGHT).rects
    )
