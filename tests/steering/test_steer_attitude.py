"""Level above / inside / below the depth band, band overrides, and balance."""

from __future__ import annotations

import numpy as np
from numpy.testing import assert_allclose
from steer_support import MF, run, world

from btstudio.steering.behaviours.attitude import balance, level
from btstudio.steering.profile import BehaviourEntry

E = BehaviourEntry.of
H = 0.5  # tank height; the test species' band is 40 % .. 80 % = 0.2 .. 0.4 m


def test_level_below_inside_above_the_band() -> None:
    w = world([[0.5, 0.15, 0.2], [0.5, 0.3, 0.2], [0.5, 0.43, 0.2]])
    force = run(level, w, E("level", falloff=0.05, gain=1.0))
    assert_allclose(force[0], [0.0, MF * 0.05 / 0.05, 0.0])  # 0.05 below 0.2
    assert_allclose(force[1], 0.0)
    assert_allclose(force[2], [0.0, -MF * 0.03 / 0.05, 0.0])  # 0.03 above 0.4


def test_level_entry_overrides_the_species_band() -> None:
    w = world([[0.5, 0.3, 0.2]])
    force = run(level, w, E("level", band_low=0.0, band_high=0.2, falloff=0.1, gain=2.0))
    assert_allclose(force[0], [0.0, -2.0 * MF * (0.3 - 0.1) / 0.1, 0.0])


def test_balance_drives_heading_to_horizontal() -> None:
    up30 = [np.cos(np.pi / 6) * 0.1, np.sin(np.pi / 6) * 0.1, 0.0]
    w = world([[0.5, 0.3, 0.2], [0.5, 0.3, 0.2]], [up30, [0.1, 0.0, 0.0]])
    force = run(balance, w, E("balance", gain=1.0))
    assert_allclose(force[0], [0.0, -0.5 * MF, 0.0])
    assert_allclose(force[1], 0.0)
