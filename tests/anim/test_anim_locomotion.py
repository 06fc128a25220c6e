"""Locomotion as a whole: fins, debug data, frames, adding/removing fish, determinism."""

from __future__ import annotations

import math

import numpy as np
import pytest
from anim_swim import DT, Swimmer, beat_frequency, make

from btstudio.anim.fins import FinOscillators, FinParams
from btstudio.anim.spine_params import SpineParams, default_bones

L = 0.05


def _run(loco, frames: int, speed_bl: float = 2.0, yaw: float = 1.0):
    sw = Swimmer(loco)
    poses = []
    for _ in range(frames):
        poses.append(sw.step(np.full(loco.n_fish, speed_bl * L), np.full(loco.n_fish, yaw)))
    return poses


def test_same_seed_same_run_different_seed_different_phases() -> None:
    a = _run(make(4, L, seed=9), 120)
    b = _run(make(4, L, seed=9), 120)
    c = _run(make(4, L, seed=10), 120)
    np.testing.assert_array_equal(a[-1].joints, b[-1].joints)
    np.testing.assert_array_equal(a[-1].fins.pectoral_left, b[-1].fins.pectoral_left)
    assert not np.array_equal(a[-1].joints, c[-1].joints)


def test_removing_a_fish_leaves_the_others_untouched() -> None:
    full = make(3, L, seed=1)
    cut = make(3, L, seed=1)
    sw_full, sw_cut = Swimmer(full), Swimmer(cut)
    for i in range(240):
        if i == 100:
            cut.remove_fish(np.array([1]))
            sw_cut.pos = sw_cut.pos[[0, 2]]
            sw_cut.yaw = sw_cut.yaw[[0, 2]]
            sw_cut.pitch = sw_cut.pitch[[0, 2]]
        n = cut.n_fish
        speed = np.array([1.0, 2.0, 3.0]) * L
        yaw = np.array([0.5, -1.0, 2.0])
        pf = sw_full.step(speed, yaw)
        pc = sw_cut.step(speed[[0, 2]] if n == 2 else speed, yaw[[0, 2]] if n == 2 else yaw)
    np.testing.assert_array_equal(pf.joints[[0, 2]], pc.joints)
    assert cut.n_fish == 2 and pc.forward.shape == (2, 7, 3)


def test_added_fish_start_straight_and_swim() -> None:
    loco = make(1, L)
    idx = loco.add_fish(
        np.array([0.03, 0.08]),
        np.array([[0, 0, 1.0], [1, 0, 0]]),
        np.array([[0, 0, 1.0], [0, 1.0, 1.0]]),
    )
    assert list(idx) == [1, 2] and loco.n_fish == 3
    pose = loco.update(
        np.array([[0, 0, 0], [0, 0, 1.0], [1, 0, 0]]),
        np.zeros((3, 3)),
        np.array([[1.0, 0, 0], [0, 0, 1.0], [0, 0.7071, 0.7071]]),
        DT,
    )
    tail_dir = pose.joints[2, -1] - pose.joints[2, 0]
    np.testing.assert_allclose(tail_dir / np.linalg.norm(tail_dir), [0, -0.70710678, -0.70710678])
    np.testing.assert_allclose(np.linalg.norm(tail_dir), 0.08, rtol=1e-9)


def test_segment_frames_are_orthonormal_and_follow_the_bones() -> None:
    pose = _run(make(3, L), 200, yaw=3.0)[-1]
    for v in (pose.forward, pose.side, pose.up):
        np.testing.assert_allclose(np.linalg.norm(v, axis=2), 1.0, atol=1e-12)
    assert np.abs(np.einsum("fsi,fsi->fs", pose.forward, pose.side)).max() < 1e-12
    assert np.abs(np.einsum("fsi,fsi->fs", pose.forward, pose.up)).max() < 1e-12
    bone = pose.joints[:, :-1] - pose.joints[:, 1:]
    bone /= np.linalg.norm(bone, axis=2, keepdims=True)
    np.testing.assert_allclose(bone, pose.forward, atol=1e-12)
    # side is the fish's right: forward x up
    np.testing.assert_allclose(np.cross(pose.forward, pose.up), pose.side, atol=1e-12)


def test_debug_data_describes_the_last_frame() -> None:
    loco = make(2, L)
    pose = _run(loco, 90, yaw=2.0)[-1]
    dbg = loco.debug(1)
    np.testing.assert_array_equal(dbg.support_points[0], pose.joints[1, 0])
    assert dbg.support_count == len(dbg.support_points) >= 10
    spacing = np.linalg.norm(np.diff(dbg.support_points[1:], axis=0), axis=1)
    np.testing.assert_allclose(spacing, 0.5 * loco.bones[1].min(), rtol=1e-9)
    assert len(dbg.path) == 2 * dbg.support_count - 1  # smoothed
    np.testing.assert_array_equal(dbg.sphere_radii, loco.bones[1])
    assert dbg.sphere_centres.shape == (7, 3) and dbg.lateral_offsets.shape == (7,)
    # each sphere is centred on a joint and the next joint lies on it (stiffness aside)
    nxt = np.vstack([dbg.sphere_centres[1:], [np.nan] * 3])[:-1]
    np.testing.assert_allclose(
        np.linalg.norm(nxt - dbg.sphere_centres[:-1], axis=1), dbg.sphere_radii[:-1], rtol=1e-9
    )
    np.testing.assert_array_equal(dbg.joints, pose.joints[1])
    assert dbg.mode == "spring" and dbg.frequency == pytest.approx(pose.frequency[1])
    assert np.abs(dbg.lateral_offsets).max() > 0


def test_debug_before_update_is_an_error() -> None:
    with pytest.raises(RuntimeError):
        make(1, L).debug(0)


def test_modes_switch_per_fish() -> None:
    loco = make(3, L)
    loco.set_mode(np.array([1]), "sine")
    loco.set_mode(np.array([2]), "path")
    pose = _run(loco, 200, yaw=0.0)[-1]
    lateral = pose.joints[:, :, 2] - pose.joints[:, :1, 2]
    assert np.abs(lateral[0]).max() > 0.01 * L and np.abs(lateral[1]).max() > 0.01 * L
    np.testing.assert_allclose(lateral[2], 0.0, atol=1e-12)
    with pytest.raises(ValueError):
        loco.set_mode(np.array([0]), "wiggle")


def test_pectorals_hover_at_rest_and_fins_follow_speed() -> None:
    params = FinParams()
    fins = FinOscillators(params)
    fins.add(np.zeros(3))
    speeds = np.array([0.0, 1.0, 2.0])
    left, right, dorsal = [], [], []
    for i in range(600):
        a = fins.update(speeds, np.full(3, i * 0.3), DT)
        left.append(a.pectoral_left)
        right.append(a.pectoral_right)
        dorsal.append(a.dorsal)
    left_a, right_a = np.array(left), np.array(right)
    rest_rate = beat_frequency(left_a[:, 0])
    assert rest_rate == pytest.approx(params.pectoral_rate[0], rel=0.02)
    assert beat_frequency(left_a[:, 2]) == pytest.approx(params.pectoral_rate[1], rel=0.02)
    amp = np.ptp(left_a, axis=0) / 2
    np.testing.assert_allclose(np.degrees(amp[[0, 2]]), [20.0, 8.0], rtol=0.01)
    # the near-still fish keeps its hover: clearly moving, left and right in antiphase
    corr = np.corrcoef(left_a[:, 0], right_a[:, 0])[0, 1]
    assert corr < -0.99
    assert np.ptp(np.array(dorsal)[:, 2]) > np.ptp(np.array(dorsal)[:, 0])


def test_caudal_flex_locks_to_the_tail_beat() -> None:
    loco = make(1, L, stiffness=0.0)
    sw = Swimmer(loco)
    caudal, tail = [], []
    for _ in range(600):
        pose = sw.step(np.array([2 * L]), np.zeros(1))
        caudal.append(pose.fins.caudal[0])
        tail.append(pose.joints[0, -1, 2] - sw.pos[0, 2])
    c, t = np.array(caudal[200:]), np.array(tail[200:])
    assert beat_frequency(c) == pytest.approx(beat_frequency(t), rel=0.02)
    # flex lags the sway by about 90 degrees: the tail velocity leads the flex, reversed
    vel = np.gradient(t)
    assert np.corrcoef(c, -vel)[0, 1] > 0.9
    assert math.isfinite(float(c.max()))


def test_empty_population_and_growing_from_zero() -> None:
    loco = make(1, L)
    loco.remove_fish(np.array([0]))
    pose = loco.update(np.zeros((0, 3)), np.zeros((0, 3)), np.zeros((0, 3)), DT)
    assert pose.joints.shape == (0, 8, 3) and pose.fins.caudal.shape == (0,)
    loco.add_fish(np.array([L]), np.zeros((1, 3)), np.array([[1.0, 0, 0]]))
    pose = loco.update(
        np.array([[0.001, 0, 0]]), np.array([[0.06, 0, 0]]), np.array([[1.0, 0, 0]]), DT
    )
    assert pose.joints.shape == (1, 8, 3) and np.all(np.isfinite(pose.joints))


def test_explicit_world_up_equals_the_default() -> None:
    a, b = make(3, L, seed=2), make(3, L, seed=2)
    sa, sb = Swimmer(a), Swimmer(b)
    for _ in range(60):
        pa = sa.step(np.full(3, 2 * L), np.array([0.0, 2.0, -4.0]))
        sb.yaw = sb.yaw + np.array([0.0, 2.0, -4.0]) * DT
        fwd = np.stack([np.cos(sb.yaw), np.zeros(3), np.sin(sb.yaw)], axis=1)
        vel = fwd * 2 * L
        sb.pos = sb.pos + vel * DT
        pb = b.update(sb.pos, vel, fwd, DT, up=np.tile([0.0, 1.0, 0.0], (3, 1)))
    np.testing.assert_allclose(pa.joints, pb.joints, atol=1e-12)
    np.testing.assert_allclose(pa.side, pb.side, atol=1e-12)


def test_species_added_later_widen_the_pose_and_keep_earlier_fish() -> None:
    alone = make(2, L, seed=3)
    mixed = make(2, L, seed=3)
    mixed.add_fish(
        np.array([0.04]),
        np.array([[0, 0, 1.0]]),
        np.array([[1.0, 0, 0]]),
        spine=SpineParams(segments=9, bones=default_bones(9)),
    )
    sa, sm = Swimmer(alone), Swimmer(mixed)
    for _ in range(80):
        pa = sa.step(np.full(2, 2 * L), np.full(2, 2.0))
        pm = sm.step(np.full(3, 2 * L), np.full(3, 2.0))
    assert pm.joints.shape == (3, 10, 3) and mixed.segments == 9
    np.testing.assert_array_equal(pm.rows(0, 2, 7).joints, pa.joints)
    np.testing.assert_array_equal(mixed.debug(1).path, alone.debug(1).path)
    assert mixed.debug(2).joints.shape == (10, 3)
