"""Spherical obstacle avoidance: dead ahead, off to the side, out of reach, behind."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose
from steer_support import FISH, MF, context, world

from btstudio.steering.behaviours.avoidance import obstacle_avoidance
from btstudio.steering.profile import BehaviourEntry

ENTRY = BehaviourEntry.of(
    "obstacle_avoidance",
    min_length=0.05,
    look_ahead=1.0,
    lateral_gain=1.0,
    braking=0.1,
    clearance=0.01,
)
P = [0.2, 0.25, 0.2]
V = [0.1, 0.0, 0.0]
R = 0.03
REACH = R + FISH.radius + 0.01  # 0.047
L = 0.05 + 1.0 * 0.1  # cylinder length at 0.1 m/s


def _force(centre: list[float]) -> tuple[np.ndarray, int]:
    w = world([P], [V], spheres=[(centre, R)])
    ctx = context(w)
    out = obstacle_avoidance(ctx, np.arange(1), ENTRY)
    assert ctx.debug is not None
    return out[0], int(ctx.debug.avoidance_threat[0])


def test_dead_ahead_turns_right_and_brakes() -> None:
    force, threat = _force([0.3, 0.25, 0.2])
    prox = L / max(0.1 - R, L / 10)  # 0.15 / 0.07
    # right of a fish heading +x is +z; overlap = 1 (no lateral offset)
    assert_allclose(force, [-MF * 0.1 * prox, 0.0, MF * prox])
    assert threat == 0


def test_off_to_the_side_pushes_away_from_the_centre() -> None:
    force, threat = _force([0.3, 0.25, 0.23])  # lateral offset 0.03 toward +z
    prox = L / (0.1 - R)
    overlap = (REACH - 0.03) / REACH
    assert_allclose(force, [-MF * 0.1 * prox, 0.0, -MF * overlap * prox])
    assert threat == 0


def test_clear_to_the_side_is_ignored() -> None:
    force, threat = _force([0.3, 0.25, 0.26])  # lateral 0.06 > 0.047
    assert_allclose(force, 0.0)
    assert threat == -1


def test_behind_is_ignored() -> None:
    force, threat = _force([0.1, 0.25, 0.2])
    assert_allclose(force, 0.0)
    assert threat == -1


def test_beyond_the_cylinder_is_ignored() -> None:
    force, _ = _force([0.2 + L + R + 0.01, 0.25, 0.2])
    assert_allclose(force, 0.0)


def test_nearest_of_two_threats_is_chosen() -> None:
    w = world([P], [V], spheres=[([0.33, 0.25, 0.2], R), ([0.28, 0.25, 0.21], R)])
    ctx = context(w)
    obstacle_avoidance(ctx, np.arange(1), ENTRY)
    assert ctx.debug is not None
    assert int(ctx.debug.avoidance_threat[0]) == 1


def test_body_within_clearance_is_pushed_out() -> None:
    # sphere beside the fish (lateral, a = 0): not a cylinder threat ahead? a = 0 counts,
    # so use one slightly behind: a < 0 -> only the soft barrier acts
    w = world([P], [V], spheres=[([0.195, 0.25, 0.2 + R + FISH.radius + 0.005], R)])
    ctx = context(w)
    force = obstacle_avoidance(ctx, np.arange(1), ENTRY)[0]
    assert force[2] < 0.0  # pushed away (-z)
    centre = np.array([0.195, 0.25, 0.2 + R + FISH.radius + 0.005])
    dist = np.linalg.norm(centre - P)
    expected = MF * 2.0 * (REACH - dist) / 0.01
    assert_allclose(np.linalg.norm(force), expected)
