"""Orthonormal frames per spine segment, the renderer's skinning input.

``forward`` points from a segment's tail joint to its head joint (the swimming
direction), ``side`` = forward x up is the fish's right, ``up`` = side x forward.
A bone pointing straight along ``up`` falls back to the x axis for ``side``.
"""

from __future__ import annotations

import numpy as np

from btstudio.anim.vec import cross, norm


def segment_frames(joints: np.ndarray, up: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Frames (forward, side, up), each (fish, S, 3), from joints (fish, S+1, 3)."""
    fwd = joints[:, :-1] - joints[:, 1:]
    fwd /= np.maximum(norm(fwd), 1e-300)[..., None]
    side = cross(fwd, up[:, None, :])
    length = norm(side)
    bad = length <= 1e-9
    side /= np.maximum(length, 1e-9)[..., None]
    if bad.any():  # a bone along up (vertical): take any horizontal side
        alt = cross(fwd[bad], np.array([1.0, 0.0, 0.0]))
        side[bad] = alt / np.maximum(norm(alt), 1e-300)[..., None]
    local_up = cross(side, fwd)
    return fwd, side, local_up
