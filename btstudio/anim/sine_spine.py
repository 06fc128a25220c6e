"""The reference BCF model: a travelling sine with amplitude growing toward the tail.

``z_j = A_1 * (1 + gain * j) * sin(theta - lag * j)`` for joints ``j = 0..S-1`` behind the
snout (thesis §4.3.1, corrected). Unlike the thesis, ``theta`` is the accumulated drive
phase rather than ``2 pi f t``, so changing the frequency no longer makes every segment
jump; amplitude changes still act on all segments at once (no propagation delay), which
is what the spring/mass spine improves on.
"""

from __future__ import annotations

import numpy as np

from btstudio.anim.gait import SpringTuning


def sine_offsets(
    tuning: SpringTuning, segments: int, theta: np.ndarray, half_tail: np.ndarray, gain_ratio: float
) -> np.ndarray:
    """Lateral offsets (fish, segments) for phases ``theta`` and half tail amplitudes (m).

    ``gain_ratio`` is the last joint's amplitude over the first's (the species'
    ``tail_gain``), reached by a linear rise; the per-joint lag equals the spring
    spine's so both models show the same wave shape.
    """
    j = np.arange(segments, dtype=float)
    gain = (gain_ratio - 1.0) / max(segments - 1, 1)
    profile = (1.0 + gain * j) / (1.0 + gain * (segments - 1))
    return (half_tail[:, None] * profile[None, :]) * np.sin(
        theta[:, None] - tuning.stage_lag * j[None, :]
    )
