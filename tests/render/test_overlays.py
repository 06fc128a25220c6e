"""Overlay geometry builders, without GL: what each draws and for which fish."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.render.frame import FishFrame, FrameInput, RestPlace
from btstudio.render.overlay_data import OVERLAYS, OverlayData
from btstudio.render.overlays import (
    OverlaySelection,
    arrows,
    avoidance,
    bender,
    build_overlays,
    circles,
    feelers,
    forces,
    radar,
)

ALL = np.arange(3)


def data() -> OverlayData:
    pos = np.array([[0.2, 0.2, 0.2], [0.6, 0.3, 0.2], [1.0, 0.1, 0.3]])
    fwd = np.array([[1.0, 0, 0], [0, 0, 1.0], [-1.0, 0, 0]])
    return OverlayData(position=pos, forward=fwd, velocity=fwd * 0.1, radius=np.full(3, 0.01))


def test_circles_lie_on_the_circle() -> None:
    segs = circles(
        np.array([[1.0, 2, 3]]),
        np.array([[1.0, 0, 0]]),
        np.array([[0, 0, 1.0]]),
        np.array([0.5]),
        12,
    )
    assert segs.shape == (12, 2, 3)
    r = np.linalg.norm(segs.reshape(-1, 3) - [1, 2, 3], axis=1)
    assert np.allclose(r, 0.5)
    assert np.allclose(segs[:, :, 1], 2.0)


def test_arrow_shaft_ends_at_the_vector_tip_and_zero_vectors_vanish() -> None:
    segs = arrows(np.array([[0.0, 0, 0], [1, 1, 1]]), np.array([[0.0, 0.2, 0], [0, 0, 0]]))
    assert segs.shape == (3, 2, 3)
    assert np.allclose(segs[0], [[0, 0, 0], [0, 0.2, 0]])
    assert np.all(segs[1:, 1, 1] < 0.2)  # head strokes point back down the shaft


def test_radar_cone_radius_and_field_of_view() -> None:
    d = data()
    d.radar = {"cohesion": (np.array([0.3, 0.3, np.nan]), np.array([60.0, 60.0, np.nan]))}
    lines = radar(d, ALL)
    pts = lines.segments.reshape(-1, 3)
    # only fish 0 and 1 have the behaviour; every point is within the radius of its fish
    near0 = np.linalg.norm(pts - d.position[0], axis=1)
    near1 = np.linalg.norm(pts - d.position[1], axis=1)
    assert np.all(np.minimum(near0, near1) <= 0.3 + 1e-6)
    assert np.all(np.linalg.norm(pts - d.position[2], axis=1) > 0.1)
    # fish 0 looks along +x with a 60° half-angle: nothing behind it
    mine = pts[near0 < near1]
    rel = mine - d.position[0]
    dist = np.linalg.norm(rel, axis=1)
    far = dist > 1e-9
    cos = rel[far, 0] / dist[far]
    assert cos.min() >= np.cos(np.radians(60)) - 1e-6
    assert np.all(lines.colours[:, 1] > 0.9)  # cohesion is green


def test_feelers_turn_red_and_mark_penetration() -> None:
    d = data()
    d.feeler_tips = (d.position + 0.05 * d.forward)[:, None, :]
    d.feeler_penetration = np.array([[0.0], [0.02], [0.0]])
    lines = feelers(d, ALL)
    assert len(lines) == 3 + 3  # three feelers plus one 3-axis cross
    red = lines.colours[:, 0] > 0.9
    assert red.sum() == 1 + 3
    cross = lines.segments[3:]
    assert np.allclose(cross.mean(axis=1), d.feeler_tips[1, 0])
    assert np.linalg.norm(cross[0, 1] - cross[0, 0]) == pytest.approx(2 * (0.004 + 0.02))


def test_avoidance_cylinder_and_threat_sphere() -> None:
    d = data()
    d.avoid_length = np.array([0.1, 0.1, 0.1])
    d.threat_index = np.array([0, -1, -1])
    d.obstacle_centres = np.array([[0.35, 0.2, 0.2]])
    d.obstacle_radii = np.array([0.05])
    lines = avoidance(d, np.array([0]))
    pts = lines.segments.reshape(-1, 3)
    on_sphere = np.abs(np.linalg.norm(pts - [0.35, 0.2, 0.2], axis=1) - 0.05) < 1e-6
    assert on_sphere.sum() >= 3 * 24 * 2 - 2
    cyl = lines.segments[: 2 * 10 + 4]  # two 10-segment rims and 4 side lines
    assert cyl.reshape(-1, 3)[:, 0].max() == pytest.approx(0.3)  # 0.1 ahead of x = 0.2


def test_bender_draws_only_valid_support_points() -> None:
    d = data()
    d.support_points = np.full((3, 5, 3), np.nan)
    d.support_points[0, :3] = [[0.2, 0.2, 0.2], [0.19, 0.2, 0.2], [0.18, 0.2, 0.2]]
    d.support_counts = np.array([3, 0, 0])
    lines = bender(d, ALL)
    assert np.all(np.isfinite(lines.segments))
    assert len(lines) == 2 + 3 * 3  # two path segments, three crosses


def test_forces_one_colour_per_behaviour_plus_white_combined() -> None:
    d = data()
    d.forces = {
        "separation": np.tile([0.0, 0.001, 0], (3, 1)),
        "seek": np.tile([0.001, 0, 0], (3, 1)),
    }
    d.combined_force = np.tile([0.001, 0.001, 0], (3, 1))
    lines = forces(d, np.array([1]), OverlaySelection(force_scale=10.0))
    assert len(lines) == 9
    shafts = lines.segments[::3]
    assert np.allclose(shafts[:, 0], d.position[1])
    assert np.allclose(shafts[2, 1] - shafts[2, 0], [0.01, 0.01, 0])
    assert np.allclose(lines.colours[6:], 1.0)


def test_selection_filters_fish_by_scope() -> None:
    species = np.array([0, 1, 1, 0])
    assert list(OverlaySelection(scope="selected").fish_indices(species, 2)) == [2]
    assert list(OverlaySelection(scope="species").fish_indices(species, 2)) == [1, 2]
    assert list(OverlaySelection(scope="species", species=0).fish_indices(species, None)) == [0, 3]
    assert list(OverlaySelection(scope="all").fish_indices(species, None)) == [0, 1, 2, 3]
    assert len(OverlaySelection(scope="selected").fish_indices(species, None)) == 0


def test_parse_overlay_names() -> None:
    assert OverlaySelection.parse("all") == frozenset(OVERLAYS)
    assert OverlaySelection.parse("radar, forces") == {"radar", "forces"}
    with pytest.raises(ValueError, match="unknown overlay 'fish'"):
        OverlaySelection.parse("radar,fish")


def test_build_overlays_only_for_selected_fish_plus_selection_ring() -> None:
    d = data()
    frame = FrameInput(
        fish=FishFrame.single_group(np.zeros((3, 8, 3)), np.array([0, 0, 1])),
        overlays=d,
        selected=1,
        rest_places=[RestPlace("r", "bottom", np.array([0.5, 0.01, 0.2]), 0.05)],
    )
    lines, labels = build_overlays(frame, OverlaySelection(frozenset({"velocity"}), "selected"))
    starts = lines.segments[:, 0]
    assert np.allclose(lines.segments[0, 0], d.position[1])
    assert np.all(np.linalg.norm(starts - d.position[1], axis=1) < 0.06)
    assert labels == []
    d.labels = ["a", "b", "c"]
    lines, labels = build_overlays(frame, OverlaySelection(frozenset({"labels", "rest"}), "all"))
    assert [t for _, t, _ in labels] == ["a", "b", "c"]
    ring = lines.segments[:24].reshape(-1, 3)
    assert np.allclose(np.linalg.norm(ring - [0.5, 0.01, 0.2], axis=1), 0.05, atol=1e-6)
