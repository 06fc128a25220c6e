"""A fish swimming back into its depth band from a corner leaves the corner (it used to
seek the corner itself — its heading clamped to the glass — and sink down it)."""

from __future__ import annotations

import numpy as np
from scenarios import build_session, of_species, place


def test_back_to_band_from_a_corner_leaves_the_corner_zone() -> None:
    s = build_session([("ram_cichlid", 1)], seed=4, decorations=(), rest_places=())
    ram = of_species(s, "ram_cichlid")
    s.fish_world.needs.hunger[:] = 0.1
    s.fish_world.needs.fatigue[:] = 0.1
    tank = s.world.tank
    # high above the ram's band, in the back-left corner, heading into it
    place(s, ram, [[0.035, 0.9 * tank.height, 0.035]], velocity=[[-0.02, 0.0, -0.02]])
    f = s.world.fish
    zone = 0.5 * f.body_length[ram[0]] + f.radius[ram[0]]
    in_corner = []
    actions = set()
    for _ in range(int(6.0 / s.world.dt)):
        s.step()
        actions.add(s.action_of(int(ram[0])))
        p = f.position[ram[0]]
        near_x = min(p[0], tank.width - p[0]) < zone
        near_z = min(p[2], tank.depth - p[2]) < zone
        in_corner.append(near_x and near_z)
    assert "back_to_band" in actions
    assert np.sum(in_corner) * s.world.dt < 3.0
