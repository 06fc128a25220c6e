"""The documented limits (btstudio/yamlio/limits.py): sizes and counts beyond them are
refused with one located line naming the field, the range and the value."""

from __future__ import annotations

from pathlib import Path

import pytest

from btstudio.engine.user_events import parse_events
from btstudio.sim.aquarium_file import parse_aquarium
from btstudio.yamlio import limits, loads_located

HEAD = "btstudio: aquarium/1\nname: t\n"
TANK = "tank: {width: 1, height: 0.5, depth: 0.5}\n"


def _aquarium_lines(text: str) -> list[str]:
    aquarium, problems = parse_aquarium(loads_located(text, "t.yaml"))
    assert aquarium is None
    return [str(p) for p in problems]


@pytest.mark.parametrize(
    ("count", "message"),
    [
        ("10000000", "'count' must be a whole number in [0, 10000] fish, got 10000000"),
        ("1e30", "'count' must be a whole number in [0, 10000] fish, got 1e+30"),
        ("10001", "'count' must be a whole number in [0, 10000] fish, got 10001"),
        ("2.5", "'count' must be a whole number in [0, 10000] fish, got 2.5"),
    ],
)
def test_a_fish_count_beyond_the_maximum_is_refused_located(count: str, message: str) -> None:
    text = HEAD + TANK + f"population:\n  - {{species: neon_tetra, count: {count}}}\n"
    assert _aquarium_lines(text) == [f"t.yaml:5:34: {message}"]


def test_the_whole_population_is_bounded_too() -> None:
    rows = "".join(f"  - {{species: neon_tetra, count: {n}}}\n" for n in (6000, 4000, 1))
    assert _aquarium_lines(HEAD + TANK + "population:\n" + rows) == [
        "t.yaml:5:3: the population has 10001 fish; at most 10000 (fish per aquarium)"
    ]


@pytest.mark.parametrize(
    ("tank", "column", "shown"),
    [
        ("{width: 1e-300, height: 0.5, depth: 0.5}", 15, "1e-300"),
        ("{width: 0.05, height: 0.5, depth: 0.5}", 15, "0.05"),
        ("{width: 1, height: 0.5, depth: 1e6}", 38, "1e+06"),
    ],
)
def test_tanks_outside_the_size_range_are_refused(tank: str, column: int, shown: str) -> None:
    axis = "width" if column == 15 else "depth"
    assert _aquarium_lines(HEAD + f"tank: {tank}\n") == [
        f"t.yaml:3:{column}: tank {axis} must be a number in [0.1, 100] m, got {shown}"
    ]


def test_dt_and_seed_are_bounded() -> None:
    assert _aquarium_lines(HEAD + TANK + "dt: 1e-9\nseed: 1" + "0" * 30 + "\n") == [
        "t.yaml:5:7: 'seed' must be a whole number in [0, 9223372036854775807], got a "
        "31-digit number",
        "t.yaml:4:5: 'dt' must be a number in [0.0001, 1] s, got 1e-09",
    ]


EVENT = "- {time: 1, type: tap, point: [0.5, 0.2, 0.4]"


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (
            "- {time: 1.0e+308, type: tap, point: [0, 0, 0]}",
            "e.yaml:1:10: event 'time' must be a number in [0, 10000000] s, got 1e+308",
        ),
        (
            "- {time: " + "9" * 400 + ", type: tap, point: [0, 0, 0]}",
            "e.yaml:1:10: event 'time' must be a number in [0, 10000000] s, got a 400-digit number",
        ),
        (
            EVENT + ", strength: " + "9" * 400 + "}",
            "e.yaml:1:58: 'strength' must be a number in (0, 10], got a 400-digit number",
        ),
        (
            EVENT + ", strength: 100}",
            "e.yaml:1:58: 'strength' must be a number in (0, 10], got 100",
        ),
        (
            "- {time: 1, type: drop_food, point: [0, 1e300, 0]}",
            "e.yaml:1:41: event 'point' y must be a number in [-1000, 1000] m, got 1e+300",
        ),
        (
            "- {time: 1, type: drop_food, point: [0, 0, 0], count: 1001}",
            "e.yaml:1:55: 'count' must be a whole number in [1, 1000] pellets, got 1001",
        ),
    ],
)
def test_event_numbers_beyond_their_limits_are_located(text: str, message: str) -> None:
    events, problems = parse_events(loads_located(text, "e.yaml"), 1 / 30)
    assert events == [] and [str(p) for p in problems] == [message]


def test_an_events_file_has_at_most_events_max_events() -> None:
    one = "- {time: 1, type: tap, point: [0, 0, 0]}\n"
    events, problems = parse_events(loads_located(one * (limits.EVENTS_MAX + 1), "e.yaml"), 0.1)
    assert events == []
    assert [str(p) for p in problems] == [
        "e.yaml:1:1: the file has 5001 events; at most 5000 per file"
    ]
    events, problems = parse_events(loads_located(one * 3, "e.yaml"), 0.1)
    assert len(events) == 3 and problems == []


def test_limits_are_registered_once_with_sane_ranges() -> None:
    assert limits.LIMITS["fish"] is limits.FISH and limits.FISH_MAX == 10_000
    for item in limits.LIMITS.values():
        assert item.low <= item.high and item.where, item.key
        assert item.contains(item.high) and not item.contains(item.high * 2 + 1)
        assert not item.contains(float("nan")) and not item.contains(float("inf"))
    with pytest.raises(ValueError, match="declared twice"):
        limits.count("fish", 1, "fish", "again")


def test_formats_md_lists_every_limit() -> None:
    text = (Path(__file__).resolve().parents[2] / "docs" / "formats.md").read_text("utf-8")
    for item in limits.LIMITS.values():
        assert f"| `{item.key}` | " in text
    from btstudio.doc.format_reference import refresh_formats

    assert refresh_formats(text) == text, "refresh it with: btstudio schema --docs docs"


@pytest.mark.parametrize(
    ("value", "message"),
    [
        ("1e300", "'radius' must be 0.001 .. 0.25, got 1e+300"),
        ("0.3", "'radius' must be 0.001 .. 0.25, got 0.3"),
        ("0", "'radius' must be 0.001 .. 0.25, got 0"),
    ],
)
def test_species_radius_is_in_a_physical_range(value: str, message: str) -> None:
    from btstudio.fish.species import parse_species

    root = Path(__file__).resolve().parents[2]
    text = (root / "species" / "neon_tetra.yaml").read_text(encoding="utf-8")
    line = next(i for i, ln in enumerate(text.splitlines(), 1) if "radius: 0.007}" in ln)
    column = text.splitlines()[line - 1].index("radius: 0.007}") + len("radius: ") + 1
    text = text.replace("radius: 0.007}", f"radius: {value}}}")
    species, problems = parse_species(loads_located(text, "s.yaml"))
    expected = f"s.yaml:{line}:{column}: physics: {message}"
    assert species is None and [str(p) for p in problems] == [expected]
