"""Row-wise vector helpers for ``(n, 3)`` float arrays (one row per fish).

Every steering behaviour and the integrator work on whole arrays at once; these helpers
keep the common operations (length, normalise, truncate) allocation-light and safe for
zero vectors (a zero row stays zero instead of becoming NaN). :func:`einsum` is numpy's
einsum without its Python dispatch layer (the per-call cost matters at 50 fish).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]
IntArray = NDArray[np.int64]
BoolArray = NDArray[np.bool_]

try:  # the C entry point of np.einsum: same results, half the per-call cost
    from numpy._core.multiarray import c_einsum as einsum
except ImportError:  # pragma: no cover - other numpy layouts
    einsum = np.einsum

UP = np.array([0.0, 1.0, 0.0])
EPS = 1e-12


def per_row(value: object, m: int, dtype: type = float) -> np.ndarray:
    """``value`` (a scalar or one value per row) as an array of ``m`` values.

    An array that already has that shape and dtype is returned as is (no wrapping).
    """
    if isinstance(value, np.ndarray) and value.shape == (m,) and value.dtype == dtype:
        return value
    return np.broadcast_to(np.asarray(value, dtype=dtype), (m,))


def lengths(v: FloatArray) -> FloatArray:
    """Euclidean length of each row of ``v`` (shape ``(n,)``)."""
    return np.sqrt(einsum("ij,ij->i", v, v))


def dots(a: FloatArray, b: FloatArray) -> FloatArray:
    """Row-wise dot product of two ``(n, 3)`` arrays."""
    return einsum("ij,ij->i", a, b)


def normalized(v: FloatArray) -> FloatArray:
    """Unit rows of ``v``; rows of (near) zero length become zero rows."""
    n = lengths(v)
    scale = np.where(n > EPS, 1.0 / np.maximum(n, EPS), 0.0)
    return v * scale[:, None]


def truncated(v: FloatArray, limit: FloatArray | float) -> FloatArray:
    """Rows of ``v`` shortened to at most ``limit`` (scalar or per row), direction kept."""
    n = lengths(v)
    lim = per_row(limit, n.shape[0])
    scale = np.where(n > lim, lim / np.maximum(n, EPS), 1.0)
    return v * scale[:, None]


def left_of(forward: FloatArray) -> FloatArray:
    """Horizontal unit vector to the fish's left: ``normalize(UP x forward)``.

    With x right, y up and z away from the front glass, "left" of a fish heading +x is
    -z; positive multiples of this vector turn a fish counter-clockwise seen from above
    (a positive rotation about +y). A fish heading straight up or down gets zero.
    """
    side = np.empty_like(forward)
    side[:, 0] = forward[:, 2]
    side[:, 1] = 0.0
    side[:, 2] = -forward[:, 0]
    return normalized(side)
