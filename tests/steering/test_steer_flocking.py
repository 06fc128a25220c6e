"""Separation, cohesion, alignment and swarming: radius, field of view, hand-worked sums."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose
from steer_support import MF, context, run, world

from btstudio.steering.behaviours.flocking import alignment, cohesion, separation, swarming
from btstudio.steering.profile import BehaviourEntry

E = BehaviourEntry.of
V = [0.1, 0.0, 0.0]


def test_separation_of_two_fish_with_blind_spot() -> None:
    # A at x=0.5 looks at B (0.04 ahead); B looks away from A (A in B's blind spot)
    w = world([[0.5, 0.25, 0.2], [0.54, 0.25, 0.2]], [V, V])
    entry = E("separation", radius=0.05, fov_deg=300.0)
    force = run(separation, w, entry, radius=0.05)
    # A: MF * r * (pA - pB) / d^2 = MF * 0.05 * (-0.04 / 0.0016) = -1.25 MF along x
    assert_allclose(force[0], [-1.25 * MF, 0.0, 0.0])
    assert_allclose(force[1], 0.0)  # half-angle 150 deg: straight behind is not seen
    both = run(separation, w, E("separation", radius=0.05, fov_deg=360.0), radius=0.05)
    assert_allclose(both[1], [1.25 * MF, 0.0, 0.0])


def test_separation_ignores_fish_outside_its_radius() -> None:
    w = world([[0.5, 0.25, 0.2], [0.56, 0.25, 0.2]], [V, V])
    force = run(separation, w, E("separation", radius=0.05, fov_deg=360.0), radius=0.2)
    assert_allclose(force, 0.0)


def test_cohesion_steers_to_the_centre_of_neighbours_in_view() -> None:
    pos = [[0.5, 0.25, 0.2], [0.6, 0.25, 0.2], [0.5, 0.25, 0.3], [0.4, 0.25, 0.2]]
    w = world(pos, [V] * 4)
    entry = E("cohesion", radius=0.2, fov_deg=200.0)  # half-angle 100: fish 3 (behind) unseen
    force = run(cohesion, w, entry, radius=0.2)
    # fish 0 sees 1 (ahead) and 2 (beside, 90 deg): centre offset (0.05, 0, 0.05)
    assert_allclose(force[0], np.array([0.05, 0.0, 0.05]) * MF / 0.2)


def test_alignment_steers_toward_mean_heading() -> None:
    w = world(
        [[0.5, 0.25, 0.2], [0.55, 0.25, 0.2], [0.5, 0.25, 0.25]],
        [V, [0.0, 0.0, 0.1], [0.0, 0.0, 0.1]],
    )
    force = run(alignment, w, E("alignment", radius=0.1, fov_deg=360.0), radius=0.1)
    # fish 0: mean forward of 1, 2 = (0, 0, 1); minus own (1, 0, 0)
    assert_allclose(force[0], [-MF, 0.0, MF])


def test_alignment_without_neighbours_is_zero() -> None:
    w = world([[0.5, 0.25, 0.2]], [V])
    assert_allclose(run(alignment, w, E("alignment"), radius=0.1), 0.0)


def test_swarming_zero_at_equilibrium_repulsive_inside_attractive_outside() -> None:
    entry = E("swarming", radius=0.15, fov_deg=360.0, scale=0.04, a=1.0, b=0.5, n=1.0, m=2.0)
    for dist, expected in ((0.04, 0.0), (0.02, 4.0), (0.08, -1 / 4 + 1 / 8)):
        # F(r') = -1/r'^2 + 1/r'^3 at r' = 1 -> 0; 0.5 -> -4 + 8 = 4; 2 -> -1/4 + 1/8
        w = world([[0.5, 0.25, 0.2], [0.5 + dist, 0.25, 0.2]], [V, V])
        force = run(swarming, w, entry, radius=0.15)
        assert_allclose(force[0], [-expected * MF, 0.0, 0.0], atol=1e-15)
        assert_allclose(force[1], [expected * MF, 0.0, 0.0], atol=1e-15)


def test_cone_debug_records_radius_fov_and_counts() -> None:
    w = world([[0.5, 0.25, 0.2], [0.55, 0.25, 0.2], [0.45, 0.25, 0.2]], [V] * 3)
    ctx = context(w, radius=0.2)
    cohesion(ctx, np.arange(3), E("cohesion", radius=0.2, fov_deg=180.0))
    assert ctx.debug is not None
    assert_allclose(ctx.debug.radar_radius["cohesion"], 0.2)
    assert_allclose(ctx.debug.radar_fov_deg["cohesion"], 180.0)
    assert ctx.debug.neighbour_count["cohesion"].tolist() == [1, 0, 2]
