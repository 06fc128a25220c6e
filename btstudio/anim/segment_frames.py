"""Orthonormal frames per spine segment, the renderer's skinning input.

``forward`` points from a segment's tail joint to its head joint (the swimming
direction), ``side`` = forward x up is the fish's right, ``up`` = side x forward.
A bone pointing straight along ``up`` falls back to the x axis for ``side``.
"""

from __future__ import annotations

import numpy as np


def segment_frames(
    joints: np.ndarray, up: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Frames (forward, side, up), each (fish, S, 3), from joints (fish, S+1, 3)."""
    fwd = joints[:, :-1] - joints[:, 1:]
    fwd /= np.maximum(np.linalg.norm(fwd, axis=2, keepdims=True), 1e-300)
    upb = np.broadcast_to(up[:, None, :], fwd.shape)
    side = np.cross(fwd, upb)
    norm = np.linalg.norm(side, axis=2, keepdims=True)
    alt = np.cross(fwd, np.broadcast_to(np.array([1.0, 0.0, 0.0]), fwd.shape))
    side = np.where(norm > 1e-9, side / np.maximum(norm, 1e-300), alt)
    side /= np.maximum(np.linalg.norm(side, axis=2, keepdims=True), 1e-300)
    local_up = np.cross(side, fwd)
    return fwd, side, local_up
