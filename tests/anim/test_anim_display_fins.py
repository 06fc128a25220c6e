"""The display posture is blended into the fin angles inside the compiled frame: equal
to :func:`~btstudio.anim.fins.spread_fins` for displaying fish, untouched for the rest."""

from __future__ import annotations

import numpy as np

from btstudio.anim.fins import DISPLAY_DORSAL, DISPLAY_PECTORAL, spread_fins
from btstudio.bench.bench_anim import DT, make_pair


def _two_swims(display: np.ndarray) -> tuple[list, list]:
    plain, shown = [], []
    loco_a, swim_a = make_pair(6, seed=4)
    loco_b, swim_b = make_pair(6, seed=4)
    for _ in range(40):
        plain.append(loco_a.update(*swim_a.step(), DT).fins)
        shown.append(loco_b.update(*swim_b.step(), DT, display=display).fins)
    return plain, shown


def test_displaying_fish_get_spread_fins_and_the_others_keep_theirs() -> None:
    display = np.array([0.0, 0.25, 1.0, 0.0, 0.6, 2.0])  # 2.0 counts as full display
    plain, shown = _two_swims(display)
    names = ("pectoral_left", "pectoral_right", "dorsal_raise", "dorsal", "caudal")
    for a, b in zip(plain, shown, strict=True):
        want = spread_fins(a, display)
        for name in names:
            got, base = getattr(b, name), getattr(a, name)
            np.testing.assert_allclose(got, getattr(want, name), rtol=0, atol=1e-15)
            np.testing.assert_array_equal(got[display == 0.0], base[display == 0.0])
    last = shown[-1]
    assert np.all(last.pectoral_left[[2, 5]] == DISPLAY_PECTORAL)  # full display: held open
    assert np.all(last.dorsal_raise[[2, 5]] == DISPLAY_DORSAL)
    assert not np.allclose(last.pectoral_left[1], plain[-1].pectoral_left[1])
