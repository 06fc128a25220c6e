"""Scenery builders (sand, decorations, plants, glass) and the PNG codec, without GL."""

from __future__ import annotations

import numpy as np

from btstudio.render.frame import Decoration, TankView
from btstudio.render.lighting import lighting
from btstudio.render.png import decode_png, encode_png, write_png
from btstudio.render.scenery import (
    PlantField,
    build_static,
    food_mesh,
    glass_edges,
    sand_height,
)

TANK = TankView()
DECOS = [
    Decoration("r", "rock", np.array([[0.3, 0.05, 0.2]]), np.array([0.06])),
    Decoration(
        "w", "root", np.array([[0.5, 0.03, 0.1], [0.6, 0.08, 0.15]]), np.array([0.02, 0.015])
    ),
    Decoration(
        "p", "plant", np.array([[0.9, 0.05, 0.1], [0.9, 0.15, 0.1]]), np.array([0.05, 0.04])
    ),
]


def test_static_scene_is_inside_the_tank_and_indices_valid() -> None:
    mesh = build_static(TANK, DECOS)
    assert mesh.indices.max() < mesh.vertex_count
    lo, hi = mesh.positions.min(axis=0), mesh.positions.max(axis=0)
    assert np.all(lo >= -0.01) and np.all(hi <= np.array(TANK.size) + 0.01)
    sand = sand_height(np.array([0.6]), np.array([0.2]), TANK)
    assert 0.01 < sand[0] < 0.06


def test_rock_vertices_stay_near_their_sphere() -> None:
    mesh = build_static(TANK, DECOS[:1])
    near = np.linalg.norm(mesh.positions - [0.3, 0.05, 0.2], axis=1) < 0.1
    assert near.sum() > 100


def test_plants_sway_over_time_but_stay_rooted() -> None:
    plants = PlantField(TANK, DECOS)
    assert plants.count >= 10
    a, b = plants.at(0.0), plants.at(1.7)
    assert a.indices.max() < a.vertex_count
    moved = np.linalg.norm(a.positions - b.positions, axis=1)
    per_blade = moved.reshape(plants.count, -1)
    assert np.all(per_blade[:, :2] < 1e-9)  # roots (first cross-section) do not move
    assert per_blade[:, -2:].max() > 0.003  # tips do


def test_a_clump_in_a_corner_never_grows_through_the_glass() -> None:
    # the community tank's corner thickets: sphere centres 3.5 cm from two walls
    corner = Decoration(
        "c",
        "plant",
        np.array([[0.035, 0.035 + 0.045 * k, 0.035] for k in range(7)] + [[1.165, 0.3, 0.415]]),
        np.array([0.05 - 0.002 * k for k in range(7)] + [0.04]),
    )
    plants = PlantField(TANK, [corner])
    size = np.array(TANK.size)
    for t in np.linspace(0.0, 14.0, 57):  # the sway's whole range
        centre = plants.at(float(t)).positions.reshape(plants.count, -1, 2, 3).mean(axis=2)
        assert centre[..., 0].min() >= 0.008 - 1e-6 and centre[..., 2].min() >= 0.008 - 1e-6
        assert np.all(centre[..., [0, 2]] <= size[[0, 2]] - 0.008 + 1e-6)
    # leans that point into the tank are kept: not every blade stands upright
    assert np.ptp(plants.leans[:, 0]) > 0.2 and np.ptp(plants.leans[:, 1]) > 0.2


def test_food_and_glass() -> None:
    food = food_mesh(np.array([[0.1, 0.2, 0.3], [0.5, 0.5, 0.2]]))
    assert food.vertex_count > 0
    centres = food.positions.reshape(2, -1, 3).mean(axis=1)
    assert np.allclose(centres, [[0.1, 0.2, 0.3], [0.5, 0.5, 0.2]], atol=1e-3)
    edges = glass_edges(TANK)
    assert edges.shape == (12, 2, 3)
    lengths = sorted(np.round(np.linalg.norm(edges[:, 1] - edges[:, 0], axis=1), 6))
    assert lengths == [0.45] * 4 + [0.5] * 4 + [1.2] * 4


def test_night_is_darker_and_bluer_than_day() -> None:
    day, night = lighting(1.0), lighting(0.05)
    assert night.key.sum() < 0.4 * day.key.sum()
    assert night.key[2] > night.key[0]
    assert night.caustics < day.caustics


def test_png_round_trip(tmp_path) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(0)
    img = rng.integers(0, 256, (7, 5, 3), dtype=np.uint8)
    data = encode_png(img)
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    assert np.array_equal(decode_png(data), img)
    write_png(tmp_path / "x.png", img)
    assert (tmp_path / "x.png").read_bytes() == data
