"""The selected fish's outline in one compiled call (drawn every frame of the live view).

The same loops as :func:`btstudio.render.feedback.fish_outline_reference`, its numpy
reference: per margin (the doubled line) the contour in the fish's vertical plane and
in its horizontal plane, around the spine from snout to tail and back. In numpy that is
some thirty small array operations, ~0.5 ms a frame; here a few microseconds.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def outline_segments(joints: np.ndarray, margins: np.ndarray, widths: np.ndarray) -> np.ndarray:
    """Segments (4·(2J + 2), 2, 3) of the four loops around ``joints`` (J, 3), J ≥ 2.

    ``margins`` (2,) metres between body and line; ``widths`` (2,) the (scale of the
    vertical, of the horizontal) half-width; the body's half-width along it is
    ``length (0.02 + 0.11 sin(π t^0.7))`` at arc-length share ``t``.
    """
    count = joints.shape[0]
    arc = np.zeros(count)
    for i in range(1, count):
        d0 = joints[i, 0] - joints[i - 1, 0]
        d1 = joints[i, 1] - joints[i - 1, 1]
        d2 = joints[i, 2] - joints[i - 1, 2]
        arc[i] = arc[i - 1] + math.sqrt(d0 * d0 + d1 * d1 + d2 * d2)
    length = arc[count - 1]
    fwd = np.empty((count, 3))
    for c in range(3):
        fwd[0, c] = joints[0, c] - joints[1, c]
        for i in range(1, count):
            fwd[i, c] = joints[i - 1, c] - joints[i, c]
    side = np.zeros((count, 3))
    up = np.empty((count, 3))
    for i in range(count):  # btstudio.render.line_geometry.frames_of
        n = math.sqrt(fwd[i, 0] * fwd[i, 0] + fwd[i, 1] * fwd[i, 1] + fwd[i, 2] * fwd[i, 2])
        n = max(n, 1e-12)
        f0, f1, f2 = fwd[i, 0] / n, fwd[i, 1] / n, fwd[i, 2] / n
        s0, s2 = -f2, f0
        ns = math.sqrt(s0 * s0 + s2 * s2)
        if ns < 1e-6:
            s0, s2, ns = 1.0, 0.0, 1.0
        s0, s2 = s0 / ns, s2 / ns
        side[i, 0], side[i, 2] = s0, s2
        up[i, 0] = 0.0 * f2 - s2 * f1
        up[i, 1] = s2 * f0 - s0 * f2
        up[i, 2] = s0 * f1 - 0.0 * f0
    ahead = fwd[0] / math.sqrt(fwd[0, 0] ** 2 + fwd[0, 1] ** 2 + fwd[0, 2] ** 2)
    last = fwd[count - 1]
    behind = last / math.sqrt(last[0] ** 2 + last[1] ** 2 + last[2] ** 2)
    body = np.empty(count)
    for i in range(count):
        t = min(max(arc[i] / length, 0.0), 1.0)
        body[i] = length * (0.02 + 0.11 * np.sin(np.pi * t**0.7))
    per = 2 * count + 2
    out = np.empty((4 * per, 2, 3))
    ring = np.empty((2 * count + 3, 3))
    for k in range(4):
        margin = margins[k // 2]
        reach = margin + 0.03 * length
        axis = up if k % 2 == 0 else side
        scale = widths[k % 2]
        for c in range(3):
            ring[0, c] = joints[0, c] + reach * ahead[c]
            ring[count + 1, c] = joints[count - 1, c] - reach * behind[c]
            ring[2 * count + 2, c] = ring[0, c]
            for i in range(count):
                spread = (body[i] + margin) * (scale * axis[i, c])
                ring[1 + i, c] = joints[i, c] + spread
                ring[2 * count + 1 - i, c] = joints[i, c] - spread
        for s in range(per):
            for c in range(3):
                out[k * per + s, 0, c] = ring[s, c]
                out[k * per + s, 1, c] = ring[s + 1, c]
    return out
