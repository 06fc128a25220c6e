"""Per-agent random numbers that do not depend on the rest of the population.

A node that draws for some agents (e.g. RandomSelector) must give agent *a* the same
numbers whether it is ticked alone or with 10,000 others. We hash
``(seed, agent uid, node index, draw number)`` with SplitMix64, vectorised: draw *k*
of an agent at a node is a pure function of those four values.
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt

_GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_MUL1 = np.uint64(0xBF58476D1CE4E5B9)
_MUL2 = np.uint64(0x94D049BB133111EB)


def _mix(x: npt.NDArray[np.uint64]) -> npt.NDArray[np.uint64]:
    with np.errstate(over="ignore"):
        x = x + _GOLDEN
        x = (x ^ (x >> np.uint64(30))) * _MUL1
        x = (x ^ (x >> np.uint64(27))) * _MUL2
        return x ^ (x >> np.uint64(31))


_M64 = (1 << 64) - 1
FEW = 16  # up to this many agents, Python ints beat ~20 numpy uint64 calls of 3-5 µs each


def _mix_int(x: int) -> int:
    """:func:`_mix` of one value as a Python int (the same bits)."""
    x = (x + 0x9E3779B97F4A7C15) & _M64
    x = ((x ^ (x >> 30)) * 0xBF58476D1CE4E5B9) & _M64
    x = ((x ^ (x >> 27)) * 0x94D049BB133111EB) & _M64
    return x ^ (x >> 31)


def uniform(
    seed: int, uids: npt.NDArray[np.uint64], node_index: int, draws: npt.ArrayLike
) -> npt.NDArray[np.float64]:
    """Uniform numbers in [0, 1), one per agent: a pure function of its arguments."""
    if uids.ndim == 1 and uids.shape[0] <= FEW:  # the same numbers, one agent at a time
        base = _mix_int(seed & _M64)
        index = int(node_index) & _M64
        counts = np.asarray(draws)
        if counts.shape != uids.shape:
            counts = np.broadcast_to(counts, uids.shape)
        out = []
        for uid, count in zip(uids.tolist(), counts.tolist(), strict=True):
            mixed = _mix_int(
                _mix_int(_mix_int(base ^ (int(uid) & _M64)) ^ index) ^ (int(count) & _M64)
            )
            out.append(float(mixed >> 11) * (1.0 / (1 << 53)))
        return np.array(out, dtype=np.float64)
    with np.errstate(over="ignore"):
        key = _mix(np.full(uids.shape, np.uint64(seed & 0xFFFFFFFFFFFFFFFF)))
        key = _mix(key ^ uids.astype(np.uint64))
        key = _mix(key ^ np.uint64(node_index))
        key = _mix(key ^ np.asarray(draws).astype(np.uint64))
    return (key >> np.uint64(11)).astype(np.float64) * (1.0 / (1 << 53))
