"""Hostile tree files are refused cleanly and fast: nothing is built, nothing is run."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.doc.tree_file import load_tree, loads_tree
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import LoadError
from btstudio.yamlio import located as located_module

REGISTRY = make_registry()
HEAD = "btstudio: tree/1\nname: t\n"


def _lines(source: str | bytes) -> list[str]:
    with pytest.raises(LoadError) as info:
        loads_tree(source, REGISTRY, "t.yaml")
    return info.value.lines()


def test_billion_laughs() -> None:
    rows = ['  x-a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    rows += [f"  x-a{i}: &a{i} [" + ",".join([f"*a{i - 1}"] * 10) + "]" for i in range(1, 12)]
    source = HEAD + "root:\n  id: r\n  type: Mock\n" + "\n".join(rows) + "\n"
    assert _lines(source) == ["t.yaml:6:9: YAML anchor '&a0' is not allowed"]


def test_3000_deep_tree_nesting() -> None:
    depth = 3000
    source = HEAD + "root: " + "{id: n, type: Log, children: [" * depth + "]}" * depth + "\n"
    assert _lines(source) == [
        f"t.yaml:3:1926: nesting deeper than {located_module.MAX_DEPTH} levels"
    ]


def test_2800_deep_block_nesting() -> None:
    source = HEAD + "root:\n" + "".join(" " * i + "k:\n" for i in range(1, 2800))
    (line,) = _lines(source)
    assert line.endswith(f"nesting deeper than {located_module.MAX_DEPTH} levels")


def test_reasonably_deep_trees_still_load() -> None:
    depth = 60
    source = (
        HEAD
        + "root: "
        + "".join(f"{{id: n{i}, type: Log, children: [" for i in range(depth))
        + "{id: leaf, type: Mock, params: {statuses: [SUCCESS]}}"
        + "]}" * depth
        + "\n"
    )
    tree = loads_tree(source, REGISTRY)
    assert len(list(tree.nodes())) == depth + 1


@pytest.mark.parametrize(
    "payload",
    [
        "!!python/object/apply:os.system ['touch {marker}']",
        "!!python/object/apply:subprocess.call [['touch', '{marker}']]",
        "!!python/object/new:os.system ['touch {marker}']",
        "!!python/object:builtins.object {{}}",
        "!!python/name:os.system",
    ],
)
@pytest.mark.parametrize("where", ["type", "params", "x-data"])
def test_python_tags_never_execute(tmp_path: Path, payload: str, where: str) -> None:
    marker = tmp_path / "executed"
    value = payload.format(marker=marker)
    if where == "type":
        body = f"root:\n  id: r\n  type: {value}\n"
    elif where == "params":
        body = f"root:\n  id: r\n  type: Mock\n  params:\n    statuses: {value}\n"
    else:
        body = f"root:\n  id: r\n  type: Mock\n  x-data: {value}\n"
    path = tmp_path / "evil.yaml"
    path.write_text(HEAD + body)
    with pytest.raises(LoadError) as info:
        load_tree(path, REGISTRY)
    (problem,) = info.value.problems
    assert problem.message.startswith("tag '!!python/")
    assert problem.message.endswith("is not allowed (plain YAML data only)")
    assert not marker.exists()


def test_huge_file_refused_without_parsing(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    with path.open("w") as handle:
        handle.write(HEAD + "root: {id: r, type: Mock, params: {statuses: [SUCCESS]}}\nx-pad: |\n")
        line = "  " + "x" * 98 + "\n"
        handle.write(line * (located_module.MAX_BYTES // len(line) + 1))
    size = path.stat().st_size
    with pytest.raises(LoadError) as info:
        load_tree(path, REGISTRY)
    assert info.value.lines() == [
        f"{path}:0:0: file is {size} bytes; at most {located_module.MAX_BYTES} are accepted"
    ]


def test_many_nodes_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(located_module, "MAX_EVENTS", 1000)
    children = ", ".join(
        f"{{id: m{i}, type: Mock, params: {{statuses: [SUCCESS]}}}}" for i in range(200)
    )
    (line,) = _lines(HEAD + f"root: {{id: r, type: Sequence, children: [{children}]}}\n")
    assert line.endswith("file has more than 1000 YAML nodes")


def test_binary_garbage_is_a_clean_error() -> None:
    assert _lines(b"\x00\x01\xff\xfe garbage") == [
        "t.yaml:1:3: invalid UTF-8 byte 0xff; files must be UTF-8"
    ]
    (line,) = _lines("\x00\x01 garbage")
    assert line.startswith("t.yaml:1:1: invalid YAML:")


def test_large_legitimate_tree_loads() -> None:
    children = ",\n".join(
        f"  - {{id: m{i}, type: Mock, name: 'leaf {i}', params: {{statuses: [SUCCESS, RUNNING]}}}}"
        for i in range(3000)
    )
    tree = loads_tree(
        HEAD
        + "root:\n id: r\n type: Sequence\n children:\n"
        + children.replace(",\n", "\n")
        + "\n",
        REGISTRY,
    )
    assert len(tree.root.children) == 3000 and tree.root.children[-1].name == "leaf 2999"
