"""The format documentation in ``docs/``: its generated parts are current (node types
from the registry, species sections from the loader's declarations) and its links, and
the README's, point at files that exist."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from btstudio.doc import format_reference as ref
from btstudio.engine.node_types import make_registry

ROOT = Path(__file__).resolve().parents[2]
DOCS = ROOT / "docs"
REFRESH = "refresh it with: btstudio schema --docs docs"


def test_the_node_type_reference_is_generated_from_the_registry() -> None:
    text = (DOCS / "node-types.md").read_text(encoding="utf-8")
    assert text == ref.node_types_markdown(make_registry()), REFRESH
    for spec in make_registry():
        assert f"### `{spec.type_name}`" in text


def test_the_species_tables_of_formats_md_are_current() -> None:
    text = (DOCS / "formats.md").read_text(encoding="utf-8")
    assert ref.with_generated(text, ref.species_sections_markdown()) == text, REFRESH
    assert "| `hunger_rate` |" in text


@pytest.mark.parametrize("page", ["README.md", "docs/formats.md", "docs/node-types.md"])
def test_relative_links_resolve(page: str) -> None:
    path = ROOT / page
    links = re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", path.read_text(encoding="utf-8"))
    assert links
    missing = [link for link in links if not (path.parent / link).exists()]
    assert missing == []


def test_the_readme_links_the_format_documentation() -> None:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    assert "](docs/formats.md)" in readme and "](docs/node-types.md)" in readme


def test_btstudio_schema_docs_refreshes_both_files(tmp_path: Path) -> None:
    from btstudio.cli.main import main

    formats = tmp_path / "formats.md"
    formats.write_text(f"# x\n\n{ref.BEGIN}\nold\n{ref.END}\n\nend\n")
    assert main(["schema", "--docs", str(tmp_path)]) == 0
    assert (tmp_path / "node-types.md").read_text() == ref.node_types_markdown(make_registry())
    text = formats.read_text()
    assert text.startswith(f"# x\n\n{ref.BEGIN}\n\n`physics:`") and text.endswith(
        f"{ref.END}\n\nend\n"
    )
