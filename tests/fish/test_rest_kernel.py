"""GoToRestPlace and Rest compute their intents in kernels (fish/kernels.py): through a
night in the aquarium they write the same bits as their numpy formulation (the oracles
below), every tick, for every fish that runs them."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from btstudio.bt.status import FAILED, RUNNING, SUCCESS
from btstudio.engine.session import Session
from btstudio.fish.fish_world import FishWorld
from btstudio.fish.leaves.resting import GoToRestPlace, Rest


def rest_headings(base: FishWorld, fish: np.ndarray) -> np.ndarray:
    fwd = base.sim.fish.forward[fish].copy()
    fwd[:, 1] = 0.0
    schools = (
        base.traits.flag("schooling.schools")[fish]
        & base.traits.flag("schooling.rest_aligned")[fish]
    )
    if schools.any():
        all_fwd = base.sim.fish.forward.copy()
        all_fwd[:, 1] = 0.0
        resting = base.needs.resting
        species = base.sim.fish.species
        for place in np.unique(base.rest_place[fish[schools]]):
            if place < 0:
                continue
            rows = np.flatnonzero(schools & (base.rest_place[fish] == place))
            for s in np.unique(species[fish[rows]]):
                mates = resting & (base.rest_place == place) & (species == s)
                mean = all_fwd[mates].sum(axis=0)
                if np.linalg.norm(mean) > 1e-9:
                    sel = rows[species[fish[rows]] == s]
                    fwd[sel] = mean
    norm = np.linalg.norm(fwd, axis=1, keepdims=True)
    fallback = np.array([1.0, 0.0, 0.0])
    return np.where(norm > 1e-9, fwd / np.maximum(norm, 1e-12), fallback)


def rest_oracle(base: FishWorld, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    fish = base.sim.fish
    pos = fish.position[f]
    spot = base.rest_point[f].copy()
    heading = rest_headings(base, f)
    away = np.linalg.norm((pos - spot)[:, [0, 2]], axis=1)
    radius = np.maximum(
        base.rest_place_radius(np.maximum(base.rest_place[f], 0)) * 0.6, fish.body_length[f]
    )
    radius = np.where(base.rest_place[f] >= 0, radius, fish.body_length[f])
    target = np.where((away < radius)[:, None], pos + heading * 0.05, spot)
    target[:, 1] = pos[:, 1] + np.clip(spot[:, 1] - pos[:, 1], -0.003, 0.003)
    rested = base.needs.fatigue[f] <= base.traits["needs.rested_threshold"][f]
    return target, np.where(rested & base.active(f), SUCCESS, RUNNING)


def go_rest_oracle(
    base: FishWorld, f: np.ndarray, params: dict[str, Any]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    place = base.rest_place[f]
    has = place >= 0
    pos = base.sim.fish.position[f]
    spot = base.rest_point[f]
    target = spot.copy()
    left = np.linalg.norm(pos - np.where(has[:, None], spot, pos), axis=1)
    far = has & (left > 2.5 * base.navigator.cell)
    steps = max(1, int(round(params["lookahead"] / base.navigator.cell)))
    for p in np.unique(place[far]):
        rows = np.flatnonzero(far & (place == p))
        target[rows] = base.flow_field(int(p)).waypoint(pos[rows], steps)
    target = base.sim.tank.clamp_inside(target, base.sim.fish.radius[f] + 0.002)
    slow = np.clip(left / 0.15, 0.35, 1.0)
    arrived = has & (left <= params["arrive"])
    status = np.where(~has, FAILED, np.where(arrived, SUCCESS, RUNNING))
    return target[has], has, params["speed"] * slow, status


@pytest.mark.parametrize("hour", [21.5, 6.5])
def test_rest_kernels_equal_numpy(hour: float, monkeypatch: pytest.MonkeyPatch) -> None:
    checked = {"Rest": 0, "GoToRestPlace": 0}
    rest_update, go_update = Rest.update, GoToRestPlace.update

    def checked_rest(self: Rest, ctx: Any, agents: np.ndarray) -> Any:
        base, f = ctx.world.base, ctx.world.fish[agents]
        target, status = rest_oracle(base, f)
        got = rest_update(self, ctx, agents)
        assert np.array_equal(got, status)
        assert base.sim.intents.seek_target[f].tobytes() == target.tobytes()
        checked["Rest"] += len(f)
        return got

    def checked_go(self: GoToRestPlace, ctx: Any, agents: np.ndarray) -> Any:
        base, f = ctx.world.base, ctx.world.fish[agents]
        target, has, speed, status = go_rest_oracle(base, f, self.params)
        got = go_update(self, ctx, agents)
        assert np.array_equal(got, status)
        assert base.sim.intents.seek_target[f[has]].tobytes() == target.tobytes()
        assert base.sim.intents.speed_factor[f].tobytes() == speed.tobytes()
        checked["GoToRestPlace"] += len(f)
        return got

    monkeypatch.setattr(Rest, "update", checked_rest)
    monkeypatch.setattr(GoToRestPlace, "update", checked_go)
    session = Session.from_files(seed=2, fish_count=50, animate=False)
    session.set_time_of_day(hour)  # the day ends (or begins): fish go to rest, rest, leave
    for _ in range(900):
        session.step()
    assert checked["Rest"] > 1000 and checked["GoToRestPlace"] > 200, checked
