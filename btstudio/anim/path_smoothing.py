"""Optional smoothing of the travelled path: one step of cubic B-spline subdivision.

The thesis (§4.4.1) interpolates linearly and asks for B-splines as the improvement:
with linear interpolation the body rides "on angular rails" unless the support points
are dense. One subdivision step of the uniform cubic B-spline doubles the vertices -
new edge points ``(P_k + P_k+1) / 2`` and moved vertices ``(P_k-1 + 6 P_k + P_k+1) / 8`` -
and converges to the spline through repeated steps; one step already removes the kinks.
The head vertex stays exactly where the fish is (the bender starts there) and so does
the last valid vertex.

Paths here are coordinate-major, shape (3, fish, vertices), the layout the curve
bender gathers from.
"""

from __future__ import annotations

import numpy as np


def subdivide(path: np.ndarray, count: np.ndarray, out: np.ndarray) -> np.ndarray:
    """Smooth ``path`` (3, fish, m) with ``count`` valid vertices into ``out``.

    ``out`` is (3, fish, 2 m - 1) (e.g. the first rows of a larger buffer); of it
    ``2 count - 1`` vertices are valid. Returns the new valid counts.
    """
    fish = path.shape[1]
    out[:, :, 1::2] = path[:, :, :-1]
    out[:, :, 1::2] += path[:, :, 1:]
    out[:, :, 1::2] *= 0.5
    inner = out[:, :, 2:-1:2]
    np.add(path[:, :, :-2], path[:, :, 2:], out=inner)
    inner *= 0.125
    inner += 0.75 * path[:, :, 1:-1]
    out[:, :, 0] = path[:, :, 0]
    out[:, :, -1] = path[:, :, -1]
    last = count - 1
    rows = np.arange(fish)
    out[:, rows, 2 * last] = path[:, rows, last]
    return 2 * count - 1
