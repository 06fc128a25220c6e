"""Curve bender: joints on the path, straight when the path is, calm from rest, stiffness."""

from __future__ import annotations

import math

import numpy as np
import pytest
from anim_swim import DT, Swimmer, make

L = 0.05


def _circle_swim(stiffness: float, smoothing: bool, frames: int = 200, radius: float = 0.04):
    """Heads on an exact circle of ``radius`` about (0, 0, radius), entered heading +x."""
    loco = make(1, L, mode="path", stiffness=stiffness, smoothing=smoothing)
    speed = 2 * L
    pose = None
    for i in range(1, frames + 1):
        a = speed * i * DT / radius
        pos = np.array([[radius * math.sin(a), 0.0, radius * (1 - math.cos(a))]])
        fwd = np.array([[math.cos(a), 0.0, math.sin(a)]])
        pose = loco.update(pos, fwd * speed, fwd, DT)
    assert pose is not None
    return loco, pose


@pytest.mark.parametrize("smoothing", [False, True])
def test_on_a_circle_every_joint_lies_on_the_path(smoothing: bool) -> None:
    radius = 0.04
    loco, pose = _circle_swim(0.0, smoothing, radius=radius)
    centre = np.array([0.0, 0.0, radius])
    d = np.linalg.norm(pose.joints[0] - centre, axis=1)
    # within the sagitta of the support-point chords (linear) or spline shrink (smoothed)
    assert np.max(np.abs(d - radius)) < 0.002 * L, np.abs(d - radius).max() / L
    angles = _joint_angles(pose.joints[0])
    assert angles.min() > math.radians(5)  # and the body is really bent round


def _joint_angles(joints: np.ndarray) -> np.ndarray:
    b = np.diff(joints, axis=0)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    return np.arccos(np.clip(np.sum(b[1:] * b[:-1], axis=1), -1, 1))


@pytest.mark.parametrize("smoothing", [False, True])
def test_on_a_straight_path_the_body_is_straight(smoothing: bool) -> None:
    loco = make(1, L, mode="path", smoothing=smoothing, stiffness=0.0)
    sw = Swimmer(loco)
    direction = np.array([math.cos(0.7), 0.0, math.sin(0.7)])
    sw.yaw[:] = 0.7
    for i in range(300):
        pose = sw.step(np.array([(0.5 + i / 100) * L]), np.zeros(1))
    j = pose.joints[0] - pose.joints[0, 0]
    off_line = j - np.outer(j @ direction, direction)
    assert np.max(np.linalg.norm(off_line, axis=1)) < 1e-9 * L
    assert np.all(j[1:] @ direction < 0)  # the body trails behind the head


def test_from_rest_no_nans_and_no_jumps() -> None:
    loco = make(3, L, seed=4)
    sw = Swimmer(loco)
    prev = None
    prev_head = None
    for i in range(500):
        t = i * DT
        speed = (
            np.zeros(3)
            if t < 1.0
            else np.minimum((t - 1.0) * 4 * L, 3 * L) * np.array([1.0, 0.5, 2.0])
        )
        yaw_rate = np.array([0.0, 3.0, -6.0]) * (t > 1.5)
        pose = sw.step(speed, yaw_rate)
        for arr in (pose.joints, pose.forward, pose.side, pose.up):
            assert np.all(np.isfinite(arr))
        if prev is not None:
            head_move = np.linalg.norm(pose.joints[:, 0] - prev_head, axis=1)
            move = np.linalg.norm(pose.joints - prev, axis=2).max(axis=1)
            # no joint moves much farther in a frame than the head (plus the gentle wave)
            assert np.all(move <= 2.0 * head_move + 0.02 * L), (i, move / L, head_move / L)
        if t < 1.0:  # at rest the body lies straight behind the head
            np.testing.assert_allclose(pose.joints[:, :, 2] - sw.pos[:, None, 2], 0, atol=1e-12)
        prev, prev_head = pose.joints.copy(), pose.joints[:, 0].copy()


def test_standing_still_with_zero_velocity_is_finite() -> None:
    loco = make(2, L)
    for _ in range(100):
        pose = loco.update(np.zeros((2, 3)), np.zeros((2, 3)), np.tile([1.0, 0, 0], (2, 1)), DT)
    assert np.all(np.isfinite(pose.joints)) and np.all(np.isfinite(pose.fins.caudal))


def test_stiffness_reduces_the_maximum_joint_angle() -> None:
    maxima = []
    for stiffness in (0.0, 0.3, 0.6):
        _, pose = _circle_swim(stiffness, True)
        maxima.append(_joint_angles(pose.joints[0]).max())
    assert maxima[0] > maxima[1] > maxima[2]
    assert maxima[2] == pytest.approx(0.4 * maxima[0], rel=0.05)


def test_vertical_swim_and_loops_stay_finite() -> None:
    loco = make(2, L, seed=2)
    sw = Swimmer(loco)
    for i in range(300):
        pitch = np.array([math.pi / 2, math.sin(i / 20) * 1.4])
        pose = sw.step(np.array([2 * L, 2 * L]), np.array([0.0, 2.0]), pitch)
        assert np.all(np.isfinite(pose.joints)) and np.all(np.isfinite(pose.side))
    frames = np.einsum("fsi,fsi->fs", pose.forward, pose.side)
    assert np.max(np.abs(frames)) < 1e-9


def test_blend_drops_in_tight_turns() -> None:
    loco = make(1, L, stiffness=0.0)
    sw = Swimmer(loco)
    for _ in range(120):
        pose = sw.step(np.array([2 * L]), np.zeros(1))
    straight = float(pose.blend[0])
    for _ in range(120):
        pose = sw.step(np.array([2 * L]), np.array([2 * L / 0.025]))
    assert straight == pytest.approx(1.0)
    assert pose.blend[0] < 0.6


def test_a_jump_longer_than_the_path_leaves_a_straight_body_behind_the_head() -> None:
    loco = make(1, L, mode="path", stiffness=0.0)
    fwd = np.array([[1.0, 0.0, 0.0]])
    loco.update(np.zeros((1, 3)), fwd * 0.1, fwd, DT)
    jump = np.array([[0.6, 0.8, 0.0]])  # 1 m in one frame, far beyond the buffer
    pose = loco.update(jump, jump * 60, jump, DT)
    body = pose.joints[0] - jump[0]
    np.testing.assert_allclose(np.cross(body[1:], jump[0]), 0.0, atol=1e-12)
    assert np.all(body[1:] @ jump[0] < 0)
    np.testing.assert_allclose(
        np.linalg.norm(np.diff(pose.joints[0], axis=0), axis=1), loco.bones[0], rtol=1e-9
    )


def test_zero_time_step_changes_nothing_but_stays_finite() -> None:
    loco = make(2, L)
    sw = Swimmer(loco)
    for _ in range(30):
        pose = sw.step(np.full(2, 2 * L), np.array([0.0, 1.0]))
    again = loco.update(sw.pos, np.zeros((2, 3)), np.tile([1.0, 0, 0], (2, 1)), 0.0)
    assert np.all(np.isfinite(again.joints))
    np.testing.assert_allclose(again.frequency, pose.frequency)
