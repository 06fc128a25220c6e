"""The aquarium as an image: the live view for Qt's ``offscreen`` platform.

On ``QT_QPA_PLATFORM=offscreen`` a ``QOpenGLWidget`` gets no OpenGL context, so the
studio (and a team's pytest checks of it, :mod:`btstudio.testing`) would show no
aquarium. :class:`ImageAquariumView` is a plain widget with the same controls as
:class:`~.view.AquariumView` (its non-GL methods are shared, not copied): a timer renders
the newest simulation state through the headless EGL renderer of ``btstudio shot``
(:class:`~.offscreen.OffscreenRenderer`, same camera, overlays and labels) and paints the
image. Mouse input (orbit, pan, zoom, the select / feed / tap tools with ray picking) works
as in the GL view. PyOpenGL must be on EGL before this module is imported
(:func:`btstudio.ui.app.application` sees to it on the offscreen platform).
"""

from __future__ import annotations

import time
from typing import Any

from PySide6.QtCore import QCoreApplication, QPointF, Qt, QTimer, Signal
from PySide6.QtGui import QColor, QImage, QPainter, QPaintEvent, QResizeEvent
from PySide6.QtWidgets import QWidget

from btstudio.engine.aquarium_source import AquariumSource
from btstudio.render.blas import blas_threads
from btstudio.render.camera import Camera, preset, project_labels
from btstudio.render.frame import FrameInput
from btstudio.render.scene import SceneBuilder, SceneGeometry
from btstudio.ui.aquarium.follow import follow_camera
from btstudio.ui.aquarium.interpolate import blend_alpha, interpolate
from btstudio.ui.aquarium.labels import paint_labels
from btstudio.ui.aquarium.offscreen import OffscreenRenderer
from btstudio.ui.aquarium.sim_loop import SimLoop
from btstudio.ui.aquarium.view import AquariumView

FRAME_MS = 33  # software EGL: ~30 Hz is what a CPU renderer keeps up with
# the GL view's methods that touch no GL, shared (typed loosely: mypy binds them to it)
_GL_VIEW: Any = AquariumView


class ImageAquariumView(QWidget):
    """The aquarium rendered offscreen into an image (see the module docstring)."""

    fishSelected = Signal(int)  # -1 = selection cleared
    foodDropped = Signal(float, float, float)
    feedRefused = Signal(str)
    glassTapped = Signal(float, float, float, float)
    statsChanged = Signal(str)
    playingChanged = Signal(bool)  # as the GL view's: the toolbar follows them
    speedChanged = Signal(object)

    def __init__(self, source: AquariumSource, parent: Any = None, threaded: bool = False) -> None:
        super().__init__(parent)
        self.setMinimumSize(320, 200)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.source = source
        self.loop = SimLoop(source)
        self.threaded = threaded
        if threaded:  # never leave the worker running after the view or the app
            self.destroyed.connect(self.loop.stop)
            app = QCoreApplication.instance()
            if app is not None:
                app.aboutToQuit.connect(self.loop.stop)
        self._frame: FrameInput | None = None
        self._geo: SceneGeometry | None = None
        self._geo_serial = -1
        self.camera: Camera = preset("front", self.source.tank_size)
        self.preset_name: str | None = "front"
        self.tool = "select"
        self.feed_kind = "flakes"
        self.selected: int | None = None
        self.following = False
        self.overlays: set[str] = set()
        self.scope = "selected"
        self.scope_species: int | None = None
        self.show_fps = False
        self.builder = SceneBuilder()
        self.offscreen: OffscreenRenderer | None = None
        self.image: QImage | None = None  # the last rendered frame, shown by paintEvent
        self.frame_times: list[float] = []
        self.paints = 0  # frames rendered (tests count them)
        self.last_split = (0.0, 0.0, 0.0)  # sim, geometry, GL seconds of the last frame
        self._press: QPointF | None = None
        self._last_mouse: QPointF | None = None
        self._dragged = False
        self._labels: list[tuple[float, float, str]] = []
        self.timer = QTimer(self)
        self.timer.setInterval(FRAME_MS)
        self.timer.timeout.connect(self.render_frame)
        self.timer.start()

    # controls, stats, mouse and tools: exactly the GL view's
    playing = _GL_VIEW.playing
    pause = _GL_VIEW.pause
    set_speed = _GL_VIEW.set_speed
    step_once = _GL_VIEW.step_once
    skip_ahead = _GL_VIEW.skip_ahead
    set_time_of_day = _GL_VIEW.set_time_of_day
    run_on_source = _GL_VIEW.run_on_source
    _sync_selection = _GL_VIEW._sync_selection
    set_tool = _GL_VIEW.set_tool
    set_overlay = _GL_VIEW.set_overlay
    set_scope = _GL_VIEW.set_scope
    set_preset = _GL_VIEW.set_preset
    follow = _GL_VIEW.follow
    select = _GL_VIEW.select
    selection = _GL_VIEW.selection
    fps = _GL_VIEW.fps
    readout = _GL_VIEW.readout
    stats_text = _GL_VIEW.stats_text
    sim_time = _GL_VIEW.sim_time
    mousePressEvent = _GL_VIEW.mousePressEvent
    mouseMoveEvent = _GL_VIEW.mouseMoveEvent
    mouseReleaseEvent = _GL_VIEW.mouseReleaseEvent
    wheelEvent = _GL_VIEW.wheelEvent
    click = _GL_VIEW.click
    stop_simulation = _GL_VIEW.stop_simulation

    def play(self) -> None:
        self.loop.set_playing(True)
        self.timer.start()
        self.playingChanged.emit(True)

    def resizeEvent(self, event: QResizeEvent) -> None:
        if self.preset_name is not None and not self.following:
            self.camera = preset(
                self.preset_name, self.source.tank_size, aspect=self.width() / max(self.height(), 1)
            )
        super().resizeEvent(event)

    def render_frame(self) -> None:
        """One timer tick: advance (unthreaded) and render the newest state to the image."""
        if self.threaded and not self.loop.running:
            self.loop.start()
        with blas_threads(1):  # many small products: one BLAS thread is faster (render.blas)
            self._render()
        self.update()

    def _renderer(self, width: int, height: int) -> OffscreenRenderer:
        """The EGL renderer, its framebuffer at the widget's size."""
        if self.offscreen is None:
            self.offscreen = OffscreenRenderer(width, height, samples=0)
        elif (self.offscreen.width, self.offscreen.height) != (width, height):
            self.offscreen.context.resize(width, height)
            self.offscreen.width, self.offscreen.height = width, height
        return self.offscreen

    def _render(self) -> None:
        t0 = time.perf_counter()
        if not self.threaded:
            self.loop.iterate()
        t1 = time.perf_counter()
        before, newest = self.loop.latest()
        if newest is None:
            return
        alpha = blend_alpha(before, newest, self.loop.clock())
        frame = interpolate(before.frame if before is not None else None, newest.frame, alpha)
        self._frame = frame
        if self.following and self.selected is not None:
            self.camera = follow_camera(
                frame.fish.joints_of(self.selected), self.camera, 0.2, self.source.tank_size
            )
        key = newest.serial if alpha >= 1.0 else -1
        if key >= 0 and key == self._geo_serial and self._geo is not None:
            geo = self._geo  # no new state: render again (the camera may have moved)
        else:
            selection = self.selection() if self.overlays else None
            built = newest.overlays if newest.selection == selection else None
            geo = self.builder.build(frame, selection, built)
            self._geo, self._geo_serial = geo, key
        t2 = time.perf_counter()
        w, h = max(self.width(), 1), max(self.height(), 1)
        offscreen = self._renderer(w, h)
        offscreen.renderer.render(geo, self.camera, w, h, offscreen.context.framebuffer.fbo)
        rgb = offscreen.context.read_rgb()
        self.image = QImage(rgb.data, w, h, 3 * w, QImage.Format.Format_RGB888).copy()
        t3 = time.perf_counter()
        self.last_split = (t1 - t0, t2 - t1, t3 - t2)
        self.paints += 1
        self.frame_times = (self.frame_times + [t0])[-60:]
        self._labels = project_labels(geo.labels, self.camera, w, h)

    def paintEvent(self, event: QPaintEvent) -> None:
        painter = QPainter(self)
        if self.image is None:
            painter.fillRect(self.rect(), QColor(10, 22, 34))
        else:
            painter.drawImage(0, 0, self.image)
        if self._labels:
            paint_labels(painter, self._labels)
        if self.show_fps:
            painter.setPen(QColor(230, 240, 245))
            painter.drawText(10, 18, self.stats_text())
        painter.end()

    def keyPressEvent(self, event: Any) -> None:
        key = event.key()
        if key == Qt.Key.Key_Space:
            (self.pause if self.loop.playing else self.play)()
        elif key == Qt.Key.Key_F:
            self.follow(not self.following)
        elif key == Qt.Key.Key_Period:
            self.step_once()
        else:
            super().keyPressEvent(event)

    def closeEvent(self, event: Any) -> None:
        self.timer.stop()
        self.stop_simulation()
        if self.offscreen is not None:
            self.offscreen.close()
            self.offscreen = None
        super().closeEvent(event)
