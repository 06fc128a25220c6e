"""Species ``spine:`` and ``fins:`` sections: defaults, round trip, located problems."""

from __future__ import annotations

import pytest

from btstudio.anim.fins import FinParams
from btstudio.anim.spine_params import SpineParams, default_bones
from btstudio.yamlio import loads_located


def _load(text: str):
    return loads_located(text, "species/neon.yaml")


def test_missing_sections_give_defaults_without_problems() -> None:
    doc = _load("name: neon\n")
    spine, p1 = SpineParams.from_mapping(doc, ("spine",))
    fins, p2 = FinParams.from_mapping(doc, ("fins",))
    assert spine == SpineParams() and fins == FinParams()
    assert p1 == [] and p2 == []


def test_values_are_read() -> None:
    doc = _load(
        "spine:\n  segments: 5\n  bones: [2, 1, 1, 1, 1]\n  mode: sine\n  stiffness: 0.4\n"
        "  smoothing: false\nfins:\n  pectoral_rate: [2, 4]\n  caudal_lag: 45\n"
    )
    spine, problems = SpineParams.from_mapping(doc, ("spine",))
    assert problems == []
    assert spine.segments == 5 and spine.mode == "sine" and spine.stiffness == 0.4
    assert spine.bones == pytest.approx((1 / 3, 1 / 6, 1 / 6, 1 / 6, 1 / 6))
    assert spine.smoothing is False
    fins, problems = FinParams.from_mapping(doc, ("fins",))
    assert problems == [] and fins.pectoral_rate == (2.0, 4.0) and fins.caudal_lag == 45.0


def test_round_trip_through_to_mapping() -> None:
    import yaml

    spine = SpineParams(segments=9, bones=default_bones(9), mode="path", blend=70.0)
    fins = FinParams(pectoral_amplitude=(30.0, 5.0))
    text = yaml.safe_dump({"spine": spine.to_mapping(), "fins": fins.to_mapping()})
    doc = _load(text)
    assert SpineParams.from_mapping(doc, ("spine",)) == (spine, [])
    assert FinParams.from_mapping(doc, ("fins",)) == (fins, [])


def test_problems_are_located_one_line_each() -> None:
    doc = _load(
        "name: neon\n"
        "spine:\n"
        "  segments: 12\n"
        "  wobble: 3\n"
        "  strouhal: fast\n"
        "  bones: [1, 1, 1]\n"
        "fins:\n"
        "  pectoral_rate: [1, 2, 3]\n"
        "  dorsal_angle: [10, 500]\n"
    )
    spine, problems = SpineParams.from_mapping(doc, ("spine",))
    lines = [str(p) for p in problems]
    assert lines == [
        "species/neon.yaml:4:3: unknown key 'wobble' in 'spine' (expected one of: segments,"
        " bones, mode, strouhal, tail_amplitude, half_amplitude_speed, max_frequency,"
        " wave_lag, tail_gain, coupling, blend, turn_blend_start, turn_blend_end,"
        " turn_blend_min, stiffness, smoothing, speed_smoothing)",
        "species/neon.yaml:3:13: 'spine.segments' must be an integer 5..10, got 12",
        "species/neon.yaml:6:10: 'spine.bones' must have 7 numbers (one per segment), got 3",
        "species/neon.yaml:5:13: 'spine.strouhal' must be a number, got 'fast'",
    ]
    assert spine == SpineParams()  # every bad value fell back to its default
    fins, problems = FinParams.from_mapping(doc, ("fins",))
    assert [str(p) for p in problems] == [
        "species/neon.yaml:8:18: 'fins.pectoral_rate' must have 2 numbers, got 3",
        "species/neon.yaml:9:22: 'fins.dorsal_angle[1]' must be a number in [0, 120], got 500",
    ]


def test_wrong_section_type_and_consistency_checks() -> None:
    doc = _load("spine: 3\n")
    _, problems = SpineParams.from_mapping(doc, ("spine",))
    assert [str(p) for p in problems] == ["species/neon.yaml:1:8: 'spine' must be a mapping"]
    doc = _load("spine:\n  segments: 5\n  wave_lag: 2.5\n  turn_blend_end: 10\n")
    _, problems = SpineParams.from_mapping(doc, ("spine",))
    assert [str(p) for p in problems] == [
        "species/neon.yaml:3:13: 'spine.wave_lag' must be below 2 cycles for 5 segments, got 2.5",
        "species/neon.yaml:4:19: 'spine.turn_blend_end' must exceed turn_blend_start (20), got 10",
    ]


def test_nested_path_for_species_lists() -> None:
    doc = _load("species:\n  - name: a\n    spine: {segments: 4}\n")
    _, problems = SpineParams.from_mapping(doc, ("species", 0, "spine"))
    assert [str(p) for p in problems] == [
        "species/neon.yaml:3:23: 'species.0.spine.segments' must be an integer 5..10, got 4"
    ]


def test_direct_construction_validates() -> None:
    with pytest.raises(ValueError):
        SpineParams(segments=11, bones=default_bones(11))
    with pytest.raises(ValueError):
        SpineParams(mode="wiggle")
