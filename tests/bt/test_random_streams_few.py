"""Per-agent random numbers for a few agents come from Python ints (bt/random_streams.py:
~20 numpy uint64 calls cost more than the arithmetic): the same bits as the vectorised
SplitMix64 for any seed, uid, node index and draw count, scalar draws included."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.bt import random_streams


def _vectorised(seed: int, uids: np.ndarray, node: int, draws: object) -> np.ndarray:
    saved = random_streams.FEW
    random_streams.FEW = -1
    try:
        return random_streams.uniform(seed, uids, node, draws)  # type: ignore[arg-type]
    finally:
        random_streams.FEW = saved


@pytest.mark.parametrize("count", [0, 1, 2, 5, random_streams.FEW, random_streams.FEW + 1])
def test_few_agents_draw_the_vectorised_numbers(count: int) -> None:
    rng = np.random.default_rng(count)
    for trial in range(300):
        uids = rng.integers(0, 2**64 - 1, count, dtype=np.uint64, endpoint=True)
        if trial < 4:  # the edges of every field
            uids[:] = [0, 2**64 - 1, 1, 2**63][trial]
        draws: object = rng.integers(0, 2**62, count) if trial % 3 else int(rng.integers(9))
        seed = int(rng.integers(-(2**63), 2**63 - 1))
        node = int(rng.integers(0, 100_000))
        got = random_streams.uniform(seed, uids, node, draws)  # type: ignore[arg-type]
        want = _vectorised(seed, uids, node, draws)
        assert got.dtype == np.float64 and got.shape == (count,)
        assert got.tobytes() == want.tobytes()
        assert ((got >= 0.0) & (got < 1.0)).all()


def test_a_broken_mix_is_noticed() -> None:
    """The comparison above can fail: one changed constant changes every number."""
    uids = np.arange(3, dtype=np.uint64)
    want = _vectorised(7, uids, 2, np.zeros(3, dtype=np.int64))
    saved = random_streams._mix_int

    def broken(x: int) -> int:
        return saved(x ^ 1)

    random_streams._mix_int = broken
    try:
        got = random_streams.uniform(7, uids, 2, np.zeros(3, dtype=np.int64))
    finally:
        random_streams._mix_int = saved
    assert not np.array_equal(got, want)
