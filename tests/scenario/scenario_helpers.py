"""Small scenario files written into a test's folder (the aquarium is the shipped one)."""

from __future__ import annotations

from pathlib import Path

ONLY_TETRAS = (
    "{neon_tetra: 6, kuhli_loach: 0, bristlenose_pleco: 0, ram_cichlid: 0, dwarf_gourami: 0}"
)


def write_scenario(folder: Path, body: str, name: str = "s.yaml") -> Path:
    """A scenario file with the header (the shipped aquarium by default), then ``body``."""
    path = folder / name
    path.write_text(f"btstudio: scenario/1\nname: {path.stem}\n" + body, encoding="utf-8")
    return path
