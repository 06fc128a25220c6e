"""Pixels of the rendered default aquarium (headless EGL, software OpenGL).

The scenes are rendered once in a fresh process (``gl_scenes.py``: PyOpenGL's platform is
fixed per process) and the images are checked here against where the scene projects.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent
W, H = 640, 360


@pytest.fixture(scope="module")
def scenes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, np.ndarray]:
    out = tmp_path_factory.mktemp("gl") / "scenes.npz"
    env = {k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"}
    result = subprocess.run(
        [sys.executable, str(HERE / "gl_scenes.py"), str(out)],
        capture_output=True,
        text=True,
        timeout=300,
        env=env,
    )
    if result.returncode != 0 and "EglError" in result.stderr:
        pytest.skip(f"no headless EGL here: {result.stderr.strip().splitlines()[-1]}")
    assert result.returncode == 0, result.stderr
    with np.load(out) as data:
        return {k: data[k] for k in data.files}


def _window(image: np.ndarray, x: float, y: float, r: int) -> np.ndarray:
    xi, yi = int(round(x)), int(round(y))
    return image[max(yi - r, 0) : yi + r + 1, max(xi - r, 0) : xi + r + 1]


def test_image_is_not_blank(scenes: dict[str, np.ndarray]) -> None:
    image = scenes["base"]
    assert image.shape == (H, W, 3)
    assert image.std() > 20
    assert len(np.unique(image.reshape(-1, 3), axis=0)) > 2000


def test_fish_are_drawn_where_their_positions_project(scenes: dict[str, np.ndarray]) -> None:
    fish_mask = np.abs(scenes["base"].astype(int) - scenes["no_fish"].astype(int)).sum(axis=2) > 30
    species = scenes["species"]
    inside = np.all(np.isfinite(scenes["centre_px"]), axis=1)
    found = np.array(
        [
            inside[i] and _window(fish_mask, *scenes["centre_px"][i], 4).any()
            for i in range(len(species))
        ]
    )
    for s in np.unique(species):
        mine = species == s
        assert found[mine].mean() >= 0.6, (
            f"species {s}: fish found at {found[mine].sum()}/{mine.sum()}"
        )
    # and nowhere far from any fish: every changed pixel is near some projected fish
    ys, xs = np.nonzero(fish_mask)
    near = np.min(
        np.hypot(
            xs[:, None] - scenes["centre_px"][None, :, 0],
            ys[:, None] - scenes["centre_px"][None, :, 1],
        ),
        axis=1,
    )
    assert np.percentile(near, 99) < 40


def test_each_species_colour_is_where_its_fish_are(scenes: dict[str, np.ndarray]) -> None:
    pure, no_fish = scenes["pure"].astype(float), scenes["no_fish"].astype(int)
    mask = np.abs(pure.astype(int) - no_fish).sum(axis=2) > 30
    colours = scenes["pure_colours"]
    norm = pure / np.maximum(pure.max(axis=2, keepdims=True), 1.0)
    # classify each pixel by the nearest pure species colour (chromaticity)
    dist = np.linalg.norm(norm[:, :, None, :] - colours[None, None], axis=3)
    label = np.where(mask, np.argmin(dist, axis=2), -1)
    species = scenes["species"]
    for s in np.unique(species):
        hits = 0
        fish = np.nonzero(species == s)[0]
        for i in fish:
            win = _window(label, *scenes["centre_px"][i], 4)
            win = win[win >= 0]
            if len(win) and np.mean(win == s) >= 0.5:
                hits += 1
        assert hits >= max(1, 0.5 * len(fish)), f"species {s}: colour at {hits}/{len(fish)} fish"


def test_sand_bottom_is_drawn(scenes: dict[str, np.ndarray]) -> None:
    image = scenes["no_fish"].astype(int)
    sandy = []
    for x, y in scenes["floor_px"]:
        r, g, b = _window(image, x, y, 1).reshape(-1, 3).mean(axis=0)
        sandy.append(r > b + 15 and g > b + 8 and (r + g + b) / 3 > 90)
    assert np.mean(sandy) >= 0.8


def test_glass_edges_are_drawn(scenes: dict[str, np.ndarray]) -> None:
    image = scenes["no_fish"].astype(int)
    segments = scenes["edges_px"].reshape(-1, 2, 2)
    bright = []
    for a, b in segments:
        for t in np.linspace(0.1, 0.9, 9):
            x, y = a + t * (b - a)
            if not (2 <= x < W - 2 and 2 <= y < H - 2):
                continue
            on_line = _window(image, x, y, 1).reshape(-1, 3).sum(axis=1).max()
            d = b - a
            normal = np.array([-d[1], d[0]]) / max(np.hypot(*d), 1e-9)
            off = [
                _window(image, *(np.array([x, y]) + k * normal), 0).reshape(-1, 3).sum(axis=1)
                for k in (-6, 6)
            ]
            beside = min(float(o.mean()) for o in off if len(o))
            bright.append(on_line > beside + 40)
    assert len(bright) > 40 and np.mean(bright) >= 0.7


def test_overlay_changes_pixels_only_where_its_geometry_projects(
    scenes: dict[str, np.ndarray],
) -> None:
    diff = np.any(scenes["with_overlay"] != scenes["plain"], axis=2)
    assert diff.sum() > 30
    px = scenes["overlay_px"]
    px = px[np.all(np.isfinite(px), axis=1)]
    x0, y0 = px.min(axis=0) - 3
    x1, y1 = px.max(axis=0) + 3
    ys, xs = np.nonzero(diff)
    assert np.all((xs >= x0) & (xs <= x1) & (ys >= y0) & (ys <= y1))
    # the region outside the overlay's box is identical pixel for pixel
    outside = np.ones_like(diff)
    outside[max(int(y0), 0) : int(y1) + 1, max(int(x0), 0) : int(x1) + 1] = False
    assert not diff[outside].any()
    assert diff[max(int(y0), 0) : int(y1) + 1, max(int(x0), 0) : int(x1) + 1].any()


def test_night_is_visibly_darker(scenes: dict[str, np.ndarray]) -> None:
    assert scenes["night"].mean() < 0.6 * scenes["base"].mean()
    assert scenes["night"].std() > 3  # still readable


def test_culling_the_fish_inner_faces_changes_no_pixel(scenes: dict[str, np.ndarray]) -> None:
    """The fish batch is drawn with back faces culled (half the triangles): a close-up of
    a fish looks the same as with every face drawn (a wrong winding would show the fish
    inside out: thousands of pixels off)."""
    culled, unculled = scenes["close_culled"].astype(int), scenes["close_unculled"].astype(int)
    assert np.abs(culled - scenes["base"].astype(int)).sum(axis=2).mean() > 5  # a close-up
    diff = np.abs(culled - unculled).sum(axis=2)
    assert (diff > 30).sum() == 0


def test_plants_sway_in_the_vertex_shader_as_on_the_cpu(scenes: dict[str, np.ndarray]) -> None:
    """The blades moved by the plant shader (after a simulated day: the time is folded)
    land on the same pixels as the CPU reference (PlantField.at), and not where they rest."""
    gpu, cpu = scenes["plants_gpu"].astype(int), scenes["plants_cpu"].astype(int)
    rest = scenes["plants_rest"].astype(int)
    assert np.abs(gpu - cpu).max() <= 2
    assert (np.abs(gpu - rest).sum(axis=2) > 30).sum() > 200  # the sway is visible
