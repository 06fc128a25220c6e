"""The compiled skinning kernel equals the numpy matrix form (its reference)."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.anim.fins import FinParams
from btstudio.anim.locomotion import Locomotion
from btstudio.anim.spine_params import SpineParams, default_bones
from btstudio.render.fish_mesh import build_rest_mesh
from btstudio.render.fish_shape import PLANS
from btstudio.render.skinning import FishBatch, SkinMatrices, skin, skin_into, spine_stack


def _reference(mesh, joints, frames, angles):
    """The numpy matrix form: (F, V, 3) positions and normals, float32."""
    fish, jc, _ = joints.shape
    mats = SkinMatrices.build(mesh, jc)
    x_pos, x_norm = spine_stack(joints, frames)
    pos = np.empty((mesh.vertex_count, fish * 3), np.float32)
    nrm = np.empty_like(pos)
    skin_into(mats, x_pos, x_norm, angles, pos, nrm)
    shape = (mesh.vertex_count, fish, 3)
    return pos.reshape(shape).transpose(1, 0, 2), nrm.reshape(shape).transpose(1, 0, 2)


def _swum_poses(segments: int, n: int, seed: int):
    """Bent, beating spines from the animation (real poses, fins moving)."""
    spine = SpineParams(segments=segments, bones=default_bones(segments))
    rng = np.random.default_rng(seed)
    lengths = rng.uniform(0.02, 0.1, n)
    loco = Locomotion(spine, FinParams(), rng, lengths, rng.uniform(-0.3, 0.3, (n, 3)))
    yaw, pos = rng.uniform(0, 6.3, n), rng.uniform(-0.3, 0.3, (n, 3))
    rate, pitch = rng.normal(0, 3, n), rng.normal(0, 0.4, n)
    for _ in range(90):
        yaw = yaw + rate / 60
        fwd = np.stack([np.cos(pitch) * np.cos(yaw), np.sin(pitch), np.cos(pitch) * np.sin(yaw)], 1)
        pos = pos + fwd * 2 * lengths[:, None] / 60
        pose = loco.update(pos, fwd * 2 * lengths[:, None], fwd, 1 / 60)
    f = pose.fins
    angles = np.stack([f.pectoral_left, f.pectoral_right, f.dorsal, f.caudal], axis=1)
    return pose, angles


@pytest.mark.parametrize("plan, segments", [("tetra", 7), ("loach", 10), ("catfish", 5)])
@pytest.mark.parametrize("given_frames", [False, True])
def test_kernel_equals_the_matrix_form(plan: str, segments: int, given_frames: bool) -> None:
    mesh = build_rest_mesh(PLANS[plan])
    pose, angles = _swum_poses(segments, 9, seed=segments)
    frames = (pose.forward, pose.side, pose.up) if given_frames else None
    pos, nrm = skin(mesh, pose.joints, frames, angles)
    want_pos, want_nrm = _reference(mesh, pose.joints, frames, angles)
    assert pos.dtype == np.float32 and pos.shape == want_pos.shape
    # float32 rounding of the matrix form (positions ~0.5 m, fish 2-10 cm)
    np.testing.assert_allclose(pos, want_pos, rtol=0, atol=2e-6)
    np.testing.assert_allclose(nrm, want_nrm, rtol=0, atol=2e-5)
    assert np.ptp(angles[:, 3]) > 0.01  # the fins really were moving


def test_batch_of_mixed_species_equals_the_matrix_form_per_group() -> None:
    meshes = [build_rest_mesh(PLANS["tetra"], "low"), build_rest_mesh(PLANS["loach"])]
    a, fa = _swum_poses(7, 4, seed=1)
    b, fb = _swum_poses(10, 3, seed=2)
    batch = FishBatch(meshes, [(0, np.array([0, 2, 4, 6]), 8), (1, np.array([1, 3, 5]), 11)])
    frames = [(a.forward, a.side, a.up), None]
    pos, nrm = batch.skin([a.joints, b.joints], frames, [fa, fb])
    groups = [(meshes[0], a, frames[0], fa, [0, 2, 4, 6]), (meshes[1], b, None, fb, [1, 3, 5])]
    for mesh, pose, fr, ang, world in groups:
        want, want_n = _reference(mesh, pose.joints, fr, ang)
        for local, g in enumerate(world):
            rows = batch.fish_vertices(g)
            np.testing.assert_allclose(pos[rows], want[local], rtol=0, atol=2e-6)
            np.testing.assert_allclose(nrm[rows], want_n[local], rtol=0, atol=2e-5)


def test_one_fish_and_fins_at_rest() -> None:
    mesh = build_rest_mesh(PLANS["cichlid"])
    pose, _ = _swum_poses(7, 1, seed=3)
    pos, nrm = skin(mesh, pose.joints)
    want, want_n = _reference(mesh, pose.joints, None, None)
    np.testing.assert_allclose(pos, want, rtol=0, atol=2e-6)
    np.testing.assert_allclose(nrm, want_n, rtol=0, atol=2e-5)
