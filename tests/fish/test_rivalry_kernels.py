"""The rivalry leaves, GoHome and the territory question run in kernels
(fish/rivalry_kernels.py): over fights in the community aquarium they write the same
bits as their numpy formulation (the oracles below), every tick, for every fish that
runs them."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

from btstudio.bt.status import FAILED, RUNNING, SUCCESS
from btstudio.engine.session import Session
from btstudio.fish.fish_world import FishWorld
from btstudio.fish.leaves import conditions
from btstudio.fish.leaves.base import timed_out
from btstudio.fish.leaves.fighting import Chase, Display, FeintAttack, GoHome
from btstudio.fish.perception import Perception
from btstudio.fish.rivalry_kernels import circle_targets
from btstudio.fish.territory import intruders


def intruders_oracle(
    perception: Perception, fish: np.ndarray, home: np.ndarray, partner: np.ndarray, radius: Any
) -> tuple[np.ndarray, np.ndarray]:
    """The all-pairs numpy formulation (k = 3 nearest to each home, self/partner out)."""
    species = perception.species_index
    dist = np.full(fish.size, np.inf)
    who = np.full(fish.size, -1, dtype=np.int64)
    homed = ~np.isnan(home[fish, 0])
    for s in np.unique(species[fish[homed]]):
        rows = np.flatnonzero(homed & (species[fish] == s))
        members = np.flatnonzero(species == s)
        points = home[fish[rows]]
        diff = points[:, None, :] - perception._positions[members][None, :, :]
        d = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
        kk = min(3, members.size)
        j = np.argsort(d, axis=1, kind="stable")[:, :kk]
        d = np.take_along_axis(d, j, axis=1)
        j = members[j]
        mine = (j == fish[rows, None]) | (j == partner[fish[rows], None])
        d = np.where(mine, np.inf, d)
        first = np.argmin(d, axis=1)
        best = d[np.arange(rows.size), first]
        inside = best < radius[rows]
        dist[rows] = np.where(inside, best, np.inf)
        who[rows] = np.where(inside, j[np.arange(rows.size), first], -1)
    return dist, who


def rival_distance(base: FishWorld, fish: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    rival = base.rival[fish]
    has = rival >= 0
    pos = base.sim.fish.position
    d = np.linalg.norm(pos[fish] - pos[np.where(has, rival, fish)], axis=1)
    return np.where(has, d, np.inf), has


def rival_left(base: FishWorld, fish: np.ndarray, radii: float) -> np.ndarray:
    rival = base.rival[fish]
    pos = base.sim.fish.position[np.where(rival >= 0, rival, fish)]
    d = np.linalg.norm(pos - base.home[fish], axis=1)
    return (rival >= 0) & (d >= radii * base.traits["rivalry.territory_radius"][fish])


def circle_oracle(base: FishWorld, fish: np.ndarray, other: np.ndarray, radius: float) -> Any:
    pos = base.sim.fish.position
    r = pos[fish] - pos[other]
    r[:, 1] = 0.0
    dist = np.linalg.norm(r, axis=1)
    r = np.where(dist[:, None] > 1e-9, r / np.maximum(dist, 1e-9)[:, None], [1.0, 0.0, 0.0])
    tangent = np.stack([r[:, 2], np.zeros(len(fish)), -r[:, 0]], axis=1)
    sense = np.where(np.einsum("ij,ij->i", tangent, base.sim.fish.forward[fish]) < 0, -1.0, 1.0)
    inward = np.clip(2.0 * (dist - radius) / max(radius, 1e-9), -1.0, 1.0)
    heading = sense[:, None] * tangent - inward[:, None] * r
    heading /= np.linalg.norm(heading, axis=1)[:, None]
    target = pos[fish] + 0.1 * heading
    target[:, 1] = pos[other, 1]
    margin = np.maximum(0.03, base.sim.fish.body_length[fish])[:, None]
    return np.clip(target, margin, base.sim.tank.size - margin)


def display_oracle(leaf: Display, ctx: Any, agents: np.ndarray) -> Any:
    base, f = ctx.world.base, ctx.world.fish[agents]
    has = base.rival[f] >= 0
    base.display_target[f] = np.where(has, 1.0, 0.0)
    dist, _ = rival_distance(base, f)
    near = has & (dist < 0.75 * leaf.params["distance"])
    intents = base.sim.intents
    intents.evade_index[f] = np.where(near, base.rival[f], -1)
    intents.speed_factor[f] = np.where(near, 1.3, leaf.params["speed"])
    if has.any():
        h = f[has]
        intents.seek_target[h] = circle_oracle(base, h, base.rival[h], leaf.params["distance"])
    gone = rival_left(base, f, leaf.params["leave"])
    started = leaf.memory(ctx)["started"][agents]
    late = timed_out(ctx, started, np.full(len(f), leaf.params["duration"]))
    return np.where(~has, FAILED, np.where(gone | late, SUCCESS, RUNNING))


def chase_oracle(leaf: Chase, ctx: Any, agents: np.ndarray) -> Any:
    base, f = ctx.world.base, ctx.world.fish[agents]
    has = base.rival[f] >= 0
    base.sim.intents.pursue_index[f] = np.where(has, base.rival[f], -1)
    off = rival_left(base, f, leaf.params["chase_off"])
    late = timed_out(ctx, leaf.memory(ctx)["started"][agents], leaf.duration(base, f))
    return np.where(~has, FAILED, np.where(off | late, SUCCESS, RUNNING))


def feint_oracle(leaf: FeintAttack, ctx: Any, agents: np.ndarray) -> Any:
    base, f = ctx.world.base, ctx.world.fish[agents]
    mem, p = leaf.memory(ctx), leaf.params
    dist, has = rival_distance(base, f)
    fish = base.sim.fish
    rival = np.where(has, base.rival[f], f)
    u = (fish.position[rival] - fish.position[f]) / np.maximum(dist, 1e-9)[:, None]
    closing = np.maximum(np.einsum("ij,ij->i", fish.velocity[f] - fish.velocity[rival], u), 0.0)
    brake = fish.max_force[f] / fish.mass[f]
    reach = 2.0 * closing**2 / (2.0 * brake) + 2.0 * closing * base.sim.dt
    turned = mem["turned"][agents]
    turn = has & (turned < 0) & (dist - p["min_distance"] <= reach + 0.005)
    turned = np.where(turn, ctx.time, turned)
    mem["turned"][agents] = turned
    away = turned >= 0
    intents = base.sim.intents
    intents.pursue_index[f] = np.where(has & ~away, base.rival[f], -1)
    intents.evade_index[f] = np.where(has & away, base.rival[f], -1)
    base.chasing[f] = has & ~away
    off = rival_left(base, f, p["chase_off"])
    started = mem["started"][agents]
    dash_over = ~away & timed_out(ctx, started, np.full(len(f), p["duration"]))
    retreated = away & timed_out(ctx, turned, np.full(len(f), p["retreat"]))
    no_room = (started == ctx.time) & (dist < p["min_distance"])
    done = off | dash_over | retreated
    return np.where(~has | no_room, FAILED, np.where(done, SUCCESS, RUNNING))


def go_home_oracle(leaf: GoHome, ctx: Any, agents: np.ndarray) -> Any:
    base, f = ctx.world.base, ctx.world.fish[agents]
    d = base.sim.fish.position[f] - base.home[f]
    d = np.hypot(d[:, 0], d[:, 2])
    d = np.where(np.isnan(d), np.inf, d)
    homed = np.isfinite(d)
    target = base.home[f].copy()
    target[:, 1] = base.sim.fish.position[f, 1]
    base.sim.intents.seek_target[f[homed]] = target[homed]
    near = d <= leaf.params["arrive"] * base.traits["rivalry.territory_radius"][f]
    return np.where(~homed, FAILED, np.where(near, SUCCESS, RUNNING))


def _written(leaf: Any, ctx: Any) -> list[np.ndarray]:
    """Every array the rivalry leaves write (copies)."""
    base, intents = ctx.world.base, ctx.world.base.sim.intents
    arrays = [
        intents.seek_target,
        intents.speed_factor,
        intents.evade_index,
        intents.pursue_index,
        base.display_target,
        base.chasing,
    ]
    arrays += [a for a in leaf.memory(ctx).values()]
    return [a.copy() for a in arrays]


def _restore(leaf: Any, ctx: Any, saved: list[np.ndarray]) -> None:
    base, intents = ctx.world.base, ctx.world.base.sim.intents
    arrays = [
        intents.seek_target,
        intents.speed_factor,
        intents.evade_index,
        intents.pursue_index,
        base.display_target,
        base.chasing,
    ]
    arrays += [a for a in leaf.memory(ctx).values()]
    for array, value in zip(arrays, saved, strict=True):
        array[...] = value


def test_rivalry_kernels_equal_numpy(monkeypatch: pytest.MonkeyPatch) -> None:
    checked = {"Display": 0, "Chase": 0, "FeintAttack": 0, "GoHome": 0, "intruders": 0}

    def checking(cls: type, oracle: Callable[..., Any]) -> None:
        real = cls.update

        def update(self: Any, ctx: Any, agents: np.ndarray) -> Any:
            before = _written(self, ctx)
            expected = oracle(self, ctx, agents)
            after = _written(self, ctx)
            _restore(self, ctx, before)
            got = real(self, ctx, agents)
            assert np.array_equal(got, expected)
            for want, have in zip(after, _written(self, ctx), strict=True):
                assert want.tobytes() == have.tobytes()
            checked[cls.__name__] += len(agents)
            return got

        monkeypatch.setattr(cls, "update", update)

    checking(Display, display_oracle)
    checking(Chase, chase_oracle)
    checking(FeintAttack, feint_oracle)
    checking(GoHome, go_home_oracle)
    rival_too_close = conditions.is_rival_too_close
    real_rival_update = rival_too_close.update

    def rival_update(self: Any, ctx: Any, agents: np.ndarray) -> Any:
        """The territory question IsRivalTooClose asks (its kernel equals
        ``territory.intruders``: tests/fish/test_leaf_kernels.py) against all pairs."""
        base, f = ctx.world.base, ctx.world.fish[agents]
        radius = base.traits["rivalry.territory_radius"][f] * self.params["radius_scale"]
        got = intruders(base.perception, f, base.home, base.partner, radius)
        want = intruders_oracle(base.perception, f, base.home, base.partner, radius)
        assert got[0].tobytes() == want[0].tobytes() and np.array_equal(got[1], want[1])
        checked["intruders"] += len(f)
        return real_rival_update(self, ctx, agents)

    monkeypatch.setattr(rival_too_close, "update", rival_update)
    session = Session.from_files(seed=5, fish_count=60, animate=False)
    for _ in range(900):
        session.step()
    assert min(checked.values()) > 20, checked


def test_circle_targets_equal_numpy_at_the_edges() -> None:
    """Coincident fish (the fallback direction), a fish on its circle, one at the glass."""
    session = Session.from_files(seed=1, fish_count=12, animate=False)
    base = session.fish_world
    pos = base.sim.fish.position
    pos[1] = pos[0]  # coincident
    pos[3] = pos[2] + [0.1, 0.02, 0.0]  # on the 0.1 m circle (horizontally)
    pos[4] = [0.001, 0.2, 0.001]  # in the corner
    fish = np.array([0, 2, 4, 5], dtype=np.int64)
    other = np.array([1, 3, 5, 4], dtype=np.int64)
    want = circle_oracle(base, fish, other, 0.1)
    f = base.sim.fish
    got = circle_targets(fish, other, 0.1, f.position, f.forward, f.body_length, base.sim.tank.size)
    assert got.tobytes() == want.tobytes()
