"""Species files: the shipped ones load and validate; bad input gives located messages."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.cli.main import main
from btstudio.fish.species import load_species, load_species_dir, species_physics
from btstudio.yamlio import LoadError

ROOT = Path(__file__).resolve().parents[2]
GOOD = (ROOT / "species" / "neon_tetra.yaml").read_text(encoding="utf-8")


def test_the_shipped_species_cover_the_required_ways_of_life() -> None:
    species = load_species_dir(ROOT / "species")
    assert len(species) >= 5
    tetra, loach = species["neon_tetra"], species["kuhli_loach"]
    assert tetra.schooling["schools"] and tetra.depth_band[0] >= 0.3
    assert loach.depth_band[1] <= 0.2 and loach.rest_kind in ("crevice", "bottom")
    nocturnal = [s for s in species.values() if not s.is_active_hour(12) and s.is_active_hour(0)]
    assert nocturnal
    assert any(s.rivalry["territorial"] for s in species.values())
    for s in species.values():
        phys = species_physics(s)
        assert phys.max_speed > 0 and phys.body_length == s.physics["body_length"]
        assert s.appearance.get("plan")
        assert 5 <= s.spine.segments <= 10


def test_btstudio_validate_accepts_the_species_folder(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["validate", str(ROOT / "species")]) == 0
    assert capsys.readouterr().out == ""


@pytest.mark.parametrize(
    ("old", "new", "message"),
    [
        ("max_speed: 0.16", "max_speed: fast", "physics: 'max_speed' must be a number, got 'fast'"),
        (
            "depth_band: [40, 90]",
            "depth_band: [90, 40]",
            "'depth_band' must be [low, high] with low <= high",
        ),
        (
            "rest: {kind: plants}",
            "rest: {kind: sofa}",
            "rest: 'kind' must be one of bottom, plants, crevice, shade, surface, stone, "
            "got 'sofa'",
        ),
        (
            "schedule: {active: [7.5, 20.5]}",
            "schedule: {active: [7.5, 25]}",
            "'schedule.active' values must be 0 .. 24",
        ),
        ("hunger_rate: 0.004", "hunger_rat: 0.004", "unknown key 'hunger_rat' in needs"),
        ("btstudio: species/1", "btstudio: species/9", "'species/9'"),
    ],
)
def test_bad_species_files_give_located_one_line_messages(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], old: str, new: str, message: str
) -> None:
    assert old in GOOD
    text = GOOD.replace(old, new)
    path = tmp_path / "bad.yaml"
    path.write_text(text, encoding="utf-8")
    with pytest.raises(LoadError) as err:
        load_species(path)
    line = next(
        i
        for i, t in enumerate(text.splitlines(), 1)
        if new.split(":")[0].strip() in t and new.split(":")[1].strip()[:3] in t
    )
    first = err.value.problems[0]
    assert first.line == line and message in first.message
    assert main(["validate", str(path)]) == 1
    out = capsys.readouterr().out.strip().splitlines()
    assert out[0].startswith(f"{path}:{line}:") and message in out[0]


def test_an_unknown_appearance_plan_is_reported_by_validate(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "odd.yaml"
    path.write_text(GOOD.replace("plan: tetra", "plan: whale"), encoding="utf-8")
    assert main(["validate", str(path)]) == 1
    out = capsys.readouterr().out
    assert "unknown body plan 'whale'" in out
