"""The static-scenery cache (ui.gl.static_cache) draws what the direct path draws.

The frames are rendered in a fresh process (``static_cache_scenes.py``: headless EGL) both
ways at the same simulated moment, and compared pixel by pixel.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

HERE = Path(__file__).resolve().parent


@pytest.fixture(scope="module")
def scenes(tmp_path_factory: pytest.TempPathFactory) -> dict[str, np.ndarray]:
    out = tmp_path_factory.mktemp("gl") / "cache.npz"
    env = {k: v for k, v in os.environ.items() if k != "PYOPENGL_PLATFORM"}
    result = subprocess.run(
        [sys.executable, str(HERE / "static_cache_scenes.py"), str(out)],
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


def _diff(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.abs(a.astype(np.int16) - b.astype(np.int16)).max(axis=2)


@pytest.mark.parametrize("name", ["first", "later", "moved", "night"])
def test_a_freshly_drawn_cache_gives_the_direct_image(
    scenes: dict[str, np.ndarray], name: str
) -> None:
    diff = _diff(scenes[f"{name}_direct"], scenes[f"{name}_cached"])
    # the same pixels but for a few depth ties between fish and scenery (drawing order)
    assert (diff > 2).mean() < 0.001, (name, int(diff.max()), float((diff > 2).mean()))
    assert scenes[f"{name}_direct"].std() > 10  # a real picture, not a blank one


def test_the_cache_is_drawn_again_only_when_camera_light_or_caustics_moved(
    scenes: dict[str, np.ndarray],
) -> None:
    # first: new; soon (+0.1 s): kept; later (+0.5 s): caustics; moved: camera; night: light
    assert scenes["redraws"].tolist() == [1, 1, 2, 3, 4]


def test_frames_that_would_redraw_the_cache_anyway_are_drawn_directly_until_it_pays(
    scenes: dict[str, np.ndarray],
) -> None:
    # after the five frames above (four redraws): six frames 0.5 s apart, all stale, are
    # drawn directly (no redraw); then frames 0.01 s apart bring the cache back, once
    assert scenes["run_redraws"].tolist() == [4] * 9 + [5] * 3
    assert _diff(scenes["fast_direct"], scenes["fast_cached"]).max() == 0


def test_a_kept_cache_differs_only_by_the_caustics_of_a_tenth_of_a_second(
    scenes: dict[str, np.ndarray],
) -> None:
    diff = _diff(scenes["soon_direct"], scenes["soon_cached"])
    assert int(diff.max()) <= 40
    assert (diff > 8).mean() < 0.01


def test_a_multisampled_target_turns_the_cache_off_and_draws_directly(
    scenes: dict[str, np.ndarray],
) -> None:
    assert not bool(scenes["ms_cache_on"])
    assert _diff(scenes["ms_direct"], scenes["ms_cached"]).max() <= 2
