"""Fish rest meshes and skinning onto spine joints, without GL."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.render.fish_mesh import BODY, CAUDAL, PECT_L, build_rest_mesh
from btstudio.render.fish_shape import PLANS, FishShape
from btstudio.render.skinning import FishBatch, segment_frames, skin

LENGTH = 0.04


def straight_joints(n_fish: int, joints: int = 8, heading=(1.0, 0.0, 0.0), origin=(0.5, 0.2, 0.2)):
    h = np.asarray(heading, float) / np.linalg.norm(heading)
    s = np.linspace(0, LENGTH, joints)
    j = np.asarray(origin)[None, None] - s[None, :, None] * h[None, None]
    return np.repeat(j, n_fish, axis=0)


def test_body_normals_point_outward_and_mesh_is_closed_at_the_snout() -> None:
    mesh = build_rest_mesh(PLANS["tetra"])
    body = mesh.group == BODY
    outward = (
        mesh.normal[body, 1] * mesh.offset[body, 1] + mesh.normal[body, 2] * mesh.offset[body, 2]
    )
    ring = np.abs(mesh.offset[body, 1:]).sum(axis=1) > 0
    assert np.all(outward[ring] > 0)
    assert mesh.triangles.max() < mesh.vertex_count
    assert np.all(mesh.offset[mesh.t == 0][:, 1:] == 0)  # the snout ring is one point


def test_straight_fish_skins_to_its_shape_in_world_units() -> None:
    shape = PLANS["tetra"]
    mesh = build_rest_mesh(shape)
    pos, nrm = skin(mesh, straight_joints(1))
    body = mesh.group == BODY
    x = pos[0, body, 0]
    assert x.max() == pytest.approx(0.5, abs=1e-6)  # snout at the first joint
    assert x.min() == pytest.approx(0.5 - LENGTH, abs=1e-6)
    height = pos[0, body, 1].max() - pos[0, body, 1].min()
    assert height == pytest.approx(shape.height * LENGTH, rel=0.08)
    width = pos[0, body, 2].max() - pos[0, body, 2].min()
    assert width == pytest.approx(shape.width * LENGTH, rel=0.12)
    caudal = mesh.group == CAUDAL
    assert pos[0, caudal, 0].min() == pytest.approx(
        0.5 - LENGTH * (1 + shape.caudal.length), abs=1e-6
    )
    assert np.all(np.isfinite(nrm))


def test_skinned_body_follows_a_bent_spine() -> None:
    """Each ring's centre lies on the joint polyline: a body wave is visible in the mesh."""
    mesh = build_rest_mesh(FishShape())
    joints = straight_joints(1)
    wave = 0.006 * np.sin(np.linspace(0, np.pi, 8))
    joints[0, :, 2] += wave
    pos, _ = skin(mesh, joints)
    body = np.nonzero(mesh.group == BODY)[0]
    t = mesh.t[body]
    for ring_t in np.unique(t)[1:-1]:
        ring = body[t == ring_t]
        centre = pos[0, ring].mean(axis=0)
        k = ring_t * 7
        i = min(int(k), 6)
        expected = joints[0, i] + (k - i) * (joints[0, i + 1] - joints[0, i])
        assert np.linalg.norm(centre - expected) < 1.5e-3
    straight, _ = skin(mesh, straight_joints(1))
    assert np.abs(pos[0, body, 2] - straight[0, body, 2]).max() > 0.004


def test_heading_rotates_the_mesh_rigidly() -> None:
    mesh = build_rest_mesh(PLANS["loach"])
    a, _ = skin(mesh, straight_joints(1, heading=(1, 0, 0)))
    b, _ = skin(mesh, straight_joints(1, heading=(0, 0, -1)))
    # rotating +x onto -z about y: (x, y, z) -> (z', y, -x') around the snout
    snout = np.array([0.5, 0.2, 0.2])
    ra, rb = a[0] - snout, b[0] - snout
    assert np.allclose(rb[:, 0], ra[:, 2], atol=1e-6)
    assert np.allclose(rb[:, 2], -ra[:, 0], atol=1e-6)
    assert np.allclose(rb[:, 1], ra[:, 1], atol=1e-6)


def test_fin_angles_swing_the_caudal_fin_sideways_and_flap_pectorals() -> None:
    mesh = build_rest_mesh(PLANS["tetra"])
    joints = straight_joints(2)
    angles = np.zeros((2, 4))
    angles[1] = (0.5, 0.5, 0.0, 0.6)
    pos, _ = skin(mesh, joints, fin_angles=angles)
    caudal = mesh.group == CAUDAL
    assert np.allclose(pos[0, caudal, 2], 0.2, atol=1e-6)  # at rest: in the vertical plane
    assert np.abs(pos[1, caudal, 2] - 0.2).max() > 0.004
    pect = mesh.group == PECT_L
    assert np.abs(pos[1, pect, 1] - pos[0, pect, 1]).max() > 1e-4
    body = mesh.group == BODY
    assert np.allclose(pos[0, body], pos[1, body])  # fins do not move the body


def test_given_frames_match_derived_frames_for_a_straight_fish() -> None:
    mesh = build_rest_mesh(FishShape())
    joints = straight_joints(3, heading=(0.3, 0.1, 0.9))
    derived, _ = skin(mesh, joints)
    given, _ = skin(mesh, joints, frames=segment_frames(joints))
    assert np.allclose(derived, given, atol=1e-6)


def test_batch_concatenates_species_and_matches_single_skinning() -> None:
    meshes = [build_rest_mesh(PLANS["tetra"]), build_rest_mesh(PLANS["cichlid"])]
    j7, j11 = straight_joints(3, 8), straight_joints(2, 11, origin=(0.8, 0.3, 0.1))
    j7[1] += 0.1
    batch = FishBatch(meshes, [(0, np.array([0, 2, 4]), 8), (1, np.array([1, 3]), 11)])
    pos, _ = batch.skin([j7, j11], [None, None], [None, None])
    assert batch.vertex_count == 3 * meshes[0].vertex_count + 2 * meshes[1].vertex_count
    assert batch.indices.max() < batch.vertex_count
    alone, _ = skin(meshes[0], j7)
    assert np.allclose(pos[batch.fish_vertices(2)], alone[1], atol=1e-6)  # fish 2 = 2nd of group 0
    alone1, _ = skin(meshes[1], j11)
    assert np.allclose(pos[batch.fish_vertices(3)], alone1[1], atol=1e-6)
    assert batch.colours.shape == (batch.vertex_count, 3)


def test_appearance_mapping_overrides_plan() -> None:
    shape = FishShape.from_mapping(
        {
            "plan": "loach",
            "height": 0.12,
            "back": [0.1, 0.2, 0.3],
            "caudal": {"length": 0.5},
            "patches": [{"colour": [1, 0, 0], "t": [0, 0.5], "v": [0, 1]}],
        }
    )
    assert shape.height == 0.12 and shape.back == (0.1, 0.2, 0.3)
    assert shape.caudal.length == 0.5 and shape.caudal.spread == PLANS["loach"].caudal.spread
    assert shape.flat_belly == PLANS["loach"].flat_belly
    mesh = build_rest_mesh(shape)
    red = np.all(mesh.colour == (1.0, 0.0, 0.0), axis=1)
    assert red.any() and np.all(mesh.t[red] <= 0.5)


def test_low_detail_mesh_has_the_same_extent_with_fewer_triangles() -> None:
    high, low = build_rest_mesh(PLANS["cichlid"]), build_rest_mesh(PLANS["cichlid"], "low")
    assert len(low.triangles) < len(high.triangles) / 2
    a, _ = skin(high, straight_joints(1))
    b, _ = skin(low, straight_joints(1))
    assert np.allclose(a[0].min(axis=0), b[0].min(axis=0), atol=2e-4)
    assert np.allclose(a[0].max(axis=0), b[0].max(axis=0), atol=2e-4)
