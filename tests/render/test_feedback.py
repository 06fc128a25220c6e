"""Aquarium feedback geometry: the selected fish's outline, tap ripples, visible pellets."""

from __future__ import annotations

import numpy as np

from btstudio.render.camera import preset, project
from btstudio.render.feedback import RIPPLE_RADIUS, fish_outline, ripples, selection_outline
from btstudio.render.fish_shape import FishShape
from btstudio.render.frame import FishFrame, FrameInput, SpeciesLook, TankView
from btstudio.render.scene import SceneBuilder
from btstudio.render.scenery import food_mesh


def _fish(x: float) -> np.ndarray:
    """A straight 8-joint fish 6 cm long at (x, 0.25, 0.2), heading +x."""
    along = np.linspace(0.0, 0.06, 8)
    return np.stack([x - along, np.full(8, 0.25), np.full(8, 0.2)], axis=1)


def test_outline_is_a_closed_loop_surrounding_the_selected_fish() -> None:
    joints = _fish(0.5)
    lines = fish_outline(joints)
    pts = lines.segments.reshape(-1, 3)
    # every segment ends where the next starts within each loop (closed contours)
    quarter = len(lines) // 4  # two margins x (vertical, horizontal) contours
    for k in range(4):
        loop = lines.segments[k * quarter : (k + 1) * quarter]
        assert np.allclose(loop[1:, 0], loop[:-1, 1])
        assert np.allclose(loop[0, 0], loop[-1, 1])
    # it reaches past the snout and the tail, and above and below the body
    assert pts[:, 0].max() > joints[0, 0] and pts[:, 0].min() < joints[-1, 0]
    assert pts[:, 1].max() > 0.25 + 0.005 and pts[:, 1].min() < 0.25 - 0.005
    # never on the spine: every outline point keeps a margin from the body axis
    assert np.min(np.linalg.norm(pts[:, None] - joints[None], axis=2)) > 0.004


def test_selection_outline_follows_frame_selected_and_scene_draws_it() -> None:
    fish = FishFrame.single_group(np.stack([_fish(0.3), _fish(0.8)]), np.array([0, 0]))
    frame = FrameInput(fish=fish, selected=1, species=[SpeciesLook("s", FishShape())])
    lines = selection_outline(frame)
    centre = lines.segments.reshape(-1, 3).mean(axis=0)
    assert abs(centre[0] - (0.8 - 0.03)) < 0.01  # around fish 1, not fish 0
    assert len(selection_outline(FrameInput(fish=fish))) == 0
    builder = SceneBuilder()
    geo = builder.build(frame)  # no overlays enabled: the outline is drawn anyway
    assert len(geo.overlays) == len(lines)


def test_ripple_exists_right_after_a_tap_grows_and_is_gone_after_one_second() -> None:
    tap = np.array([0.6, 0.3, 0.45])  # on the front glass (z = depth)

    def at(age: float) -> np.ndarray:
        frame = FrameInput(tank=TankView(), taps=np.array([[*tap, age]]))
        return ripples(frame).segments.reshape(-1, 3)

    early, late = at(0.05), at(0.5)
    assert len(early) and len(late)
    assert np.allclose(early[:, 2], 0.45) and np.allclose(late[:, 2], 0.45)  # on the glass
    r_early = np.linalg.norm(early - tap, axis=1).max()
    r_late = np.linalg.norm(late - tap, axis=1).max()
    assert r_early < r_late <= RIPPLE_RADIUS + 1e-6
    assert len(at(1.0)) == 0
    side = ripples(FrameInput(taps=np.array([[0.0, 0.3, 0.2, 0.1]]))).segments.reshape(-1, 3)
    assert np.allclose(side[:, 0], 0.0)  # a tap on the left glass ripples in that pane


def test_pellets_are_at_least_8_pixels_across_at_the_default_camera() -> None:
    tank = np.array(TankView().size)
    camera = preset("front", tank, aspect=1280 / 720)
    pellet = np.array([[0.6, 0.25, 0.2]])
    verts = food_mesh(pellet).positions
    px, _ = project(verts, camera.view_projection(1280, 720), 1280, 720)
    extent = px.max(axis=0) - px.min(axis=0)
    assert extent.min() >= 8.0


def test_the_compiled_outline_equals_its_numpy_reference() -> None:
    """Random spines (2 to 12 joints, mm to dm long), straight, vertical, curled."""
    from btstudio.render.feedback import fish_outline_reference

    rng = np.random.default_rng(11)
    cases = [_fish(0.4), np.array([[0.5, 0.2, 0.2], [0.5, 0.15, 0.2]])]  # a vertical fish
    for i in range(300):
        joints = np.cumsum(rng.normal(size=(int(rng.integers(2, 13)), 3)), axis=0)
        joints *= 10.0 ** rng.uniform(-3, -1)
        if i % 5 == 0:
            joints[:, 1] = 0.3  # flat
        cases.append(joints)
    for joints in cases:
        ours, reference = fish_outline(joints), fish_outline_reference(joints)
        assert ours.segments.shape == reference.segments.shape
        assert np.allclose(ours.segments, reference.segments, rtol=0, atol=1e-7)
        assert np.array_equal(ours.colours, reference.colours)
    assert len(fish_outline(np.zeros((5, 3)))) == len(fish_outline_reference(np.zeros((5, 3))))
