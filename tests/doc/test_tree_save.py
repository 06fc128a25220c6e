"""Saving trees: canonical layout, byte-identical round trips, text that stays text."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import dump_tree, load_tree, loads_tree, save_tree
from btstudio.engine.node_types import make_registry

REGISTRY = make_registry()
ROOT = Path(__file__).resolve().parents[2]
EXAMPLE = ROOT / "trees" / "example_patrol.yaml"
VALID = [
    *sorted((ROOT / "trees").glob("*.yaml")),
    *sorted((ROOT / "tests" / "data" / "trees").glob("valid_*.yaml")),
]


def _mock(node_id: str, **extra: Any) -> NodeData:
    return NodeData(node_id, "Mock", params={"statuses": ["SUCCESS"]}, **extra)


def test_layout_and_key_order_are_canonical() -> None:
    tree = TreeData(
        name="order",
        description="first line\nsecond line\n",
        root=NodeData(
            "root",
            "Sequence",
            name="Root",
            params={},
            ui={"x": 10, "y": -2.5, "comment": "null"},
            extras={"x-b": 1, "x-a": [1, "two"]},
            children=[
                _mock("a"),
                NodeData("b", "Mock", params={"statuses": ["RUNNING", "SUCCESS"], "by": "tick"}),
            ],
        ),
        steering={"calm": {"combiner": "running_sum", "behaviours": [{"type": "wander"}]}},
        extras={"x-tool": {"version": 2}},
    )
    assert dump_tree(tree) == (
        "btstudio: tree/1\n"
        "name: order\n"
        "description: |\n"
        "  first line\n"
        "  second line\n"
        "root:\n"
        "  id: root\n"
        "  type: Sequence\n"
        "  name: Root\n"
        "  ui:\n"
        "    x: 10\n"
        "    y: -2.5\n"
        "    comment: 'null'\n"
        "  x-b: 1\n"
        "  x-a: [1, two]\n"
        "  children:\n"
        "    - id: a\n"
        "      type: Mock\n"
        "      params:\n"
        "        statuses: [SUCCESS]\n"
        "    - id: b\n"
        "      type: Mock\n"
        "      params:\n"
        "        statuses: [RUNNING, SUCCESS]\n"
        "        by: tick\n"
        "steering:\n"
        "  calm:\n"
        "    combiner: running_sum\n"
        "    behaviours:\n"
        "      - type: wander\n"
        "x-tool:\n"
        "  version: 2\n"
    )


def test_example_file_is_saved_byte_identically() -> None:
    text = EXAMPLE.read_text(encoding="utf-8")
    assert dump_tree(load_tree(EXAMPLE, REGISTRY)) == text


@pytest.mark.parametrize("path", VALID, ids=lambda p: p.name)
def test_hand_written_file_keeps_its_meaning_and_then_is_stable(path: Path) -> None:
    tree = load_tree(path, REGISTRY)
    saved = dump_tree(tree)
    again = loads_tree(saved, REGISTRY)
    assert again == tree
    assert dump_tree(again) == saved


RISKY = [
    "yes",
    "No",
    "on",
    "OFF",
    "y",
    "n",
    "true",
    "null",
    "~",
    "",
    " ",
    "1.0",
    "1e3",
    "-1",
    "0o17",
    "0x1F",
    "0b101",
    "1_000",
    "12:30",
    ".inf",
    "-.Inf",
    ".nan",
    ".5",
    "+3",
    "2001-12-14",
    "a: b",
    "#x",
    "- x",
    "@x",
    "`x",
    "!x",
    "&x",
    "*x",
    "%x",
    "[x]",
    "{x}",
    "x #y",
    "it's",
    '"q"',
    "Schwärme 🐟",
    "tab\there",
    "bell\x07",
    "two\nlines",
    "end \n",
    "\n",
    "trailing space ",
    " leading",
    "x,y",
    "?",
    ":",
    "-",
    "|",
    ">",
    "\u2028",
    "\ufeffbom",
]


def test_strings_yaml_would_misread_stay_strings() -> None:
    root = _mock(
        "root", ui={f"k{i}": text for i, text in enumerate(RISKY)}, extras={"x-list": RISKY}
    )
    tree = TreeData(name="yes", description="1.0", root=root)
    saved = dump_tree(tree)
    again = loads_tree(saved, REGISTRY)
    assert again == tree
    assert dump_tree(again) == saved
    assert '    k44: "\\n"\n' in saved
    assert "name: 'yes'\n" in saved and "description: '1.0'\n" in saved
    assert "    k12: '1e3'\n" in saved and "    k4: y\n" in saved


def test_numbers_booleans_and_null_keep_their_kind() -> None:
    values = [0, -7, 10**30, 0.1, 1e-300, 1e300, float("inf"), -0.0, True, False, None]
    tree = TreeData(name="n", root=_mock("root", extras={"x-v": values}))
    again = loads_tree(dump_tree(tree), REGISTRY)
    got = again.root.extras["x-v"]
    assert got == values
    assert [type(v) for v in got] == [type(v) for v in values]


def test_long_lists_and_nested_data_use_block_style() -> None:
    long = [f"item-{i:03d}" for i in range(20)]
    tree = TreeData(name="n", root=_mock("root", ui={"list": long, "nested": [{"a": 1}], "e": []}))
    saved = dump_tree(tree)
    assert "    list:\n      - item-000\n" in saved
    assert "    nested:\n      - a: 1\n" in saved
    assert "    e: []\n" in saved
    assert loads_tree(saved, REGISTRY) == tree


def test_shared_objects_are_written_without_aliases() -> None:
    shared = {"a": [1, 2]}
    tree = TreeData(name="n", root=_mock("root", ui={"p": shared, "q": shared}))
    saved = dump_tree(tree)
    assert "&" not in saved and "*" not in saved
    assert loads_tree(saved, REGISTRY) == tree


def test_values_that_are_not_plain_data_are_refused() -> None:
    tree = TreeData(name="n", root=_mock("root", ui={"bad": {1, 2}}))
    message = r"^cannot save \{1, 2\} at node 'root' ui.bad: only text, numbers"
    with pytest.raises(ValueError, match=message):
        dump_tree(tree)


def test_save_is_atomic_and_replaces(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    path.write_text("old\n")
    tree = load_tree(EXAMPLE, REGISTRY)
    save_tree(path, tree)
    assert path.read_bytes() == EXAMPLE.read_bytes()
    assert [p.name for p in tmp_path.iterdir()] == ["t.yaml"]


_SCALARS = (
    st.none() | st.booleans() | st.integers() | st.floats(allow_nan=False) | st.text(max_size=12)
)
_VALUES = st.recursive(
    _SCALARS,
    lambda inner: (
        st.lists(inner, max_size=4) | st.dictionaries(st.text(max_size=6), inner, max_size=4)
    ),
    max_leaves=12,
)
_WORDS = st.text(alphabet="abcXYZ:#-'\",.!?äß0123", min_size=1, max_size=12)
_PROSE = st.lists(_WORDS, min_size=8, max_size=40).map(" ".join)
_IDS = st.from_regex(r"[A-Za-z_][A-Za-z0-9_.-]{0,8}", fullmatch=True)


@st.composite
def _trees(draw: st.DrawFn) -> TreeData:
    ids = draw(st.lists(_IDS, min_size=2, max_size=6, unique=True))
    leaves = [
        NodeData(
            node_id,
            "Mock",
            name=draw(st.none() | st.text(max_size=10)),
            params={
                "statuses": draw(
                    st.lists(
                        st.sampled_from(["SUCCESS", "FAILED", "RUNNING"]), min_size=1, max_size=3
                    )
                )
            },
            ui=draw(st.dictionaries(st.text(max_size=6), _VALUES, max_size=3)),
            extras=draw(
                st.dictionaries(st.text(max_size=5).map(lambda k: "x-" + k), _VALUES, max_size=2)
            ),
        )
        for node_id in ids[1:]
    ]
    root = NodeData(ids[0], "Sequence", children=leaves)
    return TreeData(
        name=draw(st.text(min_size=1, max_size=10).filter(str.strip)),
        root=root,
        description=draw(
            st.none() | st.text(max_size=30) | _PROSE | st.text(min_size=81, max_size=200)
        ),
        extras=draw(
            st.dictionaries(st.text(max_size=5).map(lambda k: "x-" + k), _VALUES, max_size=2)
        ),
    )


@settings(max_examples=50, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_trees())
def test_any_tree_round_trips_exactly(tree: TreeData) -> None:
    saved = dump_tree(tree)
    again = loads_tree(saved, REGISTRY)
    assert again == tree
    assert dump_tree(again) == saved
