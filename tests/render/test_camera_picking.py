"""Camera matrices, projection and ray picking, without GL."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.render.camera import Camera, pixel_ray, preset, project, project_labels
from btstudio.render.picking import feed_point, pick_fish, ray_spheres, ray_tank, surface_point

SIZE = np.array([1.2, 0.5, 0.45])


def test_target_projects_to_image_centre_and_ray_goes_back_through_it() -> None:
    cam = Camera(np.array([0.3, 0.2, 0.1]), yaw=37.0, pitch=21.0, distance=0.9)
    vp = cam.view_projection(800, 600)
    px, depth = project(cam.target[None], vp, 800, 600)
    assert px[0] == pytest.approx([400.0, 300.0], abs=1e-9)
    assert -1 < depth[0] < 1
    origin, direction = pixel_ray(cam, 400.0, 300.0, 800, 600)
    to_target = cam.target - origin
    assert np.allclose(np.cross(direction, to_target / np.linalg.norm(to_target)), 0, atol=1e-9)


def test_labels_project_to_their_anchor_pixels_and_behind_the_camera_drop_out() -> None:
    cam = Camera(np.array([0.3, 0.2, 0.1]), yaw=37.0, pitch=21.0, distance=0.9)
    behind = cam.eye() + (cam.eye() - cam.target)  # as far behind the eye as the target is ahead
    labels = [(cam.target, "centre", (1.0, 1.0, 1.0)), (behind, "hidden", (1.0, 1.0, 1.0))]
    (x, y, text), *rest = project_labels(labels, cam, 800, 600)
    assert (x, y) == pytest.approx((400.0, 300.0), abs=1e-9) and text == "centre"
    assert rest == []
    assert project_labels([], cam, 800, 600) == []


def test_project_and_pixel_ray_are_inverse_for_random_points() -> None:
    rng = np.random.default_rng(3)
    cam = preset("three_quarter", SIZE)
    pts = rng.uniform([0, 0, 0], SIZE, (50, 3))
    px, _ = project(pts, cam.view_projection(1280, 720), 1280, 720)
    for p, (x, y) in zip(pts, px, strict=True):
        origin, direction = pixel_ray(cam, x, y, 1280, 720)
        v = p - origin
        assert np.linalg.norm(v - (v @ direction) * direction) < 1e-9


def test_front_preset_sees_all_tank_corners_and_x_grows_to_the_right() -> None:
    cam = preset("front", SIZE, aspect=16 / 9)
    corners = np.array([[x, y, z] for x in (0, 1.2) for y in (0, 0.5) for z in (0, 0.45)])
    px, _ = project(corners, cam.view_projection(1280, 720), 1280, 720)
    assert np.all(px[:, 0] > 0) and np.all(px[:, 0] < 1280)
    assert np.all(px[:, 1] > 0) and np.all(px[:, 1] < 720)
    left, right = project(
        np.array([[0.1, 0.25, 0.45], [1.1, 0.25, 0.45]]), cam.view_projection(1280, 720), 1280, 720
    )[0]
    assert left[0] < right[0]
    top, bottom = project(
        np.array([[0.6, 0.45, 0.45], [0.6, 0.05, 0.45]]), cam.view_projection(1280, 720), 1280, 720
    )[0]
    assert top[1] < bottom[1]  # y up in the world is up on screen (rows grow downward)


def test_unknown_preset_is_refused() -> None:
    with pytest.raises(ValueError, match="unknown camera preset 'diagonal'"):
        preset("diagonal", SIZE)


def test_orbit_clamps_pitch_and_zoom_clamps_distance() -> None:
    cam = Camera()
    cam.orbit(400.0, 200.0)
    assert cam.pitch == 90.0 and cam.yaw == pytest.approx(40.0)
    cam.zoom(1e-6)
    assert cam.distance == 0.05


def test_pan_moves_target_with_the_mouse_in_the_view_plane() -> None:
    cam = Camera(np.array([0.6, 0.25, 0.2]), yaw=0.0, pitch=0.0, distance=1.0)
    cam.pan(100.0, 0.0, 600)
    assert cam.target[0] < 0.6 and cam.target[1] == pytest.approx(0.25)
    cam.pan(0.0, 100.0, 600)
    assert cam.target[1] > 0.25


def test_ray_spheres_hits_nearest_surface_and_misses() -> None:
    origin, direction = np.zeros(3), np.array([1.0, 0, 0])
    t = ray_spheres(
        origin,
        direction,
        np.array([[2.0, 0, 0], [5, 0.5, 0], [1, 3, 0], [-3, 0, 0]]),
        np.array([0.5, 1.0, 0.5, 0.5]),
    )
    assert t[0] == pytest.approx(1.5)
    assert t[1] == pytest.approx(5 - np.sqrt(0.75))
    assert np.isinf(t[2]) and np.isinf(t[3])
    inside = ray_spheres(origin, direction, np.zeros((1, 3)), np.array([1.0]))
    assert inside[0] == 0.0


def test_pick_fish_selects_the_nearest_fish_under_the_ray() -> None:
    joints = np.zeros((3, 4, 3))
    for i, z in enumerate((0.1, 0.3, 0.2)):
        joints[i, :, 0] = np.linspace(0.5, 0.44, 4)
        joints[i, :, 1] = 0.2
        joints[i, :, 2] = z
    origin = np.array([0.47, 0.2, 1.0])
    direction = np.array([0.0, 0.0, -1.0])
    assert pick_fish(origin, direction, joints, np.full(3, 0.008)) == 1  # z=0.3 is nearest
    assert pick_fish(origin + [0.3, 0, 0], direction, joints, np.full(3, 0.008)) is None


def test_ray_tank_names_front_glass_and_surface() -> None:
    hit = ray_tank(np.array([0.6, 0.25, 2.0]), np.array([0, 0, -1.0]), SIZE)
    assert hit is not None and hit.face == "front" and hit.point[2] == pytest.approx(0.45)
    top = ray_tank(np.array([0.6, 2.0, 0.2]), np.array([0, -1.0, 0]), SIZE)
    assert top is not None and top.face == "surface"
    assert ray_tank(np.array([5.0, 5, 5]), np.array([1.0, 0, 0]), SIZE) is None


def test_feed_point_is_on_the_surface_above_the_click() -> None:
    down = feed_point(np.array([0.3, 1.0, 0.1]), np.array([0, -1.0, 0]), SIZE)
    assert down == pytest.approx([0.3, 0.5, 0.1])
    cam = preset("front", SIZE)
    origin, direction = pixel_ray(cam, 640, 360, 1280, 720)
    through_glass = feed_point(origin, direction, SIZE)
    assert through_glass is not None
    assert through_glass[1] == 0.5 and through_glass[0] == pytest.approx(0.6, abs=0.02)
    assert surface_point(origin, direction, SIZE) is None


def test_the_view_projection_follows_every_move_of_the_camera() -> None:
    """It is kept between frames: orbiting, zooming, panning (the target moved in place)
    and another image size each give the matrix a fresh camera in that state gives."""
    camera = Camera()
    first = camera.view_projection(800, 450)
    first[0, 0] = 99.0  # a caller's copy: the camera's own stays
    moves = [
        lambda: camera.orbit(12.0, -4.0),
        lambda: camera.zoom(0.8),
        lambda: camera.target.__iadd__(np.array([0.01, 0.0, -0.02])),
    ]
    for move in moves:
        before = camera.view_projection(800, 450)
        move()
        after = camera.view_projection(800, 450)
        fresh = Camera(camera.target.copy(), camera.yaw, camera.pitch, camera.distance)
        assert not np.allclose(before, after)
        assert np.array_equal(after, fresh.view_projection(800, 450))
    assert not np.allclose(camera.view_projection(640, 480), camera.view_projection(800, 450))
    assert camera.view_projection(800, 450)[0, 0] != 99.0
