"""Getting to rest places: the flow field has no dead ends, follows the layout, and fish
reach a rest place hidden in a rock cave in at least 95 % of trials."""

from __future__ import annotations

import numpy as np
from scenarios import build_session, place

from btstudio.fish.navigation import NavGrid, Navigator
from btstudio.sim.decoration import Decoration, RestPlace, Sphere

SIZE = np.array([1.2, 0.5, 0.45])


def _cave() -> Decoration:
    """Rocks on three sides of a pocket at the back wall, open only at the top."""
    spheres = []
    for x in np.arange(0.42, 0.79, 0.06):  # front wall of the cave
        for y in (0.04, 0.1, 0.16):
            spheres.append(Sphere((float(x), y, 0.17), 0.045))
    for x in (0.42, 0.78):  # side walls
        for z in (0.03, 0.09, 0.14):
            for y in (0.04, 0.1, 0.16):
                spheres.append(Sphere((x, y, z), 0.045))
    return Decoration("cave", "rock", tuple(spheres))


CAVE = _cave()
HIDDEN = RestPlace("hidden", "plants", (0.6, 0.07, 0.07), 0.06)


def _walk(field, start: np.ndarray, steps: int = 400, step: float = 0.01) -> np.ndarray:
    """Move 1 cm per step toward the next waypoint, as a seeking fish does."""
    p = start.copy()
    for _ in range(steps):
        offset = field.waypoint(p) - p
        dist = np.linalg.norm(offset, axis=1, keepdims=True)
        p = p + offset / np.maximum(dist, 1e-12) * np.minimum(dist, step)
    return p


def test_following_the_field_from_anywhere_free_reaches_the_goal() -> None:
    centres = np.array([s.centre for s in CAVE.spheres])
    radii = np.array([s.radius for s in CAVE.spheres])
    grid = NavGrid.build(SIZE, centres, radii, clearance=0.015, cell=0.025)
    field = grid.flow_field(np.array(HIDDEN.position))
    reachable = grid.free & np.isfinite(field.distance)
    assert reachable.sum() > 0.95 * grid.free.sum()  # only sealed-off pockets are unreachable
    free = np.argwhere(reachable)
    rng = np.random.default_rng(0)
    starts = grid.centre_of(free[rng.choice(len(free), 200, replace=False)])
    end = _walk(field, starts)
    assert np.all(np.linalg.norm(end - np.array(HIDDEN.position), axis=1) < 0.06)
    # the straight line from the front passes through rock; the field goes over the cave
    front = np.array([[0.6, 0.07, 0.4]])
    assert field.lookup(front)[1][0] > 0.33 + 0.1
    direction, _ = field.lookup(np.array([[0.6, 0.07, 0.25]]))
    assert direction[0, 1] > 0.5  # up and over, not into the rock


def test_the_navigator_rebuilds_when_the_layout_changes() -> None:
    nav = Navigator(clearance=0.015)
    c, r = np.array([[0.6, 0.1, 0.2]]), np.array([0.1])
    assert nav.update_layout(SIZE, c, r)
    first = nav.field_to(np.array([0.6, 0.05, 0.05]))
    assert not nav.update_layout(SIZE, c, r)
    assert nav.field_to(np.array([0.6, 0.05, 0.05])) is first
    assert nav.update_layout(SIZE, c + 0.05, r)
    assert nav.rebuilds == 2
    assert nav.field_to(np.array([0.6, 0.05, 0.05])) is not first


def test_fish_reach_a_rest_place_behind_decoration_in_95_percent_of_trials() -> None:
    reached, trials = 0, 0
    for seed in (1, 2):
        s = build_session(
            [("neon_tetra", 10)], hour=1.0, seed=seed, decorations=(CAVE,), rest_places=(HIDDEN,)
        )
        rng = np.random.default_rng(seed)
        starts = np.column_stack(
            [rng.uniform(0.1, 1.1, 10), rng.uniform(0.1, 0.4, 10), rng.uniform(0.3, 0.42, 10)]
        )
        place(s, range(10), starts, velocity=[0.0, 0.0, 0.02])
        arrived = np.zeros(10, dtype=bool)
        for _ in range(600):  # 30 s
            s.step()
            arrived |= np.array([a == "rest_levelled" for a in s.actions()])
        inside = np.linalg.norm(s.world.fish.position - np.array(HIDDEN.position), axis=1) < 0.1
        reached += int((arrived & inside).sum())
        trials += 10
    assert reached / trials >= 0.95


def test_moving_decoration_rebuilds_the_fields_the_fish_follow() -> None:
    s = build_session([("neon_tetra", 1)], hour=1.0, decorations=(CAVE,), rest_places=(HIDDEN,))
    place(s, [0], [[0.6, 0.1, 0.4]])
    s.step()
    s.step()
    nav = s.fish_world.navigator
    assert nav.rebuilds == 1
    obstacles = s.world.obstacles
    obstacles.centres[:, 0] += 0.02  # the cave is nudged to the right
    s.step()
    assert nav.rebuilds == 2
