"""Helpers of the SubTree tests: write small tree files into a temporary folder."""

from __future__ import annotations

from pathlib import Path

HEAD = "btstudio: tree/1\n"


def write(folder: Path, name: str, body: str, tree_name: str | None = None) -> Path:
    """Write ``folder/name`` as a tree file named ``tree_name`` (default: the file stem)."""
    path = folder / name
    path.parent.mkdir(parents=True, exist_ok=True)
    title = tree_name or Path(name).stem
    path.write_text(HEAD + f"name: {title}\n" + body, encoding="utf-8")
    return path
