"""A fish does not pause in a corner: Pause succeeds at once within a body length of two
side walls (the pause profile has nothing that steers it out, so it used to hang there
for the whole pause - the long corner stays of the soak runs, issue 15)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scenarios import REGISTRY, build_session, of_species, place

from btstudio.bt.status import RUNNING, SUCCESS
from btstudio.doc.tree_file import load_tree

PAUSE = """btstudio: tree/1
name: pause_only
root: {id: pause, type: Pause, params: {profile: pause, min_duration: 4.0, max_duration: 4.0}}
"""


def test_pause_succeeds_at_once_in_a_corner_and_runs_its_time_in_open_water(
    tmp_path: Path,
) -> None:
    path = tmp_path / "pause_only.yaml"
    path.write_text(PAUSE)
    tree = load_tree(path, REGISTRY)
    s = build_session(
        [("dwarf_gourami", 2)],
        trees={tree.name: tree},
        tree_for={"dwarf_gourami": tree.name},
        decorations=(),
        rest_places=(),
    )
    fish = of_species(s, "dwarf_gourami")
    tank = s.world.tank
    corner = [0.04, 0.4 * tank.height, tank.depth - 0.04]  # front-left, body length 0.05
    place(s, fish, [corner, [0.6, 0.2, 0.2]], velocity=np.zeros((2, 3)))
    f = s.world.fish
    assert s.world.tank.in_corner(
        f.position[fish], f.radius[fish], f.body_length[fish]
    ).tolist() == [
        True,
        False,
    ]
    slot, _ = s.slot_of_fish(int(fish[0]))
    pause = slot.tree.by_id["pause"].index
    done = []
    for _ in range(3):
        s.step()
        done.append(slot.runner.last_summary.node_status[pause, :].copy())
    # the cornered fish's pause succeeds every tick (it starts again and is done again),
    # the other one's keeps running its 4 s
    statuses = np.array(done)
    assert (statuses[:, 0] == SUCCESS).all() and (statuses[:, 1] == RUNNING).all()
