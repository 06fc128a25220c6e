"""``btstudio schema``: prints the generated JSON Schema, sorted and indented."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from btstudio.cli.main import main
from btstudio.doc.tree_file import SCHEMA_PATH, schema_text, tree_schema
from btstudio.engine.node_types import make_registry


def test_prints_the_schema(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schema"]) == 0
    out, err = capsys.readouterr()
    assert err == ""
    assert out == schema_text(tree_schema(make_registry()))
    assert out == SCHEMA_PATH.read_text(encoding="utf-8")
    schema = json.loads(out)
    assert schema["$schema"] == "https://json-schema.org/draft/2020-12/schema"
    assert out == json.dumps(schema, indent=2, sort_keys=True, ensure_ascii=False) + "\n"


def test_output_option_writes_the_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "schema.json"
    assert main(["schema", "--output", str(target)]) == 0
    assert capsys.readouterr() == ("", "")
    assert target.read_text(encoding="utf-8") == SCHEMA_PATH.read_text(encoding="utf-8")


def test_unwritable_output_is_one_line(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["schema", "--output", str(tmp_path)]) == 1  # a folder, not a file
    message = f"btstudio schema: cannot write '{tmp_path}': Is a directory\n"
    assert capsys.readouterr() == ("", message)
    assert list(tmp_path.iterdir()) == []
