"""Food kinds and bounded food: flakes float then sink, pellets reach the bottom and lie
there, the live-food limit refuses a drop, dead items are compacted away (idents stay),
and drops do not re-stack the arrays."""

from __future__ import annotations

import numpy as np
import pytest

from btstudio.sim import BUILTIN_SPECIES, Obstacles, World
from btstudio.sim.food import (
    FLAKES,
    KINDS,
    PELLETS,
    FoodLimitError,
    FoodPellets,
)
from btstudio.sim.tank import Tank
from btstudio.yamlio.limits import FOOD_ALIVE_MAX

TETRA = BUILTIN_SPECIES["neon_tetra"]


def _world(seed: int = 3) -> World:
    return World.from_arrays(np.zeros((0, 3)), None, TETRA, seed=seed)


def test_flakes_float_at_the_surface_then_sink_slowly_to_the_bottom() -> None:
    w = _world()
    height = w.tank.size[1]
    w.drop_food([0.6, 0.3, 0.2], count=6, kind="flakes")  # scattered on the surface above
    food = w.food
    assert (food.kind == FLAKES).all()
    assert np.allclose(food.position[:, 1], height - KINDS[FLAKES].radius)
    low, high = KINDS[FLAKES].float_s
    assert ((food.sink_at >= low) & (food.sink_at <= high)).all()
    start_xz = food.position[:, [0, 2]].copy()
    steps = int(round(low / w.dt)) - 1
    for _ in range(steps):  # all afloat until the first one soaks up
        w.advance()
    assert np.allclose(food.position[:, 1], height - KINDS[FLAKES].radius)
    drift = np.linalg.norm(food.position[:, [0, 2]] - start_xz, axis=1)
    assert (drift > 1e-4).all() and (drift < 0.1).all()  # they drift, slowly
    for _ in range(int(round((high + 2.0 - low) / w.dt))):
        w.advance()
    assert (food.position[:, 1] < height - 0.01).all()  # every flake is sinking now
    sinking = -food.velocity[:, 1]
    assert (sinking > 0.5 * KINDS[FLAKES].sink_speed).all()
    assert (sinking < 1.05 * KINDS[FLAKES].sink_speed).all()  # slower than a pellet
    for _ in range(int(round(80.0 / w.dt))):
        w.advance()
    assert food.settled.all() and food.alive.all()
    assert np.allclose(food.position[:, 1], KINDS[FLAKES].radius)


def test_pellets_sink_from_the_drop_point_and_lie_on_the_bottom() -> None:
    w = _world()
    w.drop_food([0.6, 0.45, 0.2], count=4)  # pellets by default
    food = w.food
    assert (food.kind == PELLETS).all()
    assert np.allclose(food.position[:, 1], 0.45, atol=0.05)
    for _ in range(int(round(30.0 / w.dt))):  # 0.45 m at 3 cm/s: 15 s
        w.advance()
    assert food.settled.all()
    assert np.allclose(food.position[:, 1], KINDS[PELLETS].radius)
    lying = food.position.copy()
    for _ in range(int(round(60.0 / w.dt))):
        w.advance()
    assert np.array_equal(food.position, lying) and food.alive.all()  # they stay put


def test_uneaten_food_rots_after_its_lifetime() -> None:
    w = _world()
    w.food.lifetime_s = 3.0
    w.drop_food([0.6, 0.45, 0.2], count=2)
    for _ in range(int(round(2.9 / w.dt))):
        w.advance()
    assert w.food.alive_count == 2
    for _ in range(int(round(0.2 / w.dt))):
        w.advance()
    assert w.food.alive_count == 0


def test_a_drop_past_the_live_limit_is_refused_with_the_reason() -> None:
    w = _world()
    w.drop_food([0.6, 0.45, 0.2], count=FOOD_ALIVE_MAX - 3)
    assert w.food.refusal(3) is None
    expected = (
        f"food refused: at most {FOOD_ALIVE_MAX} items may be in the water at once "
        f"({FOOD_ALIVE_MAX - 3} now, 4 more asked)"
    )
    assert w.food.refusal(4) == expected
    with pytest.raises(FoodLimitError) as err:
        w.drop_food([0.6, 0.45, 0.2], count=4, kind="flakes")
    assert str(err.value) == expected
    assert w.food.alive_count == FOOD_ALIVE_MAX - 3  # nothing of the refused drop
    w.food.eat(0)
    w.drop_food([0.6, 0.45, 0.2], count=4)  # room again after one was eaten
    assert w.food.alive_count == FOOD_ALIVE_MAX


def test_dead_items_are_compacted_and_idents_stay_valid() -> None:
    tank = Tank()
    food = FoodPellets()
    rng = np.random.default_rng(0)
    ids = food.drop([0.6, 0.45, 0.2], 300, rng, tank)
    for i in range(0, 300, 3):  # two thirds eaten
        food.eat(int(food.index_of(ids[i : i + 1])[0]))
    for i in range(1, 300, 3):
        food.eat(int(food.index_of(ids[i : i + 1])[0]))
    kept = ids[2::3]
    before = food.position[food.index_of(kept)].copy()
    assert len(food) == 300
    food.step(0.05, tank, _no_obstacles(), rng)
    assert len(food) == 100 and food.alive.all()  # compacted: only the living rows
    rows = food.index_of(kept)
    assert rows.tolist() == list(range(100))
    assert np.allclose(food.position[rows][:, [0, 2]], before[:, [0, 2]], atol=1e-3)
    assert (food.index_of(ids[0::3]) == -1).all()  # eaten idents find nothing
    assert (food.index_of(np.array([-1, 10**9])) == -1).all()
    assert (food.holder == -1).all()


def test_drops_grow_the_arrays_geometrically_not_on_every_drop() -> None:
    tank = Tank()
    food = FoodPellets()
    rng = np.random.default_rng(1)
    buffers = set()
    for _ in range(FOOD_ALIVE_MAX):
        food.drop([0.6, 0.45, 0.2], 1, rng, tank)
        buffers.add(id(food.columns["position"]))
    assert food.alive_count == FOOD_ALIVE_MAX
    assert len(buffers) <= 8  # 16, 34, 70, ... : a handful of reallocations for 1,000
    assert food.ident.tolist() == list(range(FOOD_ALIVE_MAX))


def test_an_unknown_food_kind_is_refused() -> None:
    w = _world()
    with pytest.raises(ValueError, match="food kind must be one of flakes, pellets, got 'worms'"):
        w.drop_food([0.6, 0.45, 0.2], count=1, kind="worms")


def _no_obstacles() -> Obstacles:
    return Obstacles.from_decorations(())
