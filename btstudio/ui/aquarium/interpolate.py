"""Drawing between two completed simulation states, so slow speeds look smooth (Qt-free).

The view is one publish interval behind the simulation: it draws ``lerp(before, newest,
alpha)`` with ``alpha`` the share of the newest state's interval that has passed. Spine
joints, segment frames, fin angles, food (when the pellets are the same) and the light
are interpolated; overlays and everything else come from the newest state.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from btstudio.render.frame import FishFrame, FishGroup, FrameInput
from btstudio.ui.aquarium.sim_loop import Published


def blend_alpha(before: Published | None, newest: Published, now: float) -> float:
    """How far from ``before`` to ``newest`` the view is at wall time ``now`` (0..1)."""
    if before is None or newest.interval <= 0.0:
        return 1.0
    return float(np.clip((now - newest.wall) / newest.interval, 0.0, 1.0))


def _lerp(a: np.ndarray, b: np.ndarray, t: float) -> np.ndarray:
    return a + (b - a) * t


def _group(a: FishGroup, b: FishGroup, t: float) -> FishGroup:
    if (
        a.species != b.species
        or a.joints.shape != b.joints.shape
        or not np.array_equal(a.fish, b.fish)
    ):
        return b
    frames = b.frames
    if a.frames is not None and b.frames is not None:
        frames = (
            _lerp(a.frames[0], b.frames[0], t),
            _lerp(a.frames[1], b.frames[1], t),
            _lerp(a.frames[2], b.frames[2], t),
        )
    fins = b.fin_angles
    if a.fin_angles is not None and b.fin_angles is not None:
        fins = _lerp(a.fin_angles, b.fin_angles, t)
    return FishGroup(b.species, b.fish, _lerp(a.joints, b.joints, t), frames, fins)


def interpolate(before: FrameInput | None, newest: FrameInput, t: float) -> FrameInput:
    """The frame ``t`` of the way from ``before`` to ``newest`` (``newest`` at t >= 1)."""
    if before is None or t >= 1.0:
        return newest
    groups = newest.fish.groups
    if len(before.fish.groups) == len(groups):
        groups = [_group(a, b, t) for a, b in zip(before.fish.groups, groups, strict=True)]
    food = newest.food
    if before.food.shape == food.shape:
        food = _lerp(before.food, food, t)
    return replace(
        newest,
        time=before.time + (newest.time - before.time) * t,
        fish=FishFrame(groups),
        food=food,
        light=before.light + (newest.light - before.light) * t,
    )
