"""Combiner semantics: truncation, priority skipping per fish, accumulators, seeded dithering."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from steer_support import MF, context, world

from btstudio.steering import combiners
from btstudio.steering.behaviours import IMPLEMENTATIONS
from btstudio.steering.profile import BehaviourEntry, SteeringProfile

E = BehaviourEntry.of


@pytest.fixture
def fake(monkeypatch):
    """Replace seek / flee / wander by fixed per-fish forces and record who was computed."""
    calls: dict[str, list[list[int]]] = {"seek": [], "flee": [], "wander": []}
    table = {
        # fish 0 and 1 get different forces (in units of MF)
        "seek": np.array([[0.8, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.0, 0.0]]),
        "flee": np.array([[0.0, 0.5, 0.0], [0.0, 0.2, 0.0], [0.0, 0.0, 0.0]]),
        "wander": np.array([[0.0, 0.0, 0.3], [0.0, 0.0, 0.3], [0.0, 0.0, 0.3]]),
    }

    def make(name):
        def fn(ctx, idx, entry):
            calls[name].append(sorted(int(i) for i in idx))
            return table[name][idx] * MF

        return fn

    for name in table:
        monkeypatch.setitem(IMPLEMENTATIONS, name, make(name))
    return calls


def _combine(profile: SteeringProfile, w=None):
    w = w or world([[0.5, 0.25, 0.2]] * 3)
    ctx = context(w, debug=False)
    return combiners.combine(ctx, np.arange(3), profile), w


def _profile(combiner: str, **weights) -> SteeringProfile:
    rows = tuple(
        E(name, weight=weights.get(name, 1.0), accumulator=1.0, probability=1.0)
        for name in ("seek", "flee", "wander")
    )
    return SteeringProfile("t", rows, combiner=combiner)


def test_running_sum_skips_lower_priorities_once_the_budget_is_spent(fake) -> None:
    force, _ = _combine(_profile("running_sum"))
    # fish 0: 0.8 fits; flee 0.5 overflows -> shortened to 1 - 0.8 = 0.2; done
    assert_allclose(force[0], np.array([0.8, 0.2, 0.0]) * MF)
    # fish 1: 0.1 + 0.2 (|.| = 0.2236 < 1) then wander 0.3 fits
    assert_allclose(force[1], np.array([0.1, 0.2, 0.3]) * MF)
    assert fake["seek"] == [[0, 1, 2]]
    assert fake["flee"] == [[0, 1, 2]]
    assert fake["wander"] == [[1, 2]]  # fish 0 never computed wander


def test_running_sum_weights_scale_each_contribution(fake) -> None:
    force, _ = _combine(_profile("running_sum", seek=2.0))
    # fish 0: 1.6 > 1 -> truncated to 1 along x at once; flee and wander skipped for it
    assert_allclose(force[0], [MF, 0.0, 0.0])
    assert [0] not in fake["flee"] and 0 not in fake["flee"][0]


def test_weighted_sum_adds_all_and_truncates(fake) -> None:
    force, _ = _combine(_profile("weighted_sum", flee=2.0))
    raw = np.array([0.8, 1.0, 0.3])  # |raw| = 1.32 > 1: truncated to MF, direction kept
    assert_allclose(force[0], raw / np.linalg.norm(raw) * MF)
    assert_allclose(force[1], np.array([0.1, 0.4, 0.3]) * MF)  # |.| = 0.51: kept
    assert fake["wander"] == [[0, 1, 2]]  # every behaviour runs for every fish


def test_weighted_sum_truncation_to_profile_max_force(fake) -> None:
    rows = _profile("weighted_sum").behaviours
    profile = SteeringProfile("t", rows, combiner="weighted_sum", max_force=0.5)
    force, _ = _combine(profile)
    assert_allclose(np.linalg.norm(force[0]), 0.5 * MF)
    assert_allclose(force[1], np.array([0.1, 0.2, 0.3]) * MF)  # |.| = 0.374 < 0.5


def test_dithering_probability_one_takes_first_nonzero(fake) -> None:
    force, _ = _combine(_profile("dithering"))
    assert_allclose(force[0], [0.8 * MF, 0.0, 0.0])
    assert_allclose(force[2], [0.0, 0.0, 0.3 * MF])  # fish 2: seek, flee zero -> wander
    assert fake["flee"] == [[2]]
    assert fake["wander"] == [[2]]


def test_dithering_is_seeded_and_respects_probabilities(fake) -> None:
    rows = (
        E("seek", probability=0.5, accumulator=1.0),
        E("flee", probability=0.5, accumulator=1.0),
        E("wander", probability=1.0, accumulator=1.0),
    )
    profile = SteeringProfile("d", rows, combiner="dithering")

    def run(seed: int) -> np.ndarray:
        w = world([[0.5, 0.25, 0.2]] * 3, seed=seed)
        return np.array([_combine(profile, w)[0] for _ in range(40)])

    a, b, c = run(4), run(4), run(9)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    picked_seek = np.isclose(a[:, 0, 0], 0.8 * MF).mean()
    assert 0.25 < picked_seek < 0.75  # about half the steps
    never = SteeringProfile(
        "n", (E("seek", probability=0.0, accumulator=1.0),), combiner="dithering"
    )
    assert_allclose(_combine(never)[0], 0.0)


def test_accumulator_low_passes_each_behaviour(fake) -> None:
    rows = (E("seek", accumulator=0.5),)
    profile = SteeringProfile("a", rows, combiner="weighted_sum")
    w = world([[0.5, 0.25, 0.2]] * 3)
    first, _ = _combine(profile, w)
    second, _ = _combine(profile, w)
    assert_allclose(first[0], [0.4 * MF, 0, 0])  # lerp(0, 0.8, 0.5)
    assert_allclose(second[0], [0.6 * MF, 0, 0])  # lerp(0.4, 0.8, 0.5)
    assert_allclose(w.fish.steer_acc["seek"][0], [0.6 * MF, 0, 0])
