"""Turning a :class:`FrameInput` into the batches the GL layer uploads, frame by frame.

:class:`SceneBuilder` keeps what does not change (the static scenery, the fish batch's
colours and indices) and rebuilds it only when the aquarium or the fish set changes;
``version`` numbers tell the GL layer when to re-upload those parts. The overlay lines
are kept for the simulation state they were built from: the live view draws several
frames interpolated between two states, and they all carry the newest state's overlay
data (the same object), so the overlays are built once per state, not per frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from btstudio.render.feedback import feedback_lines
from btstudio.render.fish_mesh import build_rest_mesh
from btstudio.render.frame import FrameInput
from btstudio.render.lighting import Lighting, lighting
from btstudio.render.line_geometry import concat
from btstudio.render.mesh import Mesh
from btstudio.render.overlays import LineSet, OverlaySelection, build_overlays
from btstudio.render.scenery import PlantField, build_static, food_mesh, glass_edges, glass_panes
from btstudio.render.skinning import FishBatch

Array = np.ndarray

GLASS_EDGE = (0.80, 0.92, 0.95, 0.55)
LOD_FISH = 150  # above this many fish, bodies use the low-detail mesh (crowds are small)


@dataclass
class SceneGeometry:
    """Everything to draw this frame; ``*_version`` changes when that part must re-upload."""

    static: Mesh
    static_version: int
    glass: Mesh
    edges: LineSet
    plants: Mesh  # the blades' rest pose (static: they sway in the vertex shader)
    plant_sway: Array  # (bend, lift, phase) per plant vertex, see scenery.PlantField
    fish_positions: Array
    fish_normals: Array
    fish_colours: Array
    fish_indices: Array
    fish_version: int
    food: Mesh
    overlays: LineSet
    labels: list[tuple[Array, str, tuple[float, float, float]]] = field(default_factory=list)
    lighting: Lighting = field(default_factory=lambda: lighting(1.0))
    time: float = 0.0
    water_y: float = 0.5


class SceneBuilder:
    """Caches the per-aquarium geometry and builds each frame's :class:`SceneGeometry`."""

    def __init__(self) -> None:
        self._static_key: object = None
        self._static: Mesh = Mesh.empty()
        self._glass: Mesh = Mesh.empty()
        self._edges = LineSet.empty()
        self._plants: PlantField | None = None
        self.static_version = 0
        self._fish_key: object = None
        self._batch: FishBatch | None = None
        self.fish_version = 0
        self._overlay_key: tuple[object, ...] = ()
        self._overlay_lines = LineSet.empty()
        self._overlay_labels: list[tuple[Array, str, tuple[float, float, float]]] = []
        self.overlay_builds = 0  # how often the overlay lines were built (tests count them)

    def _refresh_static(self, frame: FrameInput) -> None:
        key = (
            frame.tank,
            tuple(
                (d.id, d.kind, d.centres.tobytes(), d.radii.tobytes()) for d in frame.decorations
            ),
        )
        if key == self._static_key:
            return
        self._static_key = key
        self._static = build_static(frame.tank, frame.decorations)
        self._plants = PlantField(frame.tank, frame.decorations)
        self._glass = glass_panes(frame.tank)
        edges = glass_edges(frame.tank)
        self._edges = LineSet(edges, np.tile(np.array(GLASS_EDGE, np.float32), (len(edges), 1)))
        self.static_version += 1

    def _refresh_fish(self, frame: FrameInput) -> FishBatch:
        groups = [(g.species, g.fish, g.joints.shape[1]) for g in frame.fish.groups]
        detail = "high" if frame.fish.count <= LOD_FISH else "low"
        key = (
            detail,
            tuple(s.shape for s in frame.species),
            tuple((s, f.tobytes(), j) for s, f, j in groups),
        )
        if key != self._fish_key or self._batch is None:
            meshes = [build_rest_mesh(s.shape, detail) for s in frame.species]
            self._batch = FishBatch(meshes, groups)
            self._fish_key = key
            self.fish_version += 1
        return self._batch

    @property
    def batch(self) -> FishBatch | None:
        """The current fish batch (for tests and picking)."""
        return self._batch

    def _overlays(
        self, frame: FrameInput, selection: OverlaySelection | None
    ) -> tuple[LineSet, list[tuple[Array, str, tuple[float, float, float]]]]:
        """The overlay lines and labels, rebuilt only when their inputs changed (the same
        overlay data object, selection, selected fish and rest places as last time)."""
        if selection is None or not selection.enabled:
            return LineSet.empty(), []
        key = (frame.overlays, frame.rest_places, selection, frame.selected)
        same = len(key) == len(self._overlay_key) and all(
            a is b or (a == b if isinstance(a, OverlaySelection | int) else False)
            for a, b in zip(key, self._overlay_key, strict=True)
        )
        if not same:
            self._overlay_lines, self._overlay_labels = build_overlays(frame, selection)
            self._overlay_key = key
            self.overlay_builds += 1
        return self._overlay_lines, list(self._overlay_labels)

    def build(
        self,
        frame: FrameInput,
        selection: OverlaySelection | None = None,
        overlays: tuple[LineSet, list[tuple[Array, str, tuple[float, float, float]]]] | None = None,
    ) -> SceneGeometry:
        """Geometry of one frame; overlays as chosen by ``selection`` (None = none), or
        ``overlays``: the lines and labels already built for it (``build_overlays``)."""
        self._refresh_static(frame)
        batch = self._refresh_fish(frame)
        if frame.fish.count:
            g = frame.fish.groups
            positions, normals = batch.skin(
                [x.joints for x in g], [x.frames for x in g], [x.fin_angles for x in g]
            )
        else:
            positions = normals = np.zeros((0, 3), np.float32)
        if overlays is not None and selection is not None and selection.enabled:
            lines, labels = overlays[0], list(overlays[1])
        else:
            lines, labels = self._overlays(frame, selection)
        lines = concat([lines, feedback_lines(frame)])  # outline + tap ripples, always
        plants = self._plants
        return SceneGeometry(
            static=self._static,
            static_version=self.static_version,
            glass=self._glass,
            edges=self._edges,
            plants=plants.rest if plants is not None else Mesh.empty(),
            plant_sway=plants.sway if plants is not None else np.zeros((0, 3), np.float32),
            fish_positions=positions,
            fish_normals=normals,
            fish_colours=batch.colours,
            fish_indices=batch.indices,
            fish_version=self.fish_version,
            food=food_mesh(frame.food, frame.food_kind),
            overlays=lines,
            labels=labels,
            lighting=lighting(frame.light),
            time=frame.time,
            water_y=frame.tank.size[1] * frame.tank.water_level,
        )
