"""Broken SubTree references (FORMATS.md §2.1): each located at the SubTree node and,
inside the referenced file, also at its own place; exact messages, through the loader,
``btstudio validate`` and the engine."""

from __future__ import annotations

from pathlib import Path

import pytest
from subtree_files import write

from btstudio.cli.main import main
from btstudio.doc.tree_data import NodeData, TreeData
from btstudio.doc.tree_file import load_expanded_tree, read_tree, resolve_tree, validate_tree_file
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import LoadError

REGISTRY = make_registry()


def including(folder: Path, *children: str, steering: str = "") -> Path:
    body = "root:\n  id: root\n  type: Sequence\n  children:\n"
    body += "".join(f"    - {c}\n" for c in children)
    return write(folder, "trees/a.yaml", body + steering)


def lines(path: str | Path) -> list[str]:
    return [str(p) for p in validate_tree_file(path, REGISTRY)]


@pytest.fixture(autouse=True)
def _in_tmp(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.chdir(tmp_path)  # problems name files relative to here


def test_a_missing_file(tmp_path: Path) -> None:
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/nope.yaml}}")
    assert lines("trees/a.yaml") == [
        "trees/a.yaml:7:47: [node 'sub'] subtree file 'common/nope.yaml' not found "
        "(looked for trees/common/nope.yaml)"
    ]


def test_an_unreadable_file(tmp_path: Path) -> None:
    (tmp_path / "trees" / "common" / "dir.yaml").mkdir(parents=True)
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/dir.yaml}}")
    assert lines("trees/a.yaml") == [
        "trees/a.yaml:7:47: [node 'sub'] cannot read subtree file 'common/dir.yaml': "
        "it is a directory"
    ]


def test_an_absolute_path_and_backslashes() -> None:
    including(
        Path("."),
        "{id: abs, type: SubTree, params: {file: /trees/common/flee.yaml}}",
        "{id: win, type: SubTree, params: {file: 'common\\flee.yaml'}}",
    )
    assert lines("trees/a.yaml") == [
        "trees/a.yaml:7:47: [node 'abs'] subtree file '/trees/common/flee.yaml' is an absolute "
        "path; write it relative to this file's folder",
        "trees/a.yaml:8:47: [node 'win'] subtree file 'common\\flee.yaml' must use '/' as the "
        "folder separator",
    ]


def test_an_invalid_file_is_reported_in_it_and_at_the_subtree_node(tmp_path: Path) -> None:
    write(tmp_path, "trees/common/bad.yaml", "root: {id: m, type: Mokc}\n")
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/bad.yaml}}")
    inner = "trees/common/bad.yaml:3:21: [node 'm'] unknown node type 'Mokc'; did you mean 'Mock'?"
    assert lines("trees/a.yaml") == [
        inner,
        f"trees/a.yaml:7:47: [node 'sub'] subtree file 'common/bad.yaml' is invalid: {inner}",
    ]


def test_a_yaml_syntax_error_in_the_referenced_file(tmp_path: Path) -> None:
    write(tmp_path, "trees/common/bad.yaml", "root: {id: m, type: Mock\n")
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/bad.yaml}}")
    found = lines("trees/a.yaml")
    assert len(found) == 2
    assert found[0].startswith("trees/common/bad.yaml:4:1: invalid YAML: ")
    assert found[1] == (
        f"trees/a.yaml:7:47: [node 'sub'] subtree file 'common/bad.yaml' is invalid: {found[0]}"
    )


def test_a_cycle_names_the_chain(tmp_path: Path) -> None:
    write(
        tmp_path,
        "trees/common/b.yaml",
        "root: {id: back, type: SubTree, params: {file: ../a.yaml}}\n",
    )
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/b.yaml}}")
    inner = (
        "trees/common/b.yaml:3:48: [node 'back'] subtree cycle: "
        "trees/a.yaml -> trees/common/b.yaml -> trees/a.yaml"
    )
    assert lines("trees/a.yaml") == [
        inner,
        f"trees/a.yaml:7:47: [node 'sub'] subtree file 'common/b.yaml' is invalid: {inner}",
    ]


def test_a_file_including_itself(tmp_path: Path) -> None:
    including(tmp_path, "{id: me, type: SubTree, params: {file: a.yaml}}")
    assert lines("trees/a.yaml") == [
        "trees/a.yaml:7:46: [node 'me'] subtree cycle: trees/a.yaml -> trees/a.yaml"
    ]


def test_one_profile_defined_differently_in_two_files(tmp_path: Path) -> None:
    write(
        tmp_path,
        "trees/common/p.yaml",
        "root: {id: m, type: Mock, params: {statuses: [SUCCESS]}}\n"
        "steering:\n  calm:\n    behaviours:\n      - {type: wander, weight: 2.0}\n",
    )
    calm = "steering:\n  calm:\n    behaviours:\n      - {type: wander, weight: 1.0}\n"
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/p.yaml}}", steering=calm)
    assert lines("trees/a.yaml") == [
        "trees/a.yaml:7:47: [node 'sub'] steering profile 'calm' is defined differently in "
        "trees/a.yaml and trees/common/p.yaml"
    ]


def test_profiles_of_included_files_are_known_to_the_including_tree(tmp_path: Path) -> None:
    write(
        tmp_path,
        "trees/common/p.yaml",
        "root: {id: m, type: Mock, params: {statuses: [SUCCESS]}}\n"
        "steering:\n  calm:\n    behaviours:\n      - {type: wander, weight: 2.0}\n",
    )
    including(
        tmp_path,
        "{id: sub, type: SubTree, params: {file: common/p.yaml}}",
        "{id: go, type: Wander, params: {profile: calm}}",
    )
    assert lines("trees/a.yaml") == []
    expanded = load_expanded_tree("trees/a.yaml", REGISTRY)
    assert expanded.steering == {"calm": {"behaviours": [{"type": "wander", "weight": 2.0}]}}


def test_validate_and_the_engine_report_the_same_lines(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/nope.yaml}}")
    line = (
        "trees/a.yaml:7:47: [node 'sub'] subtree file 'common/nope.yaml' not found "
        "(looked for trees/common/nope.yaml)"
    )
    assert main(["validate", "trees/a.yaml"]) == 1
    assert capsys.readouterr().out == line + "\n"
    with pytest.raises(LoadError) as info:
        load_expanded_tree("trees/a.yaml", REGISTRY)
    assert info.value.lines() == [line]
    assert main(["trace", "trees/a.yaml"]) == 1
    assert capsys.readouterr().err == line + "\n"


def test_the_editor_opens_a_file_with_a_broken_reference_as_written(tmp_path: Path) -> None:
    including(tmp_path, "{id: sub, type: SubTree, params: {file: common/nope.yaml}}")
    tree, problems = read_tree("trees/a.yaml", REGISTRY)
    assert tree is not None and tree.find("sub") is not None and len(problems) == 1


def test_in_memory_trees_are_located_by_node_id(tmp_path: Path) -> None:
    sub = NodeData("sub", "SubTree", params={"file": "common/nope.yaml"})
    tree = TreeData("a", NodeData("root", "Sequence", children=[sub]))
    unsaved = resolve_tree(tree, REGISTRY)
    assert [str(p) for p in unsaved.problems] == [
        "<tree>:0:0: [node 'sub'] subtree file 'common/nope.yaml' cannot be found: this tree "
        "has not been saved to a file yet"
    ]
    tree.source = "trees/a.yaml"
    saved = resolve_tree(tree, REGISTRY)
    assert [(p.node_id, p.field) for p in saved.problems] == [("sub", "params.file")]
    assert saved.broken["sub"] == saved.problems and saved.expanded is None


def test_a_subtree_node_with_children_or_without_file_is_invalid(tmp_path: Path) -> None:
    including(
        tmp_path,
        "{id: nofile, type: SubTree}",
        "{id: kids, type: SubTree, params: {file: x.yaml}, children: [{id: k, type: Mock, "
        "params: {statuses: [SUCCESS]}}]}",
    )
    write(tmp_path, "trees/x.yaml", "root: {id: m, type: Mock, params: {statuses: [SUCCESS]}}\n")
    assert lines("trees/a.yaml") == [
        "trees/a.yaml:7:7: [node 'nofile'] missing required parameter 'file' (string)",
        "trees/a.yaml:8:57: [node 'kids'] SubTree takes no children, has 1",
    ]


def test_a_parse_cache_is_reused_until_the_file_changes_on_disk(tmp_path: Path) -> None:
    from btstudio.doc.subtree import ParseCache, resolve_document

    sub = write(
        tmp_path,
        "trees/common/s.yaml",
        "root: {id: m, type: Mock, params: {statuses: [SUCCESS]}}\n",
    )
    main_file = including(tmp_path, "{id: sub, type: SubTree, params: {file: common/s.yaml}}")
    tree, _ = read_tree(main_file, REGISTRY)
    assert tree is not None
    cache: ParseCache = {}
    first = resolve_document(tree, REGISTRY, "trees/a.yaml", "trees/a.yaml", cache)
    assert first.problems == [] and list(cache) == ["trees/common/s.yaml"]
    parsed = cache["trees/common/s.yaml"][1]
    again = resolve_document(tree, REGISTRY, "trees/a.yaml", "trees/a.yaml", cache)
    assert again.problems == [] and cache["trees/common/s.yaml"][1] is parsed
    sub.write_text(sub.read_text().replace("type: Mock", "type: Mokc"))
    changed = resolve_document(tree, REGISTRY, "trees/a.yaml", "trees/a.yaml", cache)
    assert [p.message for p in changed.problems][
        0
    ] == "unknown node type 'Mokc'; did you mean 'Mock'?"
