"""The benchmark's per-fish Python loop is the same algorithm as the numpy reference."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.bench.bench_anim import DT, ScalarLocomotion, make_pair


@pytest.mark.parametrize("smoothing", [True, False])
def test_python_loop_baseline_matches_the_vectorised_update(smoothing: bool) -> None:
    loco, swim = make_pair(6, seed=5, smoothing=smoothing, reference=True)
    scalar = ScalarLocomotion(loco)
    for frame in range(150):
        if frame == 60:
            swim.yaw_rate = swim.yaw_rate * -3.0  # sharp turns: blend and path trimming
        pos, vel, fwd = swim.step()
        pose = loco.update(pos, vel, fwd, DT)
        joints = np.array(scalar.update(pos, vel, fwd, DT))
        np.testing.assert_allclose(joints, pose.joints, rtol=0, atol=1e-9 * 0.12)
    assert np.abs(pose.joints[:, -1] - pose.joints[:, 0]).max() > 0.01
