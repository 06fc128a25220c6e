"""Every kind of bad tree file gives exact, located, one-line problems, all of them."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from btstudio.doc.tree_file import load_tree, loads_tree
from btstudio.engine.node_types import make_registry
from btstudio.yamlio import LoadError

REGISTRY = make_registry()
HEAD = "btstudio: tree/1\nname: t\n"


def problems(source: str | bytes) -> list[str]:
    with pytest.raises(LoadError) as info:
        loads_tree(source, REGISTRY, "t.yaml")
    return info.value.lines()


def one(source: str | bytes) -> str:
    found = problems(source)
    assert len(found) == 1, found
    return found[0]


@pytest.mark.skipif(not yaml.__with_libyaml__, reason="the message text is libyaml's")
def test_bad_yaml() -> None:
    assert one(HEAD + "root: {id: a, type: Mock\n") == (
        "t.yaml:4:1: invalid YAML: did not find expected ',' or '}' (while parsing a flow mapping)"
    )


def test_bad_encoding() -> None:
    source = (HEAD + "root: {id: a, type: Mock, name: caf\xe9}\n").encode("latin-1")
    assert one(source) == "t.yaml:3:36: invalid UTF-8 byte 0xe9; files must be UTF-8"


def test_empty_and_non_mapping_files() -> None:
    assert one("") == "t.yaml:1:1: empty file; a tree file starts with 'btstudio: tree/1'"
    assert one("- a\n") == (
        "t.yaml:1:1: expected a mapping with 'btstudio', 'name' and 'root', got a list"
    )


def test_missing_version_tag_is_reported_with_the_rest() -> None:
    assert problems("name: t\nroot: {id: a, type: Mokc, params: {statuses: [SUCCESS]}}\n") == [
        "t.yaml:1:1: missing format tag 'btstudio: tree/1' (the first line of a tree file)",
        "t.yaml:2:21: [node 'a'] unknown node type 'Mokc'; did you mean 'Mock'?",
    ]


@pytest.mark.parametrize(
    ("tag", "shown"),
    [
        ("tree/2", "'tree/2'"),
        ("species/1", "'species/1'"),
        ("1", "1"),
        ("yes", "'yes'"),
        ("true", "true"),
    ],
)
def test_bad_version_tag_stops_loading(tag: str, shown: str) -> None:
    message = one(f"btstudio: {tag}\nroot: 5\n")
    assert message.startswith(f"t.yaml:1:11: unsupported format tag {shown}")
    assert message.endswith("expected 'tree/1'")


def test_missing_name_and_root() -> None:
    assert problems("btstudio: tree/1\n") == [
        "t.yaml:1:1: missing required key 'name' (the tree's name)",
        "t.yaml:1:1: missing required key 'root' (the root node)",
    ]


def test_bad_name_and_root_kinds() -> None:
    assert problems("btstudio: tree/1\nname: [a]\nroot: [a]\n") == [
        "t.yaml:2:7: 'name' must be text, got ['a']",
        "t.yaml:3:7: 'root' must be a node (a mapping with 'id' and 'type'), got a list",
    ]


def test_yaml_boolean_hint_for_text() -> None:
    assert one(
        "btstudio: tree/1\nname: false\nroot: {id: a, type: Mock, params: {statuses: [SUCCESS]}}\n"
    ) == (
        "t.yaml:2:7: 'name' must be text, got false (YAML reads this as a boolean; "
        "put it in quotes if you meant text)"
    )


def test_node_id_missing() -> None:
    assert one(HEAD + "root:\n  type: Mock\n  params: {statuses: [SUCCESS]}\n") == (
        "t.yaml:4:3: node has no 'id' (every node needs a unique id)"
    )


@pytest.mark.parametrize(
    ("written", "message"),
    [
        (
            "'9lives'",
            "node id '9lives' is not valid: use letters, digits, '_', '.' or '-', "
            "starting with a letter or '_'",
        ),
        (
            "'a b'",
            "node id 'a b' is not valid: use letters, digits, '_', '.' or '-', "
            "starting with a letter or '_'",
        ),
        (
            "''",
            "node id '' is not valid: use letters, digits, '_', '.' or '-', "
            "starting with a letter or '_'",
        ),
        ("12", "node id must be text, got 12"),
        (
            "null",
            "node id must be text, got null (YAML reads this as nothing (null); "
            "put it in quotes if you meant text)",
        ),
    ],
)
def test_node_id_malformed(written: str, message: str) -> None:
    assert (
        one(HEAD + f"root: {{id: {written}, type: Mock, params: {{statuses: [SUCCESS]}}}}\n")
        == f"t.yaml:3:12: {message}"
    )


def test_valid_id_characters() -> None:
    tree = loads_tree(
        HEAD + "root: {id: _a.B-9, type: Mock, params: {statuses: [SUCCESS]}}\n", REGISTRY
    )
    assert tree.root.id == "_a.B-9"


def test_duplicate_id_names_both_places() -> None:
    source = HEAD + (
        "root:\n"
        "  id: root\n"
        "  type: Sequence\n"
        "  children:\n"
        "    - {id: twin, type: Mock, params: {statuses: [SUCCESS]}}\n"
        "    - id: twin\n"
        "      type: Mock\n"
        "      params: {statuses: [FAILED]}\n"
        "    - {id: root, type: Mock, params: {statuses: [FAILED]}}\n"
    )
    assert problems(source) == [
        "t.yaml:8:11: [node 'twin'] duplicate node id 'twin'; first used at line 7, column 12",
        "t.yaml:11:12: [node 'root'] duplicate node id 'root'; first used at line 4, column 7",
    ]


def test_unknown_type_with_and_without_suggestion() -> None:
    source = HEAD + (
        "root:\n"
        "  id: root\n"
        "  type: sequence\n"
        "  children:\n"
        "    - {id: a, type: Coldown, params: {period: 1}, children: [{id: b, type: Zzz}]}\n"
    )
    assert problems(source) == [
        "t.yaml:5:9: [node 'root'] unknown node type 'sequence'; did you mean 'Sequence'?",
        "t.yaml:7:21: [node 'a'] unknown node type 'Coldown'; did you mean 'Cooldown'?",
        "t.yaml:7:76: [node 'b'] unknown node type 'Zzz' (not in the node registry)",
    ]


def test_type_missing_or_not_text() -> None:
    assert problems(HEAD + "root: {id: a, type: [Mock]}\n") == [
        "t.yaml:3:21: [node 'a'] 'type' must be a node type name, got ['Mock']"
    ]
    assert problems(HEAD + "root: {id: a}\n") == [
        "t.yaml:3:7: [node 'a'] node has no 'type' (a registered node type)"
    ]


def test_wrong_arity_for_each_kind() -> None:
    source = HEAD + (
        "root:\n"
        "  id: root\n"
        "  type: Sequence\n"
        "  children:\n"
        "    - {id: empty, type: PrioritySelector, children: []}\n"
        "    - id: deco\n"
        "      type: Log\n"
        "      children:\n"
        "        - {id: a, type: Mock, params: {statuses: [SUCCESS]}}\n"
        "        - {id: b, type: Mock, params: {statuses: [SUCCESS]}}\n"
        "    - {id: lonely, type: FailAsRunning}\n"
        "    - id: leaf\n"
        "      type: Mock\n"
        "      params: {statuses: [SUCCESS]}\n"
        "      children: [{id: c, type: Mock, params: {statuses: [SUCCESS]}}]\n"
    )
    assert problems(source) == [
        "t.yaml:7:43: [node 'empty'] PrioritySelector takes 1 or more children, has none",
        "t.yaml:10:7: [node 'deco'] Log takes exactly 1 child, has 2",
        "t.yaml:13:7: [node 'lonely'] FailAsRunning takes exactly 1 child, has none",
        "t.yaml:17:7: [node 'leaf'] Mock takes no children, has 1",
    ]


def test_param_problems_wrong_missing_unknown() -> None:
    source = HEAD + (
        "root:\n"
        "  id: root\n"
        "  type: Sequence\n"
        "  children:\n"
        "    - {id: r, type: Retry, params: {attempts: 0}, children: [{id: m, type: Mock}]}\n"
        "    - id: c\n"
        "      type: Cooldown\n"
        "      params: {period: fast, speed: 2}\n"
        "      children: [{id: m2, type: Mock, params: {statuses: [SUCCESS], by: run}}]\n"
        "    - {id: f, type: ForceStatus, params: {status: RUNNING}, children: [{id: m3, "
        "type: Mock, params: {statuses: []}}]}\n"
    )
    assert problems(source) == [
        "t.yaml:7:47: [node 'r'] 'attempts' must be >= 1, got 0",
        "t.yaml:7:62: [node 'm'] missing required parameter 'statuses' (status_list)",
        "t.yaml:10:24: [node 'c'] 'period' must be a number, got 'fast'",
        "t.yaml:10:30: [node 'c'] unknown parameter 'speed' for Cooldown (expected: period)",
        "t.yaml:12:51: [node 'f'] 'status' must be one of SUCCESS, FAILED, got 'RUNNING'",
        "t.yaml:12:112: [node 'm3'] 'statuses' must be a non-empty list of statuses",
    ]


def test_param_cross_checks() -> None:
    source = HEAD + (
        "root:\n"
        "  id: root\n"
        "  type: Sequence\n"
        "  children:\n"
        "    - id: pick\n"
        "      type: RandomSelector\n"
        "      params: {weights: [1, 2, 3]}\n"
        "      children: [{id: a, type: Mock, params: {statuses: [SUCCESS]}}]\n"
        "    - id: all\n"
        "      type: Concurrent\n"
        "      params: {failure_threshold: 3}\n"
        "      children: [{id: b, type: Mock, params: {statuses: [SUCCESS]}}]\n"
        "    - {id: zero, type: RandomSelector, params: {weights: [0]}, children: "
        "[{id: c, type: Mock, params: {statuses: [SUCCESS]}}]}\n"
    )
    assert problems(source) == [
        "t.yaml:9:25: [node 'pick'] 'weights' needs one entry per child (1), got 3",
        "t.yaml:13:35: [node 'all'] 'failure_threshold' (3) exceeds the number of children (1)",
        "t.yaml:15:58: [node 'zero'] 'weights' must not all be zero",
    ]


def test_breakpoint_condition_is_checked_at_the_param() -> None:
    source = HEAD + (
        "root:\n"
        "  id: bp\n"
        "  type: Breakpoint\n"
        "  params:\n"
        "    condition: __import__('os').system('true')\n"
        "  children: [{id: a, type: Mock, params: {statuses: [SUCCESS]}}]\n"
    )
    (line,) = problems(source)
    assert line == (
        "t.yaml:7:16: [node 'bp'] condition \"__import__('os').system('true')\": "
        "function calls are not allowed in a condition (at column 1)"
    )


def test_unknown_keys_x_keys_and_ui() -> None:
    source = HEAD + (
        "colour: blue\n"
        "x-tool: {version: 2}\n"
        "root:\n"
        "  id: root\n"
        "  type: Mock\n"
        "  params: {statuses: [SUCCESS]}\n"
        "  childern: []\n"
        "  x-note: fine\n"
        "  ui: [1, 2]\n"
        "  7: seven\n"
    )
    assert problems(source) == [
        "t.yaml:3:1: unknown key 'colour' at the top level (custom keys must start with 'x-')",
        "t.yaml:9:3: [node 'root'] unknown key 'childern' in a node; did you mean 'children'? "
        "(custom keys must start with 'x-')",
        "t.yaml:11:7: [node 'root'] 'ui' must be a mapping (the editor's node data), got a list",
        "t.yaml:12:3: [node 'root'] unknown key 7 in a node (custom keys must start with 'x-')",
    ]


def test_wrong_value_kinds() -> None:
    source = HEAD + (
        "description: [not, text]\n"
        "root:\n"
        "  id: root\n"
        "  type: Sequence\n"
        "  name: 3\n"
        "  params: [mode]\n"
        "  children: {id: a, type: Mock}\n"
    )
    assert problems(source) == [
        "t.yaml:3:14: 'description' must be text, got ['not', 'text']",
        "t.yaml:7:9: [node 'root'] 'name' must be text, got 3",
        "t.yaml:8:11: [node 'root'] 'params' must be a mapping of parameter: value, got a list",
        "t.yaml:9:13: [node 'root'] 'children' must be a list of nodes, got a mapping",
    ]


def test_child_that_is_not_a_node() -> None:
    source = HEAD + "root:\n  id: root\n  type: Sequence\n  children: [a, {id: b, type: Zzz}]\n"
    assert problems(source) == [
        "t.yaml:6:14: [node 'root'] each child must be a node (a mapping with 'id' and 'type'), "
        "got 'a'",
        "t.yaml:6:31: [node 'b'] unknown node type 'Zzz' (not in the node registry)",
    ]


def test_steering_profiles_are_validated() -> None:
    source = HEAD + (
        "root: {id: a, type: Mock, params: {statuses: [SUCCESS]}}\n"
        "steering:\n"
        "  calm:\n"
        "    combiner: running_sum\n"
        "    behaviours:\n"
        "      - {type: wandr, weight: 1.0}\n"
    )
    assert problems(source) == [
        "t.yaml:8:16: unknown steering behaviour 'wandr' (did you mean 'wander'?)"
    ]


def test_steering_must_be_a_mapping() -> None:
    source = HEAD + "root: {id: a, type: Mock, params: {statuses: [SUCCESS]}}\nsteering: [a]\n"
    assert one(source) == "t.yaml:4:11: 'steering' must be a mapping of profile names"


def test_problems_carry_node_id_and_field() -> None:
    with pytest.raises(LoadError) as info:
        loads_tree(
            HEAD + "root: {id: a, type: Retry, params: {attempts: x}, children: "
            "[{id: b, type: Mock, params: {statuses: [SUCCESS]}}]}\n",
            REGISTRY,
            "t.yaml",
        )
    (problem,) = info.value.problems
    assert (problem.node_id, problem.field, problem.line, problem.column) == (
        "a",
        "params.attempts",
        3,
        47,
    )


def test_failed_load_leaves_the_file_untouched(tmp_path: Path) -> None:
    path = tmp_path / "t.yaml"
    data = (HEAD + "root: {id: a, type: Nope}\n").encode()
    path.write_bytes(data)
    before = path.stat().st_mtime_ns
    with pytest.raises(LoadError):
        load_tree(path, REGISTRY)
    assert path.read_bytes() == data and path.stat().st_mtime_ns == before
    assert [p.name for p in tmp_path.iterdir()] == ["t.yaml"]


def test_numbers_too_large_for_the_registry() -> None:
    big = "1" + "0" * 400
    source = HEAD + (
        f"root: {{id: r, type: RandomSelector, params: {{weights: [1, {big}]}}, children: "
        "[{id: m, type: Retry, params: {attempts: -" + big + "}, children: "
        "[{id: k, type: Mock, params: {statuses: [SUCCESS]}}]}]}\n"
    )
    assert problems(source) == [
        "t.yaml:3:55: [node 'r'] 'weights' is too large a number",
        "t.yaml:3:515: [node 'm'] 'attempts' is too large a number",
    ]
