"""Debug overlay geometry: line segments (and label anchors) built from an OverlayData.

Every builder is vectorised over the fish it is asked for and returns a :class:`LineSet`
(segments (N, 2, 3), RGBA colours (N, 4)); the GL layer draws all overlays with one call,
on top of the scene. Which overlays and which fish: :class:`OverlaySelection`.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from btstudio.render.line_geometry import (
    LineSet,
    arrows,
    circles,
    concat,
    crosses,
    frames_of,
)
from btstudio.render.overlay_data import OVERLAYS, OverlayData

if TYPE_CHECKING:
    from btstudio.render.frame import FrameInput

Array = np.ndarray

RADAR_COLOURS = {
    "separation": (1.0, 0.35, 0.30),
    "cohesion": (0.35, 1.0, 0.45),
    "alignment": (0.40, 0.65, 1.0),
    "swarming": (1.0, 0.8, 0.3),
}
FORCE_COLOURS = {
    "containment": (1.0, 0.55, 0.1),
    "avoidance": (1.0, 0.25, 0.1),
    "obstacle_avoidance": (1.0, 0.25, 0.1),
    "flee": (1.0, 0.0, 0.5),
    "evade": (1.0, 0.0, 0.5),
    "seek": (0.2, 1.0, 1.0),
    "pursuit": (0.2, 1.0, 1.0),
    "separation": (1.0, 0.35, 0.30),
    "cohesion": (0.35, 1.0, 0.45),
    "alignment": (0.40, 0.65, 1.0),
    "level": (0.85, 0.5, 1.0),
    "wander": (0.9, 0.9, 0.4),
    "balance": (0.6, 0.6, 0.6),
    "arrive": (0.2, 0.8, 0.8),
}
PALETTE = ((1.0, 0.6, 0.2), (0.6, 1.0, 0.2), (0.2, 0.8, 1.0), (1.0, 0.3, 0.8), (0.8, 0.8, 0.2))


@dataclass(frozen=True)
class OverlaySelection:
    """Which overlays are on, and for which fish: ``scope`` = selected | species | all."""

    enabled: frozenset[str] = frozenset()
    scope: str = "selected"
    species: int | None = None
    force_scale: float | None = None  # metres per force unit; None = automatic

    def fish_indices(self, species: Array, selected: int | None) -> Array:
        if self.scope == "all":
            return np.arange(len(species))
        if self.scope == "species":
            target = self.species
            if target is None and selected is not None and selected < len(species):
                target = int(species[selected])
            return np.nonzero(species == target)[0] if target is not None else np.zeros(0, int)
        if selected is not None and 0 <= selected < len(species):
            return np.array([selected])
        return np.zeros(0, int)

    @staticmethod
    def parse(names: str) -> frozenset[str]:
        """Overlay names from a comma list; ``all`` means every overlay. Raises ValueError."""
        chosen = {n.strip() for n in names.split(",") if n.strip()}
        if "all" in chosen:
            return frozenset(OVERLAYS)
        unknown = sorted(chosen - set(OVERLAYS))
        if unknown:
            raise ValueError(
                f"unknown overlay {unknown[0]!r}; expected one of: all, {', '.join(OVERLAYS)}"
            )
        return frozenset(chosen)


def radar(o: OverlayData, idx: Array) -> LineSet:
    """Per flocking behaviour: the cone rim, its horizontal/vertical FOV arcs and edges."""
    fwd_all, side_all, up_all = frames_of(o.forward[idx])
    pos_all = o.position[idx]
    sets = []
    for k, (name, (radius, fov)) in enumerate(sorted(o.radar.items())):
        colour = (*RADAR_COLOURS.get(name, PALETTE[k % len(PALETTE)]), 0.9)
        r, phi = np.asarray(radius, float)[idx], np.radians(np.asarray(fov, float)[idx])
        ok = np.isfinite(r) & np.isfinite(phi) & (r > 0)
        if not ok.any():
            continue
        r, phi = r[ok], np.minimum(phi[ok], np.pi)
        pos, fwd, side, up = pos_all[ok], fwd_all[ok], side_all[ok], up_all[ok]
        segs = [_arcs(pos, fwd, side, r, phi, 12), _arcs(pos, fwd, up, r, phi, 12)]
        rim_centre = pos + (r * np.cos(phi))[:, None] * fwd
        segs.append(circles(rim_centre, side, up, r * np.sin(phi), 18))
        for sign in (-1, 1):
            edge = pos + r[:, None] * (
                np.cos(phi)[:, None] * fwd + sign * np.sin(phi)[:, None] * side
            )
            segs.append(np.stack([pos, edge], 1))
        sets.append(LineSet.of(np.concatenate(segs), colour))
    return concat(sets)


def _arcs(pos: Array, a: Array, b: Array, r: Array, phi: Array, segments: int = 16) -> Array:
    """Arcs from -phi to +phi per row (phi differs per fish)."""
    t = np.linspace(-1, 1, segments + 1)[None, :] * phi[:, None]
    pts = pos[:, None] + r[:, None, None] * (
        np.cos(t)[..., None] * a[:, None] + np.sin(t)[..., None] * b[:, None]
    )
    return np.stack([pts[:, :-1], pts[:, 1:]], axis=2).reshape(-1, 2, 3)


def feelers(o: OverlayData, idx: Array) -> LineSet:
    """Feeler lines (green, red when penetrating) with a cross sized by the penetration."""
    if o.feeler_tips is None:
        return LineSet.empty()
    tips = o.feeler_tips[idx]
    pen = np.zeros(tips.shape[:2]) if o.feeler_penetration is None else o.feeler_penetration[idx]
    starts = np.broadcast_to(o.position[idx][:, None], tips.shape)
    hit = (pen > 0).reshape(-1)
    colours = np.where(hit[:, None], [1.0, 0.2, 0.15, 1.0], [0.4, 1.0, 0.4, 0.9])
    lines = LineSet.of(np.stack([starts.reshape(-1, 3), tips.reshape(-1, 3)], 1), colours)
    contact = tips.reshape(-1, 3)[hit]
    marks = LineSet.of(crosses(contact, 0.004 + pen.reshape(-1)[hit]), (1.0, 0.2, 0.15, 1.0))
    return concat([lines, marks])


def avoidance(o: OverlayData, idx: Array) -> LineSet:
    """The avoidance cylinder ahead of each fish and, if any, its current threat."""
    if o.avoid_length is None:
        return LineSet.empty()
    fwd, side, up = frames_of(o.forward[idx])
    pos = o.position[idx]
    radius = np.full(len(idx), 0.01) if o.radius is None else o.radius[idx]
    end = pos + o.avoid_length[idx][:, None] * fwd
    segs = [circles(pos, side, up, radius, 10), circles(end, side, up, radius, 10)]
    for a in (side, -side, up, -up):
        segs.append(np.stack([pos + radius[:, None] * a, end + radius[:, None] * a], 1))
    sets = [LineSet.of(np.concatenate(segs), (1.0, 0.75, 0.2, 0.85))]
    if (
        o.threat_index is not None
        and o.obstacle_centres is not None
        and o.obstacle_radii is not None
    ):
        threat = o.threat_index[idx]
        has = threat >= 0
        if has.any():
            c = o.obstacle_centres[threat[has]]
            r = o.obstacle_radii[threat[has]]
            n = len(c)
            ex, ey, ez = (np.tile(e, (n, 1)) for e in np.eye(3))
            rings = np.concatenate(
                [circles(c, ex, ey, r, 24), circles(c, ex, ez, r, 24), circles(c, ey, ez, r, 24)]
            )
            sets.append(LineSet.of(rings, (1.0, 0.3, 0.1, 1.0)))
            sets.append(LineSet.of(np.stack([pos[has], c], 1), (1.0, 0.3, 0.1, 1.0)))
    return concat(sets)


def bender(o: OverlayData, idx: Array) -> LineSet:
    """Curve-bender support points (crosses), their path, and the intersection spheres."""
    sets = []
    if o.support_points is not None:
        pts = o.support_points[idx]
        counts = (
            np.full(len(idx), pts.shape[1])
            if o.support_counts is None
            else np.asarray(o.support_counts)[idx]
        )
        valid = np.arange(pts.shape[1])[None] < counts[:, None]
        seg_ok = valid[:, 1:] & valid[:, :-1]
        path = np.stack([pts[:, :-1], pts[:, 1:]], 2)[seg_ok]
        sets.append(LineSet.of(path, (1.0, 1.0, 1.0, 0.9)))
        sets.append(LineSet.of(crosses(pts[valid], 0.002), (1.0, 0.9, 0.2, 1.0)))
    if o.bender_spheres is not None and o.bender_radii is not None:
        c = o.bender_spheres[idx].reshape(-1, 3)
        r = o.bender_radii[idx].reshape(-1)
        n = len(c)
        ex, ey, ez = (np.tile(e, (n, 1)) for e in np.eye(3))
        sets.append(
            LineSet.of(
                circles(c, ex, ez, r, 12),  # the sphere's horizontal great circle
                (0.6, 0.9, 1.0, 0.7),
            )
        )
    return concat(sets)


def _force_scale(o: OverlayData, selection: OverlaySelection) -> float:
    if selection.force_scale is not None:
        return selection.force_scale
    ref = o.combined_force if o.combined_force is not None else next(iter(o.forces.values()), None)
    if ref is None:
        return 1.0
    mags = np.linalg.norm(ref, axis=1)
    top = float(np.percentile(mags, 90)) if len(mags) else 0.0
    return 0.06 / top if top > 1e-12 else 1.0


def forces(o: OverlayData, idx: Array, selection: OverlaySelection) -> LineSet:
    """Per-behaviour steering forces as coloured arrows, plus the combined force in white.

    All arrows are built in one vectorised call (behaviours × fish rows).
    """
    scale = _force_scale(o, selection)
    pos = o.position[idx]
    vectors, colours = [], []
    for k, (name, vec) in enumerate(sorted(o.forces.items())):
        vectors.append(vec[idx] * scale)
        colours.append(
            np.tile((*FORCE_COLOURS.get(name, PALETTE[k % len(PALETTE)]), 1.0), (len(idx), 1))
        )
    if o.combined_force is not None:
        vectors.append(o.combined_force[idx] * scale)
        colours.append(np.ones((len(idx), 4)))
    if not vectors:
        return LineSet.empty()
    vec = np.concatenate(vectors)
    col = np.concatenate(colours)
    keep = np.linalg.norm(vec, axis=1) > 1e-9
    starts = np.tile(pos, (len(vectors), 1))[keep]
    return LineSet.of(arrows(starts, vec[keep]), np.repeat(col[keep], 3, axis=0))


def simple_arrow(pos: Array, vec: Array | None, idx: Array, scale: float, colour: tuple) -> LineSet:
    if vec is None:
        return LineSet.empty()
    return LineSet.of(arrows(pos[idx], vec[idx] * scale), colour)


def depth_band(o: OverlayData, idx: Array) -> LineSet:
    """The species' comfort band: a vertical bar from low to high with ticks, and the fish."""
    if o.depth_band is None:
        return LineSet.empty()
    pos = o.position[idx]
    low, high = o.depth_band[idx, 0], o.depth_band[idx, 1]
    base = pos.copy()
    bottom, top = base.copy(), base.copy()
    bottom[:, 1], top[:, 1] = low, high
    tick = np.array([0.015, 0, 0])
    segs = np.concatenate(
        [
            np.stack([bottom, top], 1),
            np.stack([bottom - tick, bottom + tick], 1),
            np.stack([top - tick, top + tick], 1),
        ]
    )
    inside = (pos[:, 1] >= low) & (pos[:, 1] <= high)
    colour = np.where(np.tile(inside, 3)[:, None], [0.5, 0.8, 1.0, 0.9], [1.0, 0.5, 0.2, 0.9])
    return LineSet.of(segs, colour)


def target(o: OverlayData, idx: Array) -> LineSet:
    """A magenta line to the current target and a cross on it."""
    if o.target is None:
        return LineSet.empty()
    tgt = o.target[idx]
    ok = np.all(np.isfinite(tgt), axis=1)
    pos = o.position[idx][ok]
    return concat(
        [
            LineSet.of(np.stack([pos, tgt[ok]], 1), (1.0, 0.3, 1.0, 0.8)),
            LineSet.of(crosses(tgt[ok], 0.01), (1.0, 0.3, 1.0, 1.0)),
        ]
    )


def rest_places(frame: FrameInput) -> LineSet:
    """Rest places as rings on the ground (teal) with a post."""
    if not frame.rest_places:
        return LineSet.empty()
    c = np.array([p.position for p in frame.rest_places], float)
    r = np.array([p.radius for p in frame.rest_places], float)
    n = len(c)
    ex, ez = np.tile([1.0, 0, 0], (n, 1)), np.tile([0, 0, 1.0], (n, 1))
    post = np.stack([c, c + np.array([0, 0.03, 0])], 1)
    return LineSet.of(np.concatenate([circles(c, ex, ez, r, 24), post]), (0.3, 1.0, 0.85, 0.9))


@dataclass
class OverlayBuild:
    lines: list[LineSet] = field(default_factory=list)
    labels: list[tuple[Array, str, tuple[float, float, float]]] = field(default_factory=list)


def build_overlays(
    frame: FrameInput, selection: OverlaySelection
) -> tuple[LineSet, list[tuple[Array, str, tuple[float, float, float]]]]:
    """All enabled overlays for the selected fish: (LineSet, labels [(anchor, text, rgb)])."""
    o: OverlayData | None = frame.overlays
    out = OverlayBuild()
    on = selection.enabled
    if "rest" in on:
        out.lines.append(rest_places(frame))
    if o is None or o.count == 0:
        return concat(out.lines), out.labels
    idx = selection.fish_indices(frame.fish.species[: o.count], frame.selected)
    if len(idx):
        if "radar" in on and o.radar:
            out.lines.append(radar(o, idx))
        if "feelers" in on:
            out.lines.append(feelers(o, idx))
        if "avoidance" in on:
            out.lines.append(avoidance(o, idx))
        if "bender" in on:
            out.lines.append(bender(o, idx))
        if "forces" in on:
            out.lines.append(forces(o, idx, selection))
        if "velocity" in on:
            out.lines.append(simple_arrow(o.position, o.velocity, idx, 0.5, (0.9, 0.95, 1.0, 0.9)))
        if "depth" in on:
            out.lines.append(depth_band(o, idx))
        if "provenance" in on:
            out.lines.append(
                simple_arrow(o.position, o.provenance, idx, 25.0, (0.6, 0.4, 1.0, 0.9))
            )
        if "target" in on:
            out.lines.append(target(o, idx))
        if "labels" in on and o.labels is not None:
            for i in idx:
                anchor = o.position[i] + np.array([0.0, 0.03, 0.0])
                out.labels.append((anchor, o.labels[i], (1.0, 1.0, 1.0)))
    return concat(out.lines), out.labels
