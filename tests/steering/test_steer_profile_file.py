"""The steering: section: parsing, located errors, round trip, catalogue consistency."""

from __future__ import annotations

import pytest

from btstudio.registry import ParamSpec
from btstudio.steering import BEHAVIOURS, default_profiles, parse_profiles, profiles_to_data
from btstudio.steering.behaviours import IMPLEMENTATIONS
from btstudio.yamlio import loads_located

GOOD = """\
steering:
  school:
    combiner: running_sum
    max_force: 0.8
    behaviours:
      - {type: containment, weight: 1.0, accumulator: 0.3, feeler_length: 0.05}
      - {type: separation, weight: 1.5, radius: 0.08, fov_deg: 150}
      - {type: cohesion, weight: 0.5, radius: 0.4, fov_deg: 120}
  jitter:
    combiner: dithering
    behaviours:
      - {type: wander, probability: 0.7}
"""


def _parse(text: str):
    located = loads_located(text, "t.yaml")
    return parse_profiles(located, ("steering",))


def test_valid_profiles_parse_with_defaults_filled_in() -> None:
    profiles, problems = _parse(GOOD)
    assert problems == []
    school = profiles["school"]
    assert school.combiner == "running_sum" and school.max_force == 0.8
    assert [e.type for e in school.behaviours] == ["containment", "separation", "cohesion"]
    assert school.behaviours[0].accumulator == 0.3
    assert school.behaviours[0].param("feeler_length") == 0.05
    assert school.behaviours[0].param("look_ahead") == 0.5  # catalogue default
    assert school.behaviours[1].param("fov_deg") == 150.0
    assert school.neighbour_radius() == 0.4
    assert profiles["jitter"].behaviours[0].probability == 0.7


def test_round_trip_through_plain_data() -> None:
    profiles, _ = _parse(GOOD)
    import yaml

    text = yaml.safe_dump({"steering": profiles_to_data(profiles)}, sort_keys=False)
    again, problems = _parse(text)
    assert problems == []
    assert again == profiles


def test_default_profiles_round_trip() -> None:
    import yaml

    profiles = default_profiles()
    text = yaml.safe_dump({"steering": profiles_to_data(profiles)}, sort_keys=False)
    again, problems = _parse(text)
    assert problems == [] and again == profiles


BAD = [
    (
        "      - {type: sepration}\n",
        "4:16: unknown steering behaviour 'sepration' (did you mean 'separation'?)",
    ),
    ("      - {type: wander, accumulator: 0}\n", "4:37: 'accumulator' must be > 0 and <= 1, got 0"),
    ("      - {type: wander, weight: -1}\n", "4:32: 'weight' must be 0 .. 1000, got -1"),
    (
        "      - {type: wander, radious: 2}\n",
        "4:24: unknown parameter 'radious' for 'wander' (did you mean 'radius'?)",
    ),
    ("      - {type: cohesion, fov_deg: 400}\n", "4:35: 'fov_deg' must be 0 .. 360, got 400"),
    ("      - {type: cohesion, radius: near}\n", "4:34: 'radius' must be a number, got 'near'"),
    ("      - wander\n", "4:9: a behaviour entry must be a mapping with 'type'"),
    ("      - {weight: 1}\n", "4:9: behaviour entry is missing 'type'"),
]


@pytest.mark.parametrize(("row", "message"), BAD)
def test_located_errors(row: str, message: str) -> None:
    text = "steering:\n  p:\n    behaviours:\n" + row
    profiles, problems = _parse(text)
    assert profiles == {}
    assert [str(p) for p in problems] == [f"t.yaml:{message}"]


def test_profile_level_errors() -> None:
    text = (
        "steering:\n  p:\n    combiner: average\n    max_force: 0\n    speed: 2\n"
        "    behaviours: []\n  q:\n    behaviours:\n      - {type: wander}\n"
        "      - {type: wander}\n"
    )
    profiles, problems = _parse(text)
    assert list(profiles) == []
    got = [str(p) for p in problems]
    assert "t.yaml:5:5: unknown key 'speed' in steering profile 'p'" in got
    assert (
        "t.yaml:3:15: combiner must be one of running_sum, weighted_sum, dithering, got 'average'"
    ) in got
    assert "t.yaml:4:16: max_force must be a number > 0 and <= 100, got 0" in got
    assert "t.yaml:6:17: 'behaviours' must be a non-empty list" in got
    assert (
        "t.yaml:10:16: behaviour 'wander' appears twice in profile 'q' (first as entry 1)"
    ) in got


def test_catalogue_describes_every_implemented_behaviour() -> None:
    assert set(BEHAVIOURS) == set(IMPLEMENTATIONS)
    for spec in BEHAVIOURS.values():
        assert spec.doc and 0 < spec.accumulator <= 1 and spec.weight >= 0
        for p in spec.params:
            assert isinstance(p, ParamSpec) and p.doc
            if p.default is not None:
                assert p.check(p.default) == p.default
