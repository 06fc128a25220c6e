"""Containment: the wall push, the corner decision in all four corners, escapes, bounds."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from steer_support import FISH, MF, VMAX, context, world

from btstudio.sim import SpeciesPhysics, Tank, World
from btstudio.steering import SteeringProfile, SteeringSystem
from btstudio.steering.behaviours.containment import containment
from btstudio.steering.profile import BehaviourEntry

E = BehaviourEntry.of
ENTRY = E("containment", feeler_length=0.04, look_ahead=0.5, gain=2.0, corner_zone=0.08)
TANK = Tank()
R = FISH.radius


def test_at_a_wall_pushes_along_the_normal_by_penetration() -> None:
    w = world([[1.17, 0.25, 0.2]], [[0.1, 0.0, 0.0]])
    force = containment(context(w), np.arange(1), ENTRY)[0]
    length = 0.04 + 0.5 * 0.1
    pen = 1.17 + length - (1.2 - R)  # feeler tip beyond the inset wall
    assert_allclose(force, [-pen * MF * 2.0 / length, 0.0, 0.0])


def test_away_from_walls_is_zero() -> None:
    w = world([[0.6, 0.25, 0.2]], [[0.1, 0.0, 0.0]])
    assert_allclose(containment(context(w), np.arange(1), ENTRY), 0.0)


def test_bottom_and_surface_push_vertically() -> None:
    w = world([[0.6, 0.03, 0.2], [0.6, 0.47, 0.2]], [[0.0, -0.1, 0.0], [0.0, 0.1, 0.0]])
    force = containment(context(w), np.arange(2), ENTRY)
    length = 0.09
    pen = R - (0.03 - length)
    assert_allclose(force[0], [0.0, pen * MF * 2.0 / length, 0.0])
    assert_allclose(force[1], [0.0, -pen * MF * 2.0 / length, 0.0])


def test_body_sliding_along_the_glass_is_pushed_off() -> None:
    # heading parallel to the front glass (z = depth), body 1 cm from it
    w = world([[0.6, 0.25, 0.45 - R - 0.01]], [[0.1, 0.0, 0.0]])
    force = containment(context(w), np.arange(1), ENTRY)[0]
    # body 0.01 inside the band of feeler_length / 2 = 0.02 before the inset wall: ratio 0.5
    assert_allclose(force, [0.0, 0.0, -0.5 * MF * 2.0])


# corner, position near it, heading into it, provenance, expected turn (+1 = left / CCW)
CORNERS = [
    ("left-back, came along -x", [0.03, 0.25, 0.03], [-1, 0, -1], [-1, 0, 0], +1),
    ("left-back, came along -z", [0.03, 0.25, 0.03], [-1, 0, -1], [0, 0, -1], -1),
    ("right-back, came along +x", [1.17, 0.25, 0.03], [1, 0, -1], [1, 0, 0], -1),
    ("right-back, came along -z", [1.17, 0.25, 0.03], [1, 0, -1], [0, 0, -1], +1),
    ("left-front, came along -x", [0.03, 0.25, 0.42], [-1, 0, 1], [-1, 0, 0], -1),
    ("left-front, came along +z", [0.03, 0.25, 0.42], [-1, 0, 1], [0, 0, 1], +1),
    ("right-front, came along +x", [1.17, 0.25, 0.42], [1, 0, 1], [1, 0, 0], +1),
    ("right-front, came along +z", [1.17, 0.25, 0.42], [1, 0, 1], [0, 0, 1], -1),
]


@pytest.mark.parametrize(
    ("name", "pos", "heading", "prov", "turn"), CORNERS, ids=[c[0] for c in CORNERS]
)
def test_corner_decision_turning_and_braking_force(name, pos, heading, prov, turn) -> None:
    h = np.array(heading, dtype=float)
    h /= np.linalg.norm(h)
    w = world([pos], [h * 0.1])
    w.fish.provenance[0] = np.array(prov, dtype=float) * 1e-3
    force = containment(context(w), np.arange(1), ENTRY)[0]
    assert w.fish.corner_turn[0] == turn
    # deep in the zone: the push out of the corner along the turn's exit (off the wall
    # the fish came along, its provenance), whatever the heading
    q = np.array(pos) - np.array([0.6, 0.25, 0.225])
    depth = np.abs(q) - (np.array([0.6, 0.25, 0.225]) - R - 0.08)
    deep = min(depth[0], depth[2]) / 0.08
    assert deep > 0.5  # the inner half: the push is in full
    out = MF * 2.0
    came_along_x = prov[0] != 0
    push_out = -np.sign(q) * (np.array([0.0, 0.0, out]) if came_along_x else [out, 0.0, 0.0])
    force = force - push_out
    left = np.array([h[2], 0.0, -h[0]]) / np.linalg.norm([h[2], h[0]])
    length = 0.04 + 0.05
    tip = np.array(pos) + h * length
    pen_x = max(R - tip[0], tip[0] - (1.2 - R), 0.0)
    pen_z = max(R - tip[2], tip[2] - (0.45 - R), 0.0)
    # body 2.3 cm from both walls (> feeler_length / 2): only feeler terms act.
    # turning part: perpendicular to the heading, to the decided side, scaled by penetration
    along = np.dot(force, h)
    perpendicular = force - along * h
    assert_allclose(perpendicular, turn * left * MF * 2.0 * max(pen_x, pen_z) / length)
    # braking part: the wall force's component against the heading
    normal = -np.sign(np.array(heading, float)) * np.array([pen_x, 0.0, pen_z]) * MF * 2 / length
    assert_allclose(along, np.dot(normal, h))
    assert along < 0.0


def test_corner_decision_is_kept_without_re_deciding() -> None:
    w = world([[0.03, 0.25, 0.03]], [[-0.07, 0.0, -0.07]])
    w.fish.provenance[0] = [-1e-3, 0.0, 0.0]
    containment(context(w), np.arange(1), ENTRY)
    assert w.fish.corner_turn[0] == 1
    w.fish.provenance[0] = [0.0, 0.0, -1e-3]  # would now decide -1
    containment(context(w), np.arange(1), ENTRY)
    assert w.fish.corner_turn[0] == 1
    w.fish.position[0] = [0.3, 0.25, 0.2]  # out of the corner: decision released
    containment(context(w), np.arange(1), ENTRY)
    assert w.fish.corner_turn[0] == 0


CRUISE = SteeringProfile(
    "cruise",
    (
        E("containment"),
        E("wander", weight=1.0, radius=0.0),  # radius 0: pure forward thrust
    ),
)


def _angular_momentum(w: World) -> float:
    d = w.fish.position[0] - w.tank.centre
    v = w.fish.velocity[0]
    return float(d[2] * v[0] - d[0] * v[2])


WALL_RUNS = [  # start, velocity direction: along a wall toward a corner
    ("back wall to left-back", [0.5, 0.25, 0.05], [-1, 0, 0]),
    ("left wall to left-back", [0.05, 0.25, 0.3], [0, 0, -1]),
    ("back wall to right-back", [0.7, 0.25, 0.05], [1, 0, 0]),
    ("right wall to right-back", [1.15, 0.25, 0.3], [0, 0, -1]),
    ("front glass to left-front", [0.5, 0.25, 0.40], [-1, 0, 0]),
    ("left wall to left-front", [0.05, 0.25, 0.15], [0, 0, 1]),
    ("front glass to right-front", [0.7, 0.25, 0.40], [1, 0, 0]),
    ("right wall to right-front", [1.15, 0.25, 0.15], [0, 0, 1]),
]


@pytest.mark.parametrize(("name", "start", "direction"), WALL_RUNS, ids=[r[0] for r in WALL_RUNS])
def test_driven_into_a_corner_escapes_and_keeps_its_sense(name, start, direction) -> None:
    w = world([start], [np.array(direction, dtype=float) * VMAX])
    w.fish.provenance[0] = np.array(direction, dtype=float) * VMAX * w.dt
    system = SteeringSystem([CRUISE])
    sense = np.sign(_angular_momentum(w))
    zone = 0.08
    streak = longest = 0
    signs = []
    corners_visited = set()
    for _ in range(int(40 / w.dt)):
        system.step(w)
        p = w.fish.position[0]
        near_x = min(p[0] - R, 1.2 - R - p[0]) < zone
        near_z = min(p[2] - R, 0.45 - R - p[2]) < zone
        streak = streak + 1 if near_x and near_z else 0
        longest = max(longest, streak)
        if near_x and near_z:
            corners_visited.add((p[0] > 0.6, p[2] > 0.225))
        signs.append(np.sign(_angular_momentum(w)))
        assert not w.tank.body_outside(w.fish.position, w.fish.radius).any()
    assert longest * w.dt < 3.0, f"stuck in a corner for {longest * w.dt:.1f} s"
    assert len(corners_visited) >= 2  # it got out and went on to another corner
    assert np.mean(np.array(signs) == sense) > 0.95


def test_two_thousand_fish_ten_thousand_steps_never_leave_the_tank() -> None:
    rng = np.random.default_rng(5)
    species = [
        SpeciesPhysics("small", 0.03, 0.006, 0.0005, 0.18, 0.0006),
        SpeciesPhysics("big", 0.1, 0.02, 0.01, 0.12, 0.006),
        SpeciesPhysics("fast", 0.05, 0.01, 0.002, 0.35, 0.004),
    ]
    n = 2000
    kind = rng.integers(0, 3, n)
    radius = np.array([s.radius for s in species])[kind]
    pos = TANK.clamp_inside(rng.random((n, 3)) * TANK.size, radius + 0.08)
    heading = rng.normal(size=(n, 3))
    heading /= np.linalg.norm(heading, axis=1, keepdims=True)
    vel = 0.5 * heading * np.array([s.max_speed for s in species])[kind][:, None]
    w = World.from_arrays(pos, vel, species, kind, tank=TANK, seed=5)
    w.fish.wander[:] = rng.normal(size=(n, 3))
    profile = SteeringProfile("contain", (E("containment"), E("wander", weight=1.0)))
    system = SteeringSystem([profile])
    outside = 0
    for _ in range(10_000):
        system.step(w)
        f = w.fish
        outside += int(
            np.count_nonzero(
                (f.position - f.radius[:, None] < 0.0)
                | (f.position + f.radius[:, None] > TANK.size)
            )
        )
    assert outside == 0
    assert np.isfinite(w.fish.position).all()


def test_deep_in_a_corner_with_a_free_feeler_the_push_runs_along_the_bisector() -> None:
    # slow, heading out of the left-back corner: the feeler touches nothing, no turn is
    # decided; the push out of the corner (in full in the zone's inner half) points along
    # its bisector
    pos = [R + 0.01, 0.25, R + 0.015]
    w = world([pos], [[0.007, 0.0, 0.007]])
    force = containment(context(w), np.arange(1), ENTRY)[0]
    assert w.fish.corner_turn[0] == 0
    plain = world([pos], [[0.007, 0.0, 0.007]])
    no_escape = E("containment", **{**ENTRY.params, "corner_escape": False})
    walls = containment(context(plain), np.arange(1), no_escape)
    deep = (0.08 - 0.015) / 0.08  # the smaller depth into the zone, of 0.08
    assert deep > 0.5
    out = MF * 2.0 * np.sqrt(0.5)
    assert_allclose(force - walls[0], [out, 0.0, out])


def test_in_the_outer_half_of_the_corner_zone_the_push_grows_from_its_edge() -> None:
    # 6 cm from one inset wall and 5 cm from the other, heading out, feeler free: the push
    # is 2 depth / corner_zone of the full one, the smaller depth (2 cm of 8) counting
    for pos, deep in (([R + 0.06, 0.25, R + 0.05], 0.25), ([R + 0.079, 0.25, R + 0.03], 0.0125)):
        w = world([pos], [[0.007, 0.0, 0.007]])
        force = containment(context(w), np.arange(1), ENTRY)[0]
        assert w.fish.corner_turn[0] == 0
        plain = world([pos], [[0.007, 0.0, 0.007]])
        no_escape = E("containment", **{**ENTRY.params, "corner_escape": False})
        walls = containment(context(plain), np.arange(1), no_escape)
        out = MF * 2.0 * (2.0 * deep) * np.sqrt(0.5)
        assert_allclose(force - walls[0], [out, 0.0, out], atol=1e-12)
    outside = world([[R + 0.081, 0.25, R + 0.03]], [[0.007, 0.0, 0.007]])
    assert_allclose(containment(context(outside), np.arange(1), ENTRY)[0], [0.0, 0.0, 0.0])
