"""Located validation of the ``appearance:`` section of species files."""

from __future__ import annotations

from pathlib import Path

from btstudio.render.fish_shape import FishShape, check_appearance
from btstudio.yamlio import load_located, loads_located

ROOT = Path(__file__).resolve().parents[2]


def test_shipped_species_appearances_are_valid() -> None:
    for path in sorted((ROOT / "species").glob("*.yaml")):
        located = load_located(path)
        assert check_appearance(located) == [], path
        FishShape.from_mapping(located.data.get("appearance"))


def test_bad_appearance_gives_located_messages() -> None:
    text = (
        "btstudio: species/1\n"
        "name: x\n"
        "appearance:\n"
        "  plan: tetr\n"
        "  height: 3\n"
        "  back: [1, 2]\n"
        "  caudal: {lenght: 0.2}\n"
        "  patches:\n"
        "    - {colour: [1, 0, 0], t: [0.8, 0.2]}\n"
        "  glow: 1\n"
    )
    messages = [str(p) for p in check_appearance(loads_located(text, "f.yaml"))]
    assert messages == [
        "f.yaml:4:9: unknown body plan 'tetr' "
        "(known: catfish, cichlid, danio, default, livebearer, loach, tetra)",
        "f.yaml:5:11: 'height' must be a number in 0.02..1.5",
        "f.yaml:6:9: a colour must be [r, g, b] with each value in 0..1",
        "f.yaml:7:12: unknown appearance key 'lenght' (did you mean 'length'?)",
        "f.yaml:9:30: expected [from, to] with 0 <= from <= to <= 1",
        "f.yaml:10:3: unknown appearance key 'glow' (expected one of: plan, height, width, hump, "
        "flat_belly, back, belly, fins, patches, caudal, dorsal, anal, pectoral)",
    ]


def test_missing_or_empty_appearance_is_fine() -> None:
    assert check_appearance(loads_located("name: x\n", "f.yaml")) == []
    assert check_appearance(loads_located("appearance:\n", "f.yaml")) == []
