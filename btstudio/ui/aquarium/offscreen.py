"""Headless rendering of the aquarium to an image (``btstudio shot`` and the GL tests).

Call :func:`btstudio.ui.gl.platform.use_egl` before importing this module in a fresh
process: it imports OpenGL, and PyOpenGL fixes its platform at first import.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from btstudio.engine.aquarium_source import AquariumSource
from btstudio.render.blas import blas_threads
from btstudio.render.camera import Camera, preset, project_labels
from btstudio.render.frame import FrameInput
from btstudio.render.overlays import OverlaySelection
from btstudio.render.png import write_png
from btstudio.render.scene import SceneBuilder, SceneGeometry
from btstudio.ui.aquarium.follow import follow_camera
from btstudio.ui.gl.egl_context import HeadlessContext
from btstudio.ui.gl.renderer import AquariumRenderer


@dataclass
class ShotResult:
    """The rendered image and what a test needs to check it against the scene."""

    image: np.ndarray  # (H, W, 3) uint8
    camera: Camera
    frame: FrameInput
    geometry: SceneGeometry
    labels: list[tuple[float, float, str]] = field(default_factory=list)  # pixel x, y, text


class OffscreenRenderer:
    """An EGL context + renderer + scene builder of a fixed size; render many frames."""

    def __init__(self, width: int = 1280, height: int = 720, samples: int = 4) -> None:
        self.width, self.height = width, height
        self.context = HeadlessContext(width, height, samples)
        self.renderer = AquariumRenderer(line_width=1.5)  # shots: quality over speed
        self.builder = SceneBuilder()

    def render(
        self,
        frame: FrameInput,
        camera: Camera,
        selection: OverlaySelection | None = None,
        read: bool = True,
    ) -> ShotResult:
        geometry = self.builder.build(frame, selection)
        self.renderer.render(
            geometry, camera, self.width, self.height, self.context.framebuffer.fbo
        )
        image = self.context.read_rgb() if read else np.zeros((0, 0, 3), np.uint8)
        labels = project_labels(geometry.labels, camera, self.width, self.height)
        return ShotResult(image, camera, frame, geometry, labels)

    def close(self) -> None:
        self.renderer.delete()
        self.context.close()


def shot(
    out: str | Path | None,
    aquarium: str | Path | None = None,
    seconds: float = 3.0,
    seed: int | None = None,
    overlays: frozenset[str] = frozenset(),
    follow: int | None = None,
    size: tuple[int, int] = (1280, 720),
    view: str = "front",
    source: AquariumSource | None = None,
    tree: str | Path | None = None,
) -> ShotResult:
    """Run the aquarium for ``seconds`` and render one frame (written to ``out`` if given).

    Without ``source`` the engine session runs the aquarium with its behaviour trees
    (``tree`` replaces the tree file of the same name).
    """
    with blas_threads(1):
        if source is None:
            from btstudio.ui.aquarium.session_source import SessionSource

            source = SessionSource.from_files(aquarium, tree=tree, seed=seed)
        return _shot(out, seconds, overlays, follow, size, view, source)


def _shot(
    out: str | Path | None,
    seconds: float,
    overlays: frozenset[str],
    follow: int | None,
    size: tuple[int, int],
    view: str,
    source: AquariumSource,
) -> ShotResult:
    live = source
    live.run(seconds)
    width, height = size
    n = live.session.world.fish.n
    if follow is not None and not 0 <= follow < n:
        raise ValueError(f"--follow {follow}: there are {n} fish (0..{n - 1})")
    scope = "selected" if follow is not None else "all"
    selection = OverlaySelection(overlays, scope=scope) if overlays else None
    frame = live.frame(selection, selected=follow)
    if follow is not None:
        camera = follow_camera(frame.fish.joints_of(follow), None, tank_size=live.tank_size)
    else:
        camera = preset(view, live.tank_size, aspect=width / height)
    renderer = OffscreenRenderer(width, height)
    try:
        result = renderer.render(frame, camera, selection)
    finally:
        renderer.close()
    if result.labels:
        from btstudio.ui.aquarium.labels import draw_labels_on_image

        result.image = draw_labels_on_image(result.image, result.labels)
    if out is not None:
        write_png(out, result.image)
    return result
