"""Bone lengths hold to 1e-6 relative in every mode, every frame, in long random swims."""

from __future__ import annotations

import numpy as np
import pytest
from anim_swim import Swimmer, make

MODES = ["spring", "sine", "path"]


@pytest.mark.parametrize(
    "mode, smoothing", [("spring", True), ("spring", False), ("sine", True), ("path", False)]
)
def test_segment_lengths_preserved_in_long_random_swims(mode: str, smoothing: bool) -> None:
    n = 12
    rng = np.random.default_rng(11)
    loco = make(
        n, rng.uniform(0.02, 0.12, n), seed=3, mode=mode, smoothing=smoothing, stiffness=0.3
    )
    sw = Swimmer(loco)
    speed = np.zeros(n)
    yaw_rate = np.zeros(n)
    pitch = np.zeros(n)
    worst = 0.0
    for i in range(800):
        if i % 30 == 0:  # new random manoeuvre: sprints, stops, sharp turns, climbs
            speed = rng.choice([0.0, 0.5, 2.0, 6.0, 15.0], n) * loco.body_length
            yaw_rate = rng.normal(0.0, 4.0, n) * (rng.random(n) < 0.7)
            pitch = rng.normal(0.0, 0.5, n)
        pose = sw.step(speed, yaw_rate, pitch)
        lengths = np.linalg.norm(np.diff(pose.joints, axis=1), axis=2)
        rel = np.abs(lengths / loco.bones - 1.0)
        worst = max(worst, float(rel.max()))
        assert np.all(np.isfinite(pose.joints))
    assert worst <= 1e-6, worst
