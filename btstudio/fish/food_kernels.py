"""The compiled food choice of every fish asking (numba, GIL released).

Import this module lazily (inside functions): ``btstudio validate`` never loads numba.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def choose_food(
    fish: np.ndarray,
    fish_pos: np.ndarray,
    radius: np.ndarray,
    appeal: np.ndarray,
    low: np.ndarray,
    high: np.ndarray,
    boldness: np.ndarray,
    current: np.ndarray,
    food_pos: np.ndarray,
    food_kind: np.ndarray,
    food_ident: np.ndarray,
    holder: np.ndarray,
    holder_boldness: np.ndarray,
    margin: float,
    keep_bonus: float,
) -> tuple[np.ndarray, np.ndarray]:
    """Row and distance of each asking fish's best food item (-1 / inf: none).

    Row ``i`` of the fish inputs is fish ``fish[i]``; the food inputs are the living
    items only. An item is a candidate when its kind appeals (``appeal[i, kind] > 0``),
    its height lies in ``[low[i], high[i]]``, its distance is within ``radius[i]`` times
    the appeal, and nobody holds it — or the fish holds it, or is bolder than its
    holder by more than ``margin``. The best candidate has the smallest distance /
    appeal, the current target (``current[i]``, an ident) counted ``keep_bonus`` times
    nearer so equal items do not make the fish dither. Ties go to the lower row.
    """
    n = fish.shape[0]
    m = food_pos.shape[0]
    best = np.full(n, -1, dtype=np.int64)
    best_d = np.full(n, np.inf)
    for i in range(n):
        me = fish[i]
        px, py, pz = fish_pos[i, 0], fish_pos[i, 1], fish_pos[i, 2]
        score = np.inf
        for j in range(m):
            a = appeal[i, food_kind[j]]
            if a <= 0.0:
                continue
            y = food_pos[j, 1]
            if y < low[i] or y > high[i]:
                continue
            h = holder[j]
            if h >= 0 and h != me and boldness[i] <= holder_boldness[j] + margin:
                continue
            dx, dy, dz = food_pos[j, 0] - px, y - py, food_pos[j, 2] - pz
            d = np.sqrt(dx * dx + dy * dy + dz * dz)
            if d > radius[i] * a:
                continue
            s = d / a
            if food_ident[j] == current[i]:
                s *= keep_bonus
            if s < score:
                score = s
                best[i] = j
                best_d[i] = d
    return best, best_d
