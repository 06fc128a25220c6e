"""The fish leaves that run one compiled call per visit (fish/leaf_kernels.py) answer
as their numpy formulation did (the oracles below, the leaves' code before the kernels):
the same statuses and the same bits in every array they write, every tick, for every
fish that runs them, over community-aquarium runs by day and night, with taps, food and
fights. Their statuses are fresh intp arrays of the agents' length (the leaves are
``TRUSTED_OUTPUT``: nothing normalises them any more)."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scenarios import REGISTRY, build_session

from btstudio.bt.leaves import Leaf
from btstudio.bt.status import FAILED, RUNNING, SUCCESS
from btstudio.doc.tree_file import load_tree
from btstudio.engine.session import Session
from btstudio.fish.fish_world import FishWorld
from btstudio.fish.kernels import rest_hold
from btstudio.fish.leaves import conditions, courtship, fighting, moving, resting
from btstudio.fish.leaves.base import CORNER_SPEED, timed_out
from btstudio.fish.territory import intruders

Oracle = Callable[[Any, Any, np.ndarray], Any]


def _world(ctx: Any, agents: np.ndarray) -> tuple[FishWorld, np.ndarray]:
    return ctx.world.base, ctx.world.fish[agents]


def cornered(base: FishWorld, fish: np.ndarray) -> np.ndarray:
    f = base.sim.fish
    return base.sim.tank.in_corner(f.position[fish], f.radius[fish], f.body_length[fish])


def out_of_corners(base: FishWorld, fish: np.ndarray, speed: float) -> np.ndarray:
    return np.where(cornered(base, fish), max(speed, CORNER_SPEED), speed)


def mates_within(base: FishWorld, fish: np.ndarray, radius: np.ndarray, k: int) -> np.ndarray:
    dist, _ = base.perception.nearest_mates(fish, k)
    return np.sum(dist < np.asarray(radius)[:, None], axis=1)


def timed_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    mem = leaf.memory(ctx)
    done = timed_out(ctx, mem["started"][agents], mem["duration"][agents])
    return np.where(done, SUCCESS, RUNNING)


def pause_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    return np.where(cornered(base, f), SUCCESS, timed_oracle(leaf, ctx, agents))


def wait_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    base.sim.intents.speed_factor[f] = out_of_corners(base, f, leaf.params["speed"])
    t = base.traits
    need = t["schooling.min_neighbours"][f]
    near = mates_within(base, f, t["schooling.lost_radius"][f], int(need.max()))
    late = timed_out(
        ctx, leaf.memory(ctx)["started"][agents], np.full(len(agents), leaf.params["timeout"])
    )
    return np.where(near >= need, SUCCESS, np.where(late, FAILED, RUNNING))


def depth_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    fish = base.sim.fish
    h = base.sim.tank.height
    low, high = base.traits["band.low"][f] * h, base.traits["band.high"][f] * h
    target = fish.position[f] + fish.forward[f] * 0.1
    target[:, 1] = 0.5 * (low + high)
    margin = np.full((len(f), 3), 0.03)
    margin[:, 0] = margin[:, 2] = np.maximum(0.03, fish.body_length[f])
    base.sim.intents.seek_target[f] = np.clip(target, margin, base.sim.tank.size - margin)
    y = fish.position[f, 1]
    return np.where((y >= low) & (y <= high), SUCCESS, RUNNING)


def rest_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    fish, traits = base.sim.fish, base.traits
    aligned = traits.flag("schooling.schools")[f] & traits.flag("schooling.rest_aligned")[f]
    rested = base.needs.fatigue[f] <= traits["needs.rested_threshold"][f]
    target, status = rest_hold(
        f,
        aligned,
        fish.position,
        fish.forward,
        fish.species,
        base.rest_place,
        base.needs.resting,
        base.rest_point[f],
        base.rest_place_radii,
        fish.body_length,
        rested & base.active(f),
    )
    base.sim.intents.seek_target[f] = target
    base.sim.intents.speed_factor[f] = out_of_corners(base, f, leaf.params["speed"])
    return status


def avoid_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    rival = base.rival[f]
    has = rival >= 0
    pos = base.sim.fish.position
    d = np.linalg.norm(pos[f] - pos[np.where(has, rival, f)], axis=1)
    dist = np.where(has, d, np.inf)
    base.sim.intents.evade_index[f] = np.where(has, base.rival[f], -1)
    safe = dist > leaf.params["distance"] * base.traits["rivalry.rival_radius"][f]
    late = timed_out(
        ctx, leaf.memory(ctx)["started"][agents], np.full(len(agents), leaf.params["duration"])
    )
    return np.where(~has, FAILED, np.where(safe | late, SUCCESS, RUNNING))


def panicking_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    t = base.traits
    felt = base.threats.level[f] * (1.0 + t["panic.stress_sensitivity"][f] * base.needs.stress[f])
    return felt * leaf.params["sensitivity"] > t["panic.threshold"][f]


def food_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    if not base.sim.food.alive.any():
        base.food_target[f] = -1
        return np.zeros(len(f), dtype=bool)
    ident, _ = conditions.choose_food(
        base, f, base.interest_radius(f) * leaf.params["radius_scale"]
    )
    base.food_target[f] = ident
    return ident >= 0


def hungry_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    return base.needs.hunger[f] > leaf.params["threshold"]


def tired_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    limit = leaf.params["threshold"]
    if limit is None:
        limit = base.traits["needs.tired_threshold"][f]
    return base.needs.fatigue[f] > limit


def rest_time_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    return ~base.active(f)


def rival_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    radius = base.traits["rivalry.territory_radius"][f] * leaf.params["radius_scale"]
    _, who = intruders(base.perception, f, base.home, base.partner, radius)
    base.rival[f] = who
    return who >= 0


def stronger_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    rival = base.rival[f]
    has = rival >= 0
    eff = base.strength * (1.0 - 0.5 * base.needs.fatigue)
    return has & (eff[f] > eff[np.where(has, rival, 0)] * (1.0 + leaf.params["margin"]))


def fit_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    needs = base.needs
    return (needs.fatigue[f] <= base.traits["rivalry.max_fatigue"][f]) & (
        needs.stress[f] <= leaf.params["max_stress"]
    )


def lost_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    t = base.traits
    need = t["schooling.min_neighbours"][f]
    k = int(need.max()) if need.size else 1
    radius = t["schooling.lost_radius"][f] * leaf.params["radius_scale"]
    return t.flag("schooling.schools")[f] & (mates_within(base, f, radius, k) < need)


def schooling_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    return base.traits.flag("schooling.schools")[f]


def band_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    y = base.sim.fish.position[f, 1] / base.sim.tank.height
    m = leaf.params["margin"] / 100.0
    return (y < base.traits["band.low"][f] - m) | (y > base.traits["band.high"][f] + m)


def away_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    d = base.sim.fish.position[f] - base.home[f]
    d = np.hypot(d[:, 0], d[:, 2])
    d = np.where(np.isnan(d), np.inf, d)
    return np.isfinite(d) & (
        d > leaf.params["radius_scale"] * base.traits["rivalry.territory_radius"][f]
    )


def courtship_oracle(leaf: Any, ctx: Any, agents: np.ndarray) -> Any:
    base, f = _world(ctx, agents)
    start, end, h = leaf.params["from_hour"], leaf.params["to_hour"], base.hour
    dawn = start <= h < end if start <= end else (h >= start or h < end)
    if not dawn:
        return np.zeros(len(f), dtype=bool)
    partner = base.partner[f]
    has = partner >= 0
    pos = base.sim.fish.position
    d = np.linalg.norm(pos[f] - pos[np.where(has, partner, f)], axis=1)
    return has & (np.where(has, d, np.inf) <= leaf.params["partner_radius"])


ORACLES: dict[type[Leaf], Oracle] = {
    moving.Wander: timed_oracle,
    moving.School: timed_oracle,
    moving.Pause: pause_oracle,
    moving.WaitForSchool: wait_oracle,
    moving.KeepDepthBand: depth_oracle,
    resting.Rest: rest_oracle,
    fighting.AvoidRival: avoid_oracle,
    conditions.is_panicking: panicking_oracle,
    conditions.is_food_interesting: food_oracle,
    conditions.is_hungry: hungry_oracle,
    conditions.is_tired: tired_oracle,
    conditions.is_rest_time: rest_time_oracle,
    conditions.is_rival_too_close: rival_oracle,
    conditions.is_stronger: stronger_oracle,
    conditions.is_fit_to_fight: fit_oracle,
    conditions.has_lost_school: lost_oracle,
    conditions.is_schooling: schooling_oracle,
    conditions.is_outside_band: band_oracle,
    fighting.is_away_from_home: away_oracle,
    courtship.is_courtship_time: courtship_oracle,
}


def _written(ctx: Any) -> list[np.ndarray]:
    """Every world array the leaves above may write."""
    base = ctx.world.base
    intents = base.sim.intents
    return [
        intents.seek_target,
        intents.speed_factor,
        intents.evade_index,
        base.rival,
        base.food_target,
    ]


def _check_against_oracles(
    monkeypatch: pytest.MonkeyPatch, run: Callable[[], None], must_see: set[str]
) -> dict[str, int]:
    checked: dict[str, int] = {}

    def checking(cls: type[Leaf], oracle: Oracle) -> None:
        real = cls.update

        def update(self: Any, ctx: Any, agents: np.ndarray) -> Any:
            before = [a.copy() for a in _written(ctx)]
            expected = oracle(self, ctx, agents)
            if expected.dtype == bool:
                expected = np.where(expected, SUCCESS, FAILED)
            after = [a.copy() for a in _written(ctx)]
            for array, saved in zip(_written(ctx), before, strict=True):
                array[...] = saved
            got = real(self, ctx, agents)
            assert type(got) is np.ndarray and got.dtype == np.intp, cls.__name__
            assert got.shape == (len(agents),) and got.flags.owndata, cls.__name__
            assert np.array_equal(got, expected), cls.__name__
            for want, have in zip(after, _written(ctx), strict=True):
                assert want.tobytes() == have.tobytes(), cls.__name__
            name = cls.SPEC.type_name if cls.SPEC else cls.__name__
            checked[name] = checked.get(name, 0) + len(agents)
            return got

        monkeypatch.setattr(cls, "update", update)

    for cls, oracle in ORACLES.items():
        assert cls.TRUSTED_OUTPUT, cls
        checking(cls, oracle)
    run()
    missing = must_see - set(checked)
    assert not missing, (missing, checked)
    return checked


def test_leaf_kernels_equal_numpy_by_day_with_taps_food_and_fights(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    session = Session.from_files(seed=5, fish_count=60, animate=False)
    tank = session.world.tank

    def run() -> None:
        for step in range(1500):
            if step in (200, 900):
                session.tap_glass([0.1, 0.5 * tank.height, tank.depth], 1.0)
            if step in (300, 1100):
                session.drop_food([0.5 * tank.width, tank.height, 0.5 * tank.depth], 8)
            session.step()

    _check_against_oracles(
        monkeypatch,
        run,
        {
            "Wander",
            "School",
            "Pause",
            "Rest",
            "AvoidRival",
            "IsPanicking",
            "IsFoodInterestingEnough",
            "IsTired",
            "IsRestTime",
            "IsRivalTooClose",
            "IsStrongerThanRival",
            "IsFitToFight",
            "HasLostSchool",
            "IsSchooling",
            "IsOutsideDepthBand",
            "KeepDepthBand",
            "WaitForSchool",
            "IsAwayFromHome",
        },
    )


def test_leaf_kernels_equal_numpy_at_night_and_in_a_crowd(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """At night most fish rest; at dawn the rams court; 150 fish make the tetras a large
    species (their nearest mates come from a kd-tree, the few-asked path included)."""
    night = Session.from_files(seed=3, fish_count=40, animate=False)
    night.set_time_of_day(23.0)
    dawn = Session.from_files(seed=4, fish_count=30, animate=False)
    dawn.set_time_of_day(7.2)
    crowd = Session.from_files(seed=2, fish_count=150, animate=False)

    def run() -> None:
        for _ in range(600):
            night.step()
        for _ in range(300):
            dawn.step()
        for _ in range(300):
            crowd.step()

    checked = _check_against_oracles(
        monkeypatch, run, {"Rest", "IsRestTime", "HasLostSchool", "IsCourtshipTime"}
    )
    assert checked["Rest"] > 100


GUARDS = """btstudio: tree/1
name: guards
root:
  id: root
  type: PrioritySelector
  children:
    - {id: hungry, type: IsHungry, params: {threshold: 0.3}}
    - {id: tired, type: IsTired, params: {threshold: 0.2}}
    - {id: band, type: IsOutsideDepthBand, params: {margin: 5.0}}
    - {id: schooling, type: IsSchooling}
"""


def test_leaf_kernels_equal_numpy_with_explicit_thresholds(
    monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    """IsHungry, IsTired with its own threshold and a depth-band margin (no shipped tree
    sets them) on fish whose needs spread over both sides of the thresholds."""
    path = tmp_path / "guards.yaml"
    path.write_text(GUARDS)
    tree = load_tree(path, REGISTRY)
    population = [("neon_tetra", 6), ("kuhli_loach", 3), ("dwarf_gourami", 3)]
    session = build_session(
        population, trees={tree.name: tree}, tree_for={s: tree.name for s, _ in population}
    )
    needs = session.fish_world.needs
    needs.hunger[:] = np.linspace(0.0, 0.6, needs.hunger.size)
    needs.fatigue[:] = np.linspace(0.0, 0.4, needs.fatigue.size)

    def run() -> None:
        for _ in range(40):
            session.step()

    checked = _check_against_oracles(
        monkeypatch, run, {"IsHungry", "IsTired", "IsOutsideDepthBand", "IsSchooling"}
    )
    assert checked["IsHungry"] >= 40 * 12
