"""The live 3D aquarium view: a widget drawing the running simulation in a native GL window.

The same :class:`~btstudio.ui.gl.renderer.AquariumRenderer` as ``btstudio shot`` draws
into the back buffer of a :class:`~.gl_window.GLWindow` embedded in the widget (a native
window, not a ``QOpenGLWidget``: no composition pass per frame, see :mod:`.gl_window`).
The simulation runs in a :class:`~.sim_loop.SimLoop` — on its worker thread in the
studio (``threaded``), else one iteration per paint. A timer
repaints at up to ~60 Hz; each paint draws the newest completed state, interpolated from
the one before (:mod:`.interpolate`), so ×0.25 looks smooth and a slow step never holds
a frame back. With nothing new to show (paused, or stepping through a tree: no new
state, the interpolation done, the camera still) the timer draws nothing; input and
controls repaint on their own. While the simulation runs flat out (as fast as possible,
or behind the speed asked for) the view draws at most ~28 frames per second: each frame
costs the machine ~20 ms of CPU (a third in this thread, the rest in the software rasteriser's
threads), time the simulation then needs more than the view needs more frames.

Mouse: left-drag orbits, right- or middle-drag pans, wheel zooms; a left *click* uses the
current tool — ``select`` (ray-picks the fish under the cursor), ``feed`` (drops food on
the surface above the click) or ``tap`` (knocks on the glass where clicked; Shift = hard,
Ctrl = gentle). Tools go through the source's user-event API, so they are recorded.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np
from PySide6.QtCore import QCoreApplication, QPointF, Qt, QTimer, Signal
from PySide6.QtGui import (
    QColor,
    QImage,
    QMouseEvent,
    QPainter,
    QPaintEvent,
    QSurfaceFormat,
    QWheelEvent,
)
from PySide6.QtWidgets import QVBoxLayout, QWidget

from btstudio.engine.aquarium_source import AquariumSource
from btstudio.render.blas import blas_threads
from btstudio.render.camera import Camera, pixel_ray, preset, project_labels
from btstudio.render.frame import FrameInput
from btstudio.render.overlays import OverlaySelection
from btstudio.render.picking import feed_point, pick_fish, ray_tank
from btstudio.render.scene import SceneBuilder, SceneGeometry
from btstudio.ui.aquarium.follow import follow_camera
from btstudio.ui.aquarium.gl_window import GLWindow
from btstudio.ui.aquarium.interpolate import blend_alpha, interpolate
from btstudio.ui.aquarium.labels import LabelSprites
from btstudio.ui.aquarium.sim_loop import SimLoop

if TYPE_CHECKING:
    from btstudio.ui.gl.renderer import AquariumRenderer

TOOLS = ("select", "feed", "tap")
FEED_COUNT = 5  # items one Feed click drops
CLICK_PIXELS = 4
FRAME_MS = 16  # the repaint timer: up to ~60 frames per second
SATURATED_FRAME_MS = 36  # while the simulation runs flat out (sim_loop.SimLoop.saturated)


def gl_format() -> QSurfaceFormat:
    """OpenGL 3.3 core with a depth buffer, no vsync; multisampling from ``BTSTUDIO_MSAA``
    (default 0).

    Multisampling doubles the fill cost on software OpenGL (llvmpipe), which is what this
    view must run on; set ``BTSTUDIO_MSAA=4`` on a GPU for smoother edges. The swap does
    not wait for a vertical blank: the repaint timer paces the frames.
    """
    fmt = QSurfaceFormat()
    fmt.setVersion(3, 3)
    fmt.setProfile(QSurfaceFormat.OpenGLContextProfile.CoreProfile)
    fmt.setDepthBufferSize(24)
    fmt.setSwapInterval(0)
    try:
        samples = int(os.environ.get("BTSTUDIO_MSAA", "0"))
    except ValueError:
        samples = 0
    fmt.setSamples(max(0, min(samples, 16)))
    return fmt


def is_software_gl() -> bool:
    """Whether the current context renders in software (llvmpipe, softpipe, swrast)."""
    from OpenGL import GL as gl

    name = (gl.glGetString(gl.GL_RENDERER) or b"").decode(errors="replace").lower()
    return any(k in name for k in ("llvmpipe", "softpipe", "swrast", "software"))


class AquariumView(QWidget):
    """The aquarium widget (see the module docstring)."""

    fishSelected = Signal(int)  # -1 = selection cleared
    foodDropped = Signal(float, float, float)
    feedRefused = Signal(str)  # a Feed click past the live-food limit: why
    glassTapped = Signal(float, float, float, float)
    statsChanged = Signal(str)
    playingChanged = Signal(bool)  # play()/pause() asked, by the toolbar or anyone else
    speedChanged = Signal(object)  # set_speed() asked: ×speed, or None (as fast as possible)

    def __init__(self, source: AquariumSource, parent: Any = None, threaded: bool = False) -> None:
        """``threaded``: run the simulation on a worker thread (:class:`.sim_loop.SimLoop`)."""
        super().__init__(parent)
        self.setMinimumSize(320, 200)
        self.setFocusPolicy(Qt.FocusPolicy.StrongFocus)
        self.gl_window = GLWindow(self)
        self.gl_window.setFormat(gl_format())
        self.container = QWidget.createWindowContainer(self.gl_window, self)
        self.container.setFocusPolicy(Qt.FocusPolicy.NoFocus)
        layout = QVBoxLayout(self)
        layout.setContentsMargins(0, 0, 0, 0)
        layout.addWidget(self.container)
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
        self.feed_kind = "flakes"  # what the Feed tool drops: flakes | pellets
        self.selected: int | None = None
        self.following = False
        self.overlays: set[str] = set()
        self.scope = "selected"
        self.scope_species: int | None = None
        self.show_fps = False
        self.builder = SceneBuilder()
        self.renderer: AquariumRenderer | None = None
        self.frame_times: list[float] = []  # when the last frames were presented (swapped)
        self.paints = 0  # frames drawn (tests count them)
        self.presented = 0  # frames swapped onto the screen (the fps readout counts these)
        self.gl_window.frameSwapped.connect(self._on_swapped)
        self.last_split = (0.0, 0.0, 0.0)  # sim, geometry, GL seconds of the last frame
        self._press: QPointF | None = None
        self._last_mouse: QPointF | None = None
        self._dragged = False
        self._labels: list[tuple[float, float, str]] = []
        self.label_sprites = LabelSprites()
        self.timer = QTimer(self)
        self.timer.setInterval(FRAME_MS)
        self.timer.timeout.connect(self._on_timer)
        self._shown: tuple[int, float] | None = None  # serial and alpha on the screen
        self._drawn: tuple[int, float] | None = None  # ... of the last frame drawn (or grabbed)

    def update(self, *args: Any) -> None:
        """Schedule a repaint of the GL window (the widget itself shows only grabs)."""
        self.gl_window.update()

    def _on_timer(self) -> None:
        """Repaint unless the last frame already shows the newest state, fully blended
        (the simulation thread published nothing since) and the camera follows no fish."""
        shown = self._shown
        if (
            (self.threaded or not self.loop.playing)
            and shown is not None
            and shown[1] >= 1.0
            and shown[0] == self.loop.serial
            and not self.following
        ):
            return
        self.gl_window.update()

    # -- controls -------------------------------------------------------------------
    @property
    def playing(self) -> bool:
        return self.loop.playing

    def play(self) -> None:
        self.loop.set_playing(True)
        self.timer.start()
        self.playingChanged.emit(True)

    def pause(self) -> None:
        self.loop.set_playing(False)
        self.playingChanged.emit(False)

    def set_speed(self, speed: float | None) -> None:
        """×``speed`` real time; ``None``: as fast as possible. The toolbar follows
        (``speedChanged``), whoever asked (the demo tour sets ×1)."""
        self.loop.set_speed(speed)
        self.speedChanged.emit(speed)

    def step_once(self) -> None:
        """Advance exactly one simulation step (while paused, for stepping through)."""
        self.loop.step_once()
        self.update()

    def skip_ahead(self, seconds: float) -> None:
        """Run ``seconds`` of simulated time headless-fast, then resume drawing."""
        self.loop.skip_ahead(seconds)

    def set_time_of_day(self, hour: float) -> None:
        self.loop.set_time_of_day(hour)
        self.update()

    def run_on_source(self, call: Callable[[], object]) -> None:
        """Run ``call`` on the source between two steps (on the simulation's thread)."""
        self.loop.request(call)

    def _sync_selection(self) -> None:
        self.loop.selection = self.selection() if self.overlays else None
        self.loop.selected = self.selected
        self.loop.republish()  # the newest state again, with the new overlays

    def set_tool(self, tool: str) -> None:
        if tool not in TOOLS:
            raise ValueError(f"unknown tool {tool!r}")
        self.tool = tool

    def set_overlay(self, name: str, on: bool) -> None:
        (self.overlays.add if on else self.overlays.discard)(name)
        self._sync_selection()
        self.update()

    def set_scope(self, scope: str, species: int | None = None) -> None:
        self.scope, self.scope_species = scope, species
        self._sync_selection()
        self.update()

    def set_preset(self, name: str) -> None:
        """Frame the tank from a preset; it re-fits on resize until the user moves the camera."""
        self.following = False
        self.preset_name = name
        self.camera = preset(
            name, self.source.tank_size, aspect=self.width() / max(self.height(), 1)
        )
        self.update()

    def resizeGL(self, width: int, height: int) -> None:
        if self.preset_name is not None and not self.following:
            self.camera = preset(
                self.preset_name, self.source.tank_size, aspect=width / max(height, 1)
            )

    def follow(self, on: bool = True) -> None:
        self.following = on and self.selected is not None
        self.update()

    def select(self, index: int | None) -> None:
        self.selected = index
        if index is None:
            self.following = False
        self._sync_selection()
        self.fishSelected.emit(-1 if index is None else int(index))
        self.update()

    def selection(self) -> OverlaySelection:
        return OverlaySelection(frozenset(self.overlays), self.scope, self.scope_species)

    # -- GL --------------------------------------------------------------------------
    def initializeGL(self) -> None:
        from btstudio.ui.gl.renderer import AquariumRenderer

        # the backdrop gradient is one more full-screen pass: skip it on software GL
        software = is_software_gl()
        self.renderer = AquariumRenderer(gradient=not software, line_width=1.0 if software else 1.6)
        # the static scenery from an offscreen copy (ui.gl.static_cache); it is blitted,
        # so not into a multisampled window; BTSTUDIO_STATIC_CACHE=0 draws it every frame
        cache = os.environ.get("BTSTUDIO_STATIC_CACHE", "1") != "0"
        self.renderer.cache_static = cache and self.gl_window.format().samples() <= 0
        self._sync_selection()
        if self.threaded and not self.loop.running:
            self.loop.start()
        self.timer.start()

    def paintGL(self) -> None:
        """Draw a frame into the GL window's back buffer (the window swaps it)."""
        if self.renderer is None:
            return
        # many small products: one BLAS thread is faster (render.blas); no step starts
        # while this frame is drawn (sim_loop: sharing the GIL)
        with blas_threads(1):
            with self.loop.gui_frame():
                drawn = self._paint(int(self.gl_window.defaultFramebufferObject()), False)
            self._shown = self._drawn if drawn else None
            # the copy into the window waits for the rasteriser (no GIL): let steps run
            self.renderer.finish()
            if drawn and (self._labels or self.show_fps):
                painter = QPainter(self.gl_window)
                self._paint_text(painter)
                painter.end()
        interval = SATURATED_FRAME_MS if self.loop.saturated else FRAME_MS
        if self.timer.interval() != interval:
            self.timer.setInterval(interval)

    def grabFramebuffer(self) -> QImage:
        """Render the current state now and return the frame, labels included (tests, grabs)."""
        window = self.gl_window
        if self.renderer is None or not window.isValid():
            return QImage()
        window.makeCurrent()
        try:
            with blas_threads(1):
                self._paint(int(window.defaultFramebufferObject()))
            image = window.grabFramebuffer().convertToFormat(QImage.Format.Format_RGB32)
        finally:
            window.doneCurrent()
        if self._labels or self.show_fps:
            painter = QPainter(image)
            self._paint_text(painter)
            painter.end()
        return image

    def paintEvent(self, event: QPaintEvent) -> None:
        """On screen the GL window covers the widget; a grab of the widget (or of the
        studio window) paints the rendered frame here."""
        painter = QPainter(self)
        image = self.grabFramebuffer()
        if image.isNull():
            painter.fillRect(self.rect(), QColor(10, 22, 34))
        else:
            painter.drawImage(self.rect(), image)
        painter.end()

    def _paint_text(self, painter: QPainter) -> None:
        if self._labels:
            self.label_sprites.paint(painter, self._labels, painter.device().devicePixelRatioF())
        if self.show_fps:
            painter.setPen(QColor(230, 240, 245))
            painter.drawText(10, 18, self.stats_text())

    def _paint(self, framebuffer: int, present: bool = True) -> bool:
        """Draw the newest state into ``framebuffer``; ``present=False``: the renderer's
        last copy is left to its ``finish`` (see :meth:`paintGL`)."""
        assert self.renderer is not None
        t0 = time.perf_counter()
        if not self.threaded:
            self.loop.iterate()
        t1 = time.perf_counter()
        before, newest = self.loop.latest()
        if newest is None:
            return False
        alpha = blend_alpha(before, newest, self.loop.clock())
        frame = interpolate(before.frame if before is not None else None, newest.frame, alpha)
        self._frame = frame
        if self.following and self.selected is not None:
            self.camera = follow_camera(
                frame.fish.joints_of(self.selected), self.camera, 0.2, self.source.tank_size
            )
        self._drawn = (newest.serial, alpha)
        key = newest.serial if alpha >= 1.0 else -1
        if key >= 0 and key == self._geo_serial and self._geo is not None:
            geo = self._geo  # no new state to draw: redraw (the camera may have moved)
        else:
            selection = self.selection() if self.overlays else None
            built = newest.overlays if newest.selection == selection else None
            geo = self.builder.build(frame, selection, built)
            self._geo, self._geo_serial = geo, key
        t2 = time.perf_counter()
        ratio = self.devicePixelRatioF()
        w, h = int(self.width() * ratio), int(self.height() * ratio)
        # flat out, the simulation needs every moment: no cache copies to wait for
        direct = self.threaded and self.loop.saturated
        self.renderer.render(geo, self.camera, w, h, framebuffer, present, direct)
        t3 = time.perf_counter()
        self.last_split = (t1 - t0, t2 - t1, t3 - t2)
        self.paints += 1
        self._labels = project_labels(geo.labels, self.camera, self.width(), self.height())
        return True

    def _on_swapped(self) -> None:
        self.presented += 1
        self.frame_times = (self.frame_times + [time.perf_counter()])[-60:]

    def fps(self) -> float:
        """Frames presented per second over the last (up to) 60 swaps; 0 after a second
        without one."""
        if len(self.frame_times) < 2 or time.perf_counter() - self.frame_times[-1] > 1.0:
            return 0.0  # none, or none for a second (nothing new to draw)
        span = self.frame_times[-1] - self.frame_times[0]
        return (len(self.frame_times) - 1) / span if span > 0 else 0.0

    def readout(self) -> str:
        """The measured speed and frame rate: ``0.98× real time · 31 fps``."""
        return f"{self.loop.stats().text()} · {self.fps():.0f} fps"

    def stats_text(self) -> str:
        stats = self.loop.stats()
        _, geo, gl_ = (1000 * v for v in self.last_split)
        return (
            f"{self.fps():.0f} fps  {stats.text()}  step {stats.step_ms:.1f} ms  "
            f"geometry {geo:.1f} ms  GL {gl_:.1f} ms  t={self.sim_time():.1f}s"
        )

    def sim_time(self) -> float:
        """Simulated time of the newest completed state."""
        newest = self.loop.latest()[1]
        return newest.frame.time if newest is not None else 0.0

    # -- mouse ---------------------------------------------------------------------------
    def mousePressEvent(self, event: QMouseEvent) -> None:
        self._press = self._last_mouse = event.position()
        self._dragged = False

    def mouseMoveEvent(self, event: QMouseEvent) -> None:
        if self._last_mouse is None:
            return
        pos = event.position()
        dx, dy = pos.x() - self._last_mouse.x(), pos.y() - self._last_mouse.y()
        if self._press is not None and (
            abs(pos.x() - self._press.x()) + abs(pos.y() - self._press.y()) > CLICK_PIXELS
        ):
            self._dragged = True
        self._last_mouse = pos
        if not self._dragged:
            return
        buttons = event.buttons()
        if buttons & Qt.MouseButton.LeftButton:
            self.following = False
            self.preset_name = None
            self.camera.orbit(-0.4 * dx, 0.3 * dy)
        elif buttons & (Qt.MouseButton.RightButton | Qt.MouseButton.MiddleButton):
            self.following = False
            self.preset_name = None
            self.camera.pan(dx, dy, self.height())
        self.update()

    def mouseReleaseEvent(self, event: QMouseEvent) -> None:
        if event.button() == Qt.MouseButton.LeftButton and not self._dragged:
            self.click(event.position().x(), event.position().y(), event.modifiers())
        self._press = self._last_mouse = None

    def wheelEvent(self, event: QWheelEvent) -> None:
        steps = event.angleDelta().y() / 120.0
        self.camera.zoom(0.88**steps)
        self.preset_name = None
        self.update()

    # -- tools -----------------------------------------------------------------------------
    def click(self, x: float, y: float, modifiers=Qt.KeyboardModifier.NoModifier) -> object:
        """Apply the current tool at widget pixel (x, y); returns what it did (for tests)."""
        origin, direction = pixel_ray(self.camera, x, y, self.width(), self.height())
        if self.tool == "select":
            newest = self.loop.latest()[1]
            frame = self._frame if self._frame is not None else newest.frame if newest else None
            if frame is None:
                return None
            best: tuple[float, int] | None = None
            radii = self.source.fish_radii()
            for g in frame.fish.groups:
                hit = pick_fish(origin, direction, g.joints, radii[g.fish])
                if hit is not None:
                    centre = g.joints[hit].mean(axis=0)
                    dist = float(np.linalg.norm(centre - origin))
                    if best is None or dist < best[0]:
                        best = (dist, int(g.fish[hit]))
            self.select(None if best is None else best[1])
            return self.selected
        if self.tool == "feed":
            point = feed_point(origin, direction, self.source.tank_size)
            if point is not None:
                why = self.source.food_refusal(FEED_COUNT)
                if why is not None:  # the live-food limit: say so, drop nothing
                    self.feedRefused.emit(why)
                    return None
                food_at, kind = point, self.feed_kind
                self.run_on_source(lambda: self.source.drop_food(food_at, FEED_COUNT, kind))
                self.foodDropped.emit(*map(float, point))
            return point
        box = ray_tank(origin, direction, self.source.tank_size)
        if box is None:
            return None
        strength = 1.0
        if modifiers & Qt.KeyboardModifier.ShiftModifier:
            strength = 2.0
        elif modifiers & Qt.KeyboardModifier.ControlModifier:
            strength = 0.4
        knock, force = box.point, strength
        self.run_on_source(lambda: self.source.tap_glass(knock, force))
        self.glassTapped.emit(*map(float, box.point), strength)
        return box.point, strength

    def keyPressEvent(self, event) -> None:
        key = event.key()
        if key == Qt.Key.Key_Space:
            (self.pause if self.loop.playing else self.play)()
        elif key == Qt.Key.Key_F:
            self.follow(not self.following)
        elif key == Qt.Key.Key_Period:
            self.step_once()
        else:
            super().keyPressEvent(event)

    def closeEvent(self, event) -> None:
        self.timer.stop()
        self.stop_simulation()
        super().closeEvent(event)

    def stop_simulation(self) -> None:
        """Stop the simulation thread (if any); the view then shows the last frame."""
        self.loop.stop()
