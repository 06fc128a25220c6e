"""Issue 15: the integrator's last line - no step ever leaves a fish inside decoration or
outside the tank, whatever force or speed steering produced (a strong tap included)."""

from __future__ import annotations

import numpy as np

from btstudio.sim import BUILTIN_SPECIES, Decoration, Sphere, Tank, World

TETRA = BUILTIN_SPECIES["neon_tetra"]
ROCK = Decoration("rock", "rock", (Sphere((0.6, 0.1, 0.2), 0.05), Sphere((0.66, 0.1, 0.2), 0.04)))


def _inside(w: World) -> tuple[int, int]:
    f = w.fish
    d = np.linalg.norm(w.obstacles.centres[None] - f.position[:, None], axis=2)
    into_rock = int((d < w.obstacles.radii[None] + f.radius[:, None]).any(axis=1).sum())
    return into_rock, int(w.tank.body_outside(f.position, f.radius).sum())


def test_fish_racing_at_rock_and_glass_stay_outside_them() -> None:
    # each fish 1 cm from a surface, swimming at it at 3 m/s (20x a tetra's top speed):
    # one step of 1/30 s would carry it 10 cm - through the rock or the glass
    start = [
        [0.53, 0.1, 0.2],
        [0.6, 0.1, 0.12],
        [0.72, 0.1, 0.2],
        [0.02, 0.25, 0.2],
        [0.6, 0.25, 0.43],
        [0.6, 0.02, 0.3],
        [0.6, 0.48, 0.3],
        [0.6, 0.1, 0.29],
    ]
    aim = [[3, 0, 0], [0, 0, 3], [-3, 0, 0], [-3, 0, 0],
           [0, 0, 3], [0, -3, 0], [0, 3, 0], [0, 0, -3]]  # fmt: skip
    w = World.from_arrays(start, aim, TETRA, tank=Tank(), decorations=[ROCK])
    assert _inside(w) == (0, 0)
    for _ in range(10):
        w.integrate(np.zeros((8, 3)))
        assert _inside(w) == (0, 0)
        # the velocity into the surface is gone: the fish slides along, it does not bounce
        assert (np.linalg.norm(w.fish.velocity, axis=1) <= 3.0 + 1e-12).all()
    assert w.projections >= 8
    assert np.isfinite(w.fish.position).all()


def test_a_fish_at_a_sphere_centre_and_at_an_edge_of_the_tank() -> None:
    w = World.from_arrays(
        [[0.6, 0.1, 0.2], [-0.5, 0.9, 2.0]], [[0, 0, 0], [0, 0, 0]], TETRA, decorations=[ROCK]
    )
    w.integrate(np.zeros((2, 3)))
    assert _inside(w) == (0, 0)
    assert w.projections == 2
    w.integrate(np.zeros((2, 3)))
    assert w.projections == 2  # nothing to do any more: the counter stays


def test_the_numpy_integration_has_the_same_last_line() -> None:
    w = World.from_arrays([[0.53, 0.1, 0.2]], [[3.0, 0.0, 0.0]], TETRA, decorations=[ROCK])
    w.integrate_numpy(np.zeros((1, 3)))
    assert _inside(w) == (0, 0) and w.projections == 1
