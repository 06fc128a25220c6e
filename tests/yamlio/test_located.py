"""Safe located YAML: plain data with positions; hostile input refused, never executed."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.yamlio import LoadError, Problem, atomic_write_text, load_located, loads_located
from btstudio.yamlio import located as located_module


def _problem(source: str | bytes) -> str:
    with pytest.raises(LoadError) as info:
        loads_located(source, "f.yaml")
    assert len(info.value.problems) == 1
    return str(info.value.problems[0])


def test_plain_data_and_marks() -> None:
    doc = loads_located("a: 1\nb: [x, {c: true, d: 1.5}]\nwhen: 2001-12-14\n", "f.yaml")
    assert doc.data == {"a": 1, "b": ["x", {"c": True, "d": 1.5}], "when": "2001-12-14"}
    assert doc.marks[("b", 1, "d")] == (2, 21)
    assert doc.key_marks[("b", 1, "c")] == (2, 9)
    assert doc.where(("b", 1, "missing")) == (2, 8)
    assert doc.problem(("a",), "bad", key=True) == Problem("f.yaml", 1, 1, "bad")


def test_sub_view_has_relative_marks() -> None:
    doc = loads_located("a:\n  b: [1, 2]\n", "f.yaml")
    sub = doc.sub(("a",))
    assert sub.data == {"b": [1, 2]}
    assert sub.marks[("b", 1)] == (2, 10)


def test_empty_document_is_none() -> None:
    assert loads_located("", "f.yaml").data is None


def test_non_ascii_columns_count_characters() -> None:
    doc = loads_located("ä: [ü, x]\n", "f.yaml")
    assert doc.marks[("ä", 1)] == (1, 8)


@pytest.mark.parametrize(
    ("source", "expected"),
    [
        ("a: &x [1]\nb: *x\n", "f.yaml:1:4: YAML anchor '&x' is not allowed"),
        ("<<: {a: 1}\n", "f.yaml:1:1: YAML merge keys '<<' are not allowed"),
        ("a: 1\nb: 2\na: 3\n", "f.yaml:3:1: duplicate key 'a' (first given on line 1)"),
        ("? [a]\n: 1\n", "f.yaml:1:3: mapping keys must be plain scalars"),
        ("a: !custom x\n", "f.yaml:1:4: tag '!custom' is not allowed (plain YAML data only)"),
        ("--- a\n--- b\n", "f.yaml:2:1: expected one YAML document, found several"),
        ("\tfoo: 1\n", "f.yaml:1:1: tab character found; YAML indentation must use spaces"),
        ("a: @x\n", "f.yaml:1:4: invalid YAML: character '@' cannot start any token"),
        ("a: 1\nb: x\x07y\n", "f.yaml:2:5: invalid YAML: character U+0007 is not allowed"),
        ("\x00", "f.yaml:1:1: invalid YAML: character U+0000 is not allowed"),
    ],
)
def test_refusals_are_located(source: str, expected: str) -> None:
    assert _problem(source) == expected


def test_invalid_utf8_is_located() -> None:
    assert _problem(b"name: ok\nx: caf\xe9\n") == (
        "f.yaml:2:7: invalid UTF-8 byte 0xe9; files must be UTF-8"
    )


def test_overlong_number_is_a_clean_error() -> None:
    assert _problem("a: " + "9" * 5000 + "\n") == (
        "f.yaml:1:4: cannot read the number '99999999999999999999...'"
    )


def test_utf16_is_named() -> None:
    assert _problem("a: 1\n".encode("utf-16")) == (
        "f.yaml:1:1: file is UTF-16 encoded; files must be UTF-8"
    )


def test_bom_is_accepted() -> None:
    assert loads_located("\ufeffa: 1\n".encode(), "f.yaml").data == {"a": 1}


def test_billion_laughs_refused_at_first_anchor() -> None:
    lines = ['a0: &a0 ["lol","lol","lol","lol","lol","lol","lol","lol","lol"]']
    for i in range(1, 10):
        refs = ",".join([f"*a{i - 1}"] * 9)
        lines.append(f"a{i}: &a{i} [{refs}]")
    assert _problem("\n".join(lines) + "\n") == "f.yaml:1:5: YAML anchor '&a0' is not allowed"


@pytest.mark.parametrize("opener", ["[", "{a: ", "- "])
def test_3000_deep_nesting_refused(opener: str) -> None:
    message = _problem(opener * 3000 + "x")
    assert message.endswith(f"nesting deeper than {located_module.MAX_DEPTH} levels")


def test_block_nesting_over_limit_is_refused_at_its_line() -> None:
    depth = located_module.MAX_DEPTH + 1
    source = "".join("  " * i + "k:\n" for i in range(depth)) + "  " * depth + "v\n"
    assert _problem(source) == (
        f"f.yaml:{depth}:{2 * depth - 1}: nesting deeper than {located_module.MAX_DEPTH} levels"
    )


@pytest.mark.parametrize(
    "payload",
    [
        "!!python/object/apply:os.system ['touch {marker}']",
        "!!python/object/new:os.system ['touch {marker}']",
        "!!python/object:os.system {{}}",
        "!!python/name:os.system",
        "!!python/module:os",
    ],
)
def test_python_tags_are_never_executed(tmp_path: Path, payload: str) -> None:
    marker = tmp_path / "pwned"
    source = "x: " + payload.format(marker=marker) + "\n"
    message = _problem(source)
    assert message.startswith("f.yaml:1:4: tag '!!python/")
    assert message.endswith("is not allowed (plain YAML data only)")
    assert not marker.exists()


def test_too_many_nodes_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(located_module, "MAX_EVENTS", 100)
    message = _problem("[" + ",".join(["1"] * 200) + "]")
    assert message == "f.yaml:1:196: file has more than 100 YAML nodes"


def test_huge_file_refused_before_reading(tmp_path: Path) -> None:
    path = tmp_path / "huge.yaml"
    path.write_bytes(b"#" * (located_module.MAX_BYTES + 1))
    with pytest.raises(LoadError) as info:
        load_located(path)
    assert info.value.lines() == [
        f"{path}:0:0: file is {located_module.MAX_BYTES + 1} bytes; "
        f"at most {located_module.MAX_BYTES} are accepted"
    ]


def test_huge_string_refused() -> None:
    assert _problem("#" * (located_module.MAX_BYTES + 1)) == (
        f"f.yaml:0:0: input over {located_module.MAX_BYTES} bytes is not accepted"
    )


def test_missing_file_and_directory(tmp_path: Path) -> None:
    with pytest.raises(LoadError) as info:
        load_located(tmp_path / "nope.yaml", "nope.yaml")
    assert info.value.lines() == ["nope.yaml:0:0: cannot read file: No such file or directory"]
    with pytest.raises(LoadError) as info:
        load_located(tmp_path, "dir")
    assert info.value.lines() == ["dir:0:0: cannot read file: it is a directory"]


def test_problem_text_names_node() -> None:
    assert str(Problem("t.yaml", 3, 5, "bad", "flee")) == "t.yaml:3:5: [node 'flee'] bad"


def test_atomic_write_replaces_content(tmp_path: Path) -> None:
    path = tmp_path / "sub" / "t.yaml"
    atomic_write_text(path, "a: 1\n")
    atomic_write_text(path, "a: 2\n")
    assert path.read_text() == "a: 2\n"
    assert [p.name for p in path.parent.iterdir()] == ["t.yaml"]


def test_raw_text_of_implicit_booleans_and_nulls() -> None:
    doc = loads_located("a: True\nb:\nc: [~, 1, 'on', FALSE, off]\n", "f.yaml")
    assert doc.data == {"a": True, "b": None, "c": [None, 1, "on", False, "off"]}
    assert doc.raw == {("a",): "True", ("b",): "(empty)", ("c", 0): "~", ("c", 3): "FALSE"}
    assert [doc.as_written(p) for p in [("a",), ("c", 1), ("c", 2), ("zz",)]] == [
        "True",
        "1",
        "'on'",
        "?",
    ]
    assert doc.sub(("c",)).raw == {(0,): "~", (3,): "FALSE"}


def test_problem_field_is_kept() -> None:
    doc = loads_located("a: 1\n", "f.yaml")
    problem = doc.problem(("a",), "bad", node_id="n", field="params.a")
    assert (problem.line, problem.column, problem.node_id, problem.field) == (1, 4, "n", "params.a")
