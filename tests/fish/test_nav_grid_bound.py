"""The navigation grid stays within NAV_CELLS_MAX cells whatever the tank (issue 15: a
100 x 100 x 1e-6 m tank once built a 2.4 GB grid)."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.fish.navigation import NavGrid, Navigator, bounded_cell
from btstudio.yamlio.limits import NAV_CELLS_MAX, TANK_SIZE

NONE = np.zeros((0, 3)), np.zeros(0)


@pytest.mark.parametrize(
    "size",
    [(100.0, 100.0, 100.0), (100.0, 0.1, 100.0), (50.0, 1.0, 10.0), (3.0, 2.0, 2.5)],
)
def test_big_and_flat_tanks_get_coarser_cells_within_the_limit(
    size: tuple[float, float, float],
) -> None:
    grid = NavGrid.build(np.array(size), *NONE)
    assert grid.free.size <= NAV_CELLS_MAX
    assert grid.free.size > NAV_CELLS_MAX * 0.5  # coarsened only as far as needed
    assert grid.cell > 0.025


def test_the_community_tank_keeps_its_2_5_cm_cells() -> None:
    grid = NavGrid.build(np.array([1.2, 0.5, 0.45]), *NONE)
    assert grid.cell == 0.025 and grid.shape == (48, 20, 18)


def test_the_navigator_reports_the_cell_it_used() -> None:
    nav = Navigator()
    nav.update_layout(np.array([TANK_SIZE.high] * 3), *NONE)
    assert nav.grid is not None and nav.cell == nav.grid.cell
    assert nav.cell == bounded_cell(np.array([TANK_SIZE.high] * 3), 0.025) > 2.0
    field = nav.field_to(np.array([50.0, 50.0, 50.0]))
    assert np.isfinite(field.distance).all()
