"""The one field checker and its number rule: finite, fits a float, inside the range.

NaN slipped through range checks written as ``v < lo or v > hi``; here every format's
number goes through :func:`btstudio.yamlio.within`, so NaN, ±inf and ints beyond a
float's range are refused, each with one located line.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from btstudio.anim.spine_params import SpineParams
from btstudio.engine.user_events import parse_events
from btstudio.steering.profile_file import parse_profiles
from btstudio.yamlio import FieldChecker, LoadError, Section, is_number, loads_located, within
from btstudio.yamlio.fields import range_text, type_name, value_at

ROOT = Path(__file__).resolve().parents[2]
HUGE = "1" + "0" * 400  # an int YAML reads exactly; no float holds it


@pytest.mark.parametrize(
    ("value", "expected"),
    [
        (0, True),
        (-2.5, True),
        (1e308, True),
        (10**308, True),
        (10**400, False),
        (float("nan"), False),
        (float("inf"), False),
        (float("-inf"), False),
        (True, False),
        ("1", False),
        (None, False),
    ],
)
def test_is_number(value: object, expected: bool) -> None:
    assert is_number(value) is expected


def test_within_is_never_true_for_nan_and_respects_open_bounds() -> None:
    nan = float("nan")
    assert not within(nan) and not within(nan, 0.0, 1.0)
    assert within(0.0, 0.0, 1.0) and not within(0.0, 0.0, 1.0, lo_open=True)
    assert within(1.0, 0.0, 1.0) and not within(1.0000001, 0.0, 1.0)
    assert within(-1e300) and not within(10**400, 0.0)
    assert range_text(0.0, None, lo_open=True) == "(0, inf]"
    assert type_name(None) == "nothing (null)" and type_name(True) == "a boolean"


def test_field_checker_refuses_non_finite_numbers_located() -> None:
    located = loads_located(f"a: .nan\nb: -.inf\nc: {HUGE}\nd: 2\n", "f.yaml")
    check = FieldChecker(located)
    assert [check.number((k,), k, minimum=0) for k in "abcd"] == [None, None, None, 2.0]
    assert [str(p) for p in check.problems] == [
        "f.yaml:1:4: a must be a number, got nan",
        "f.yaml:2:4: b must be a number, got -inf",
        f"f.yaml:3:4: c must be a number, got {HUGE}",
    ]
    assert check.integer(("d",), "d", maximum=1) is None
    assert str(check.problems[-1]) == "f.yaml:4:4: d must be <= 1, got 2"


def test_section_shares_the_checkers_problems_and_rule() -> None:
    located = loads_located("s:\n  x: .nan\n  inner: {y: [0.5, .inf]}\n  z: 3\n", "s.yaml")
    check = FieldChecker(located)
    section = check.section(("s",), ["x", "inner", "z"])
    assert section.number("x", 1.0, 0.0, 2.0) == 1.0
    assert section.sub("inner", ["y"]).numbers("y", (0.0,), 0.0, 1.0) == (0.0,)
    assert section.integer("z", 0, 0, 5) == 3
    assert isinstance(section, Section) and section.problems is check.problems
    assert [str(p) for p in check.problems] == [
        "s.yaml:2:6: 's.x' must be a number, got nan",
        "s.yaml:3:20: 's.inner.y[1]' must be a number in [0, 1], got inf",
    ]
    assert value_at(located, ("s", "inner", "y", 1)) == float("inf")
    assert value_at(located, ("s", "missing", 0)) is None


def test_spine_numbers_refuse_nan() -> None:
    located = loads_located("spine:\n  stiffness: .nan\n", "sp.yaml")
    _, problems = SpineParams.from_mapping(located, ("spine",))
    assert [str(p) for p in problems] == [
        "sp.yaml:2:14: 'spine.stiffness' must be a number, got nan"
    ]


@pytest.mark.parametrize("key", ["weight", "accumulator", "probability"])
def test_a_nan_steering_row_value_is_refused(key: str) -> None:
    text = f"steering:\n  calm:\n    behaviours:\n      - {{type: wander, {key}: .nan}}\n"
    profiles, problems = parse_profiles(loads_located(text, "t.yaml"), ("steering",))
    assert profiles == {}
    column = 26 + len(key)
    assert len(problems) == 1
    assert str(problems[0]).startswith(f"t.yaml:4:{column}: '{key}' must be ")
    assert str(problems[0]).endswith(", got nan")


def test_events_refuse_nan_and_overflowing_numbers_located() -> None:
    text = (
        "- {time: .nan, type: tap, point: [0.1, 0.1, 0.1]}\n"
        f"- {{time: {HUGE}, type: tap, point: [0.1, 0.1, 0.1]}}\n"
        "- {time: 1, type: tap, point: [0.1, 0.1, 0.1], strength: .nan}\n"
        "- {time: 1, type: drop_food, point: [0.1, .inf, 0.1]}\n"
    )
    events, problems = parse_events(loads_located(text, "e.yaml"), 0.02)
    assert events == []
    assert [str(p) for p in problems] == [
        "e.yaml:1:10: event 'time' must be a number in [0, 10000000] s, got nan",
        f"e.yaml:2:10: event 'time' must be a number in [0, 10000000] s, got a {len(HUGE)}-digit"
        " number",
        "e.yaml:3:58: 'strength' must be a number in (0, 10], got nan",
        "e.yaml:4:37: event 'point' must be [x, y, z] in metres",
    ]


def test_scalars_follow_the_yaml_1_2_core_schema() -> None:
    text = "a: 1e-05\nb: yes\nc: on\nd: Off\ne: 010\nf: 1_000\ng: TRUE\nh: ~\ni: 0x1F\n"
    assert loads_located(text, "c.yaml").data == {
        "a": 1e-05,
        "b": "yes",
        "c": "on",
        "d": "Off",
        "e": 10,
        "f": "1_000",
        "g": True,
        "h": None,
        "i": 31,
    }
    with pytest.raises(LoadError) as caught:
        loads_located("a: !!bool yes\n", "c.yaml")
    assert caught.value.lines() == ["c.yaml:1:4: 'yes' is not a valid '!!bool'"]


def test_any_json_file_reads_as_json_means_it() -> None:
    value = {"events": [{"time": 1e-05, "point": [0.5, -0.0, 1e22], "n": 3, "ok": True}]}
    text = json.dumps(value, indent=1)
    assert loads_located(text, "e.json").data == json.loads(text) == value
    schema = (ROOT / "btstudio" / "doc" / "tree_schema.json").read_text(encoding="utf-8")
    assert loads_located(schema, "s.json").data == json.loads(schema)


@pytest.mark.parametrize(
    "path",
    sorted((ROOT / "trees").glob("*.yaml"))
    + sorted((ROOT / "species").glob("*.yaml"))
    + sorted((ROOT / "resources").rglob("*.yaml")),
    ids=lambda p: p.name,
)
def test_every_shipped_file_keeps_its_meaning(path: Path) -> None:
    """YAML 1.1 (PyYAML's safe loader, on the same libyaml parser as ours) and the 1.2
    core schema agree on every shipped file."""
    text = path.read_text(encoding="utf-8")
    loader = getattr(yaml, "CSafeLoader", yaml.SafeLoader)
    assert loads_located(text, path.name).data == yaml.load(text, Loader=loader)
