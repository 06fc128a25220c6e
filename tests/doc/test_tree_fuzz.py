"""Whatever the input, loading gives a tree or a LoadError: never any other exception."""

from __future__ import annotations

from pathlib import Path

import yaml
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from btstudio.doc.tree_file import loads_tree
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import LoadError

REGISTRY = make_registry()
EXAMPLE = (Path(__file__).resolve().parents[2] / "trees" / "example_patrol.yaml").read_bytes()

_KEYS = st.sampled_from(
    [
        "btstudio",
        "name",
        "description",
        "root",
        "steering",
        "id",
        "type",
        "params",
        "children",
        "ui",
        "x-a",
        "statuses",
        "by",
        "mode",
        "weights",
        "count",
        "attempts",
        "period",
        "condition",
        "behaviours",
        "combiner",
        "other",
    ]
)
_SCALARS = (
    st.none()
    | st.booleans()
    | st.integers(-5, 5)
    | st.integers()
    | st.floats(allow_nan=True)
    | st.sampled_from([10**400, -(10**400), 2**1023, "9" * 5000])
    | st.sampled_from(
        [
            "tree/1",
            "Mock",
            "Sequence",
            "Retry",
            "RandomSelector",
            "Breakpoint",
            "SUCCESS",
            "RUNNING",
            "resume",
            "agent == 1",
            "a",
            "",
            "x y",
        ]
    )
)
_DATA = st.recursive(
    _SCALARS,
    lambda inner: st.lists(inner, max_size=4) | st.dictionaries(_KEYS, inner, max_size=5),
    max_leaves=25,
)


def _load(source: str | bytes) -> None:
    try:
        loads_tree(source, REGISTRY, "f.yaml")
    except LoadError as exc:
        assert exc.problems
        for line in exc.lines():
            assert line.startswith("f.yaml:") and "\n" not in line


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(_DATA)
def test_random_structures_never_crash(data: object) -> None:
    if isinstance(data, dict):
        data.setdefault("btstudio", "tree/1")
    _load(yaml.safe_dump(data))


@settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    st.lists(
        st.tuples(st.integers(0, len(EXAMPLE) - 1), st.binary(max_size=3)), min_size=1, max_size=4
    )
)
def test_mutated_files_never_crash(edits: list[tuple[int, bytes]]) -> None:
    data = bytearray(EXAMPLE)
    for position, replacement in edits:
        data[position : position + len(replacement)] = replacement
    _load(bytes(data))
