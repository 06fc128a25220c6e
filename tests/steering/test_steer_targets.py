"""Seek, flee, pursuit, evade, wander against vectors worked out by hand."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose
from steer_support import MF, VMAX, run, world

from btstudio.steering.behaviours.targets import evade, flee, pursuit, seek, wander
from btstudio.steering.profile import BehaviourEntry

E = BehaviourEntry.of


def test_seek_from_rest_is_max_force_toward_target() -> None:
    w = world([[0.5, 0.25, 0.2]])
    w.intents.seek_target[0] = [0.8, 0.25, 0.2]
    # desired = (VMAX, 0, 0); force = (desired - 0) * MF / VMAX = (MF, 0, 0)
    assert_allclose(run(seek, w, E("seek")), [[MF, 0.0, 0.0]])


def test_seek_while_moving_subtracts_velocity() -> None:
    w = world([[0.5, 0.25, 0.2]], [[0.0, 0.05, 0.1]])
    w.intents.seek_target[0] = [0.5, 0.25, 0.4]  # straight +z
    # desired = (0, 0, 0.2); desired - v = (0, -0.05, 0.1); x MF / VMAX
    assert_allclose(run(seek, w, E("seek")), [[0.0, -0.05 * MF / VMAX, 0.1 * MF / VMAX]])


def test_seek_arrival_slows_inside_the_slowing_radius() -> None:
    w = world([[0.5, 0.25, 0.2]])
    w.intents.seek_target[0] = [0.54, 0.25, 0.2]  # 0.04 away, slowing radius 0.08
    # desired speed = VMAX * 0.04 / 0.08 = VMAX / 2 -> force MF / 2
    assert_allclose(run(seek, w, E("seek", slowing_radius=0.08)), [[MF / 2, 0.0, 0.0]])


def test_no_target_gives_zero_and_speed_factor_scales_desired_speed() -> None:
    w = world([[0.5, 0.25, 0.2], [0.5, 0.25, 0.3]], [[0.1, 0, 0], [0.1, 0, 0]])
    w.intents.seek_target[1] = [0.5, 0.25, 0.4]
    w.intents.speed_factor[1] = 0.5  # v_max = 0.1: desired (0, 0, 0.1)
    force = run(seek, w, E("seek"))
    assert_allclose(force[0], 0.0)
    assert_allclose(force[1], np.array([-0.1, 0.0, 0.1]) * MF / 0.1)


def test_flee_runs_directly_away_and_respects_panic_radius() -> None:
    w = world([[0.5, 0.25, 0.2], [0.5, 0.25, 0.2]])
    w.intents.flee_target[:] = [0.5, 0.15, 0.2]  # 0.1 below
    assert_allclose(run(flee, w, E("flee")), [[0.0, MF, 0.0]] * 2)
    assert_allclose(run(flee, w, E("flee", panic_radius=0.05)), 0.0)


def test_pursuit_predicts_with_corrected_time() -> None:
    # pursuer at rest at x=0.2; target 0.3 ahead moving +z at 0.1 m/s
    w = world([[0.2, 0.25, 0.2], [0.5, 0.25, 0.2]], [[0, 0, 0], [0.0, 0.0, 0.1]])
    w.intents.pursue_index[0] = 1
    # T = 0.3 / (0.2 + 0.1) = 1 s -> future = (0.5, 0.25, 0.3); offset (0.3, 0, 0.1)
    offset = np.array([0.3, 0.0, 0.1])
    expected = offset / np.linalg.norm(offset) * VMAX * MF / VMAX
    force = run(pursuit, w, E("pursuit"))
    assert_allclose(force[0], expected)
    assert_allclose(force[1], 0.0)  # fish 1 pursues nobody


def test_pursuit_prediction_cap() -> None:
    w = world([[0.2, 0.25, 0.2], [0.5, 0.25, 0.2]], [[0, 0, 0], [0.0, 0.0, 0.1]])
    w.intents.pursue_index[0] = 1
    # cap T at 0.5 s -> future (0.5, 0.25, 0.25)
    offset = np.array([0.3, 0.0, 0.05])
    force = run(pursuit, w, E("pursuit", max_prediction=0.5))
    assert_allclose(force[0], offset / np.linalg.norm(offset) * MF)


def test_evade_flees_the_predicted_position() -> None:
    w = world([[0.2, 0.25, 0.2], [0.5, 0.25, 0.2]], [[0, 0, 0], [0.0, 0.0, 0.1]])
    w.intents.evade_index[0] = 1
    offset = np.array([0.3, 0.0, 0.1])
    assert_allclose(run(evade, w, E("evade"))[0], -offset / np.linalg.norm(offset) * MF)


def test_self_target_is_ignored() -> None:
    w = world([[0.2, 0.25, 0.2]])
    w.intents.pursue_index[0] = 0
    assert_allclose(run(pursuit, w, E("pursuit")), 0.0)


def test_wander_force_is_max_force_and_seeded() -> None:
    def forces(seed: int) -> np.ndarray:
        w = world([[0.5, 0.25, 0.2]] * 4, [[0.1, 0, 0]] * 4, seed=seed)
        out = [run(wander, w, E("wander")) for _ in range(5)]
        return np.array(out)

    a, b, c = forces(1), forces(1), forces(2)
    assert_allclose(np.linalg.norm(a, axis=2), MF)
    assert np.array_equal(a, b)
    assert not np.allclose(a, c)


def test_wander_with_zero_radius_is_pure_forward_thrust() -> None:
    w = world([[0.5, 0.25, 0.2]], [[0.0, 0.0, -0.1]])
    assert_allclose(run(wander, w, E("wander", radius=0.0)), [[0.0, 0.0, -MF]])


def test_wander_point_stays_on_the_unit_sphere_and_moves_at_most_rate() -> None:
    w = world([[0.5, 0.25, 0.2]] * 50, [[0.1, 0, 0]] * 50, seed=3)
    before = w.fish.wander.copy()
    run(wander, w, E("wander", rate=0.1))
    after = w.fish.wander
    assert_allclose(np.linalg.norm(after, axis=1), 1.0)
    # jitter of at most 0.1 per axis before re-projection: the step is small
    assert np.linalg.norm(after - before, axis=1).max() < 0.1 * np.sqrt(3) + 1e-9
