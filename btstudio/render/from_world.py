"""Filling the renderer's inputs from the real simulation, steering and animation objects.

The simulation (:class:`btstudio.sim.world.World`), the steering debug record
(:class:`btstudio.steering.debug.StepDebug`), and the animation poses/debug data
(:mod:`btstudio.anim.locomotion`, per species views of one population pose) are translated into
:class:`~btstudio.render.frame.FrameInput` / :class:`~btstudio.render.overlay_data.OverlayData`
here, so the GL code and the tests only ever see plain arrays.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from btstudio.anim.locomotion import LocomotionDebug, Pose
from btstudio.render.fish_shape import PLANS, FishShape
from btstudio.render.frame import (
    Decoration,
    FishFrame,
    FishGroup,
    FrameInput,
    RestPlace,
    SpeciesLook,
    TankView,
)
from btstudio.render.overlay_data import OverlayData
from btstudio.sim.world import World
from btstudio.steering.debug import StepDebug

Array = np.ndarray

#: Body plans guessed from species names when a species has no ``appearance:``.
_NAME_PLANS = (
    ("tetra", "tetra"),
    ("loach", "loach"),
    ("pleco", "catfish"),
    ("cat", "catfish"),
    ("cichlid", "cichlid"),
    ("ram", "cichlid"),
    ("danio", "danio"),
    ("gourami", "livebearer"),
)


def shape_for(name: str, appearance: Mapping[str, Any] | None) -> FishShape:
    """The species' shape: its ``appearance:`` mapping, else a plan guessed from its name."""
    if appearance:
        return FishShape.from_mapping(appearance)
    for key, plan in _NAME_PLANS:
        if key in name:
            return PLANS[plan]
    return PLANS["default"]


def species_looks(
    names: Sequence[str], appearances: Mapping[str, Mapping[str, Any]]
) -> list[SpeciesLook]:
    """One :class:`SpeciesLook` per world species, in world species order."""
    return [SpeciesLook(n, shape_for(n, appearances.get(n))) for n in names]


def tank_view(world: World) -> TankView:
    t = world.tank
    return TankView(size=(t.width, t.height, t.depth), front_sign=1.0)


def decorations(world: World) -> list[Decoration]:
    out = []
    for deco in world.obstacles.decorations:
        centres = np.array([s.centre for s in deco.spheres], float).reshape(-1, 3)
        radii = np.array([s.radius for s in deco.spheres], float)
        out.append(Decoration(deco.id, deco.kind, centres, radii))
    return out


def rest_places(world: World) -> list[RestPlace]:
    return [
        RestPlace(p.id, p.kind, np.asarray(p.position, float), float(p.radius))
        for p in world.rest_places
    ]


def fin_matrix(pose: Pose) -> Array:
    """The renderer's (n, 4) fin angles: pectoral L, pectoral R, dorsal, caudal."""
    f = pose.fins
    return np.stack([f.pectoral_left, f.pectoral_right, f.dorsal, f.caudal], axis=1)


def fish_frame(groups: Sequence[tuple[int, Array, Pose]]) -> FishFrame:
    """Fish groups from (species index, world fish indices, that species' pose)."""
    return FishFrame(
        [
            FishGroup(
                s,
                np.asarray(idx),
                pose.joints,
                (pose.forward, pose.side, pose.up),
                fin_matrix(pose),
            )
            for s, idx, pose in groups
            if len(idx)
        ]
    )


def overlay_data(
    world: World,
    step: StepDebug | None,
    bender: Mapping[int, LocomotionDebug] | None = None,
    labels: Sequence[str] | None = None,
) -> OverlayData:
    """The overlays' view of one step; ``bender`` maps world fish index → its anim debug."""
    f = world.fish
    n = f.n
    data = OverlayData(
        position=f.position.copy(),
        forward=f.forward.copy(),
        velocity=f.velocity.copy(),
        radius=f.radius.copy(),
        provenance=f.provenance.copy(),
    )
    height = world.tank.height
    data.depth_band = np.stack([f.band_low * height, f.band_high * height], axis=1)
    target = world.intents.seek_target.copy()
    flee = world.intents.flee_target
    target = np.where(np.isnan(target[:, :1]), flee, target)
    pursue = world.intents.pursue_index
    has = pursue >= 0
    target[has] = f.position[pursue[has]]
    data.target = target
    data.obstacle_centres = world.obstacles.centres
    data.obstacle_radii = world.obstacles.radii
    if step is not None and step.n == n:
        data.forces = {k: v for k, v in step.forces.items()}
        data.combined_force = step.combined
        data.feeler_tips = step.feeler_tip[:, None, :]
        data.feeler_penetration = step.feeler_penetration[:, None]
        data.avoid_length = np.nan_to_num(step.avoidance_length, nan=0.0)
        data.threat_index = step.avoidance_threat
        data.radar = {k: (step.radar_radius[k], step.radar_fov_deg[k]) for k in step.radar_radius}
    if bender:
        _bender_arrays(data, n, bender)
    data.labels = list(labels) if labels is not None else None
    return data


def _bender_arrays(data: OverlayData, n: int, bender: Mapping[int, LocomotionDebug]) -> None:
    points = max(len(d.support_points) for d in bender.values())
    spheres = max(len(d.sphere_radii) for d in bender.values())
    sp = np.full((n, max(points, 1), 3), np.nan)
    counts = np.zeros(n, int)
    centres = np.zeros((n, max(spheres, 1), 3))
    radii = np.zeros((n, max(spheres, 1)))
    for i, d in bender.items():
        k = min(d.support_count, len(d.support_points))
        sp[i, :k] = d.support_points[:k]
        counts[i] = k
        centres[i, : len(d.sphere_radii)] = d.sphere_centres
        radii[i, : len(d.sphere_radii)] = d.sphere_radii
    data.support_points, data.support_counts = sp, counts
    data.bender_spheres, data.bender_radii = centres, radii


def frame_input(
    world: World,
    looks: list[SpeciesLook],
    groups: Sequence[tuple[int, Array, Pose]],
    overlays: OverlayData | None = None,
    selected: int | None = None,
    scenery: tuple[TankView, list[Decoration], list[RestPlace]] | None = None,
) -> FrameInput:
    """The whole frame; pass ``scenery`` (cached tank/decorations/rest places) to save work."""
    tank, decos, rests = scenery or (tank_view(world), decorations(world), rest_places(world))
    food = world.food
    alive = food.position[food.alive] if len(food) else np.zeros((0, 3))
    kinds = food.kind[food.alive] if len(food) else np.zeros(0, dtype=np.int64)
    return FrameInput(
        time=world.time,
        tank=tank,
        decorations=decos,
        rest_places=rests,
        species=looks,
        fish=fish_frame(groups),
        food=alive,
        food_kind=kinds,
        light=float(world.clock.light),
        overlays=overlays,
        selected=selected,
    )
