"""Draws a :class:`SceneGeometry` with plain OpenGL 3.3 into the current framebuffer.

One draw call per batch: background, static scenery, plants, all fish, food, glass edges,
glass panes (translucent), overlays (always on top). Static batches (the plants' rest pose
included: they sway in their vertex shader) are uploaded only when their version changes;
fish vertices, food and overlays when the frame is a new one. Uniforms are set only when
their value changes (:class:`~btstudio.ui.gl.shaders.Program`), so a frame makes few GL
calls: each one hands the GIL to the simulation thread and waits to get it back.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL as gl

from btstudio.render.camera import Camera
from btstudio.render.lighting import Lighting
from btstudio.render.scene import SceneGeometry
from btstudio.render.scenery import shader_time
from btstudio.ui.gl.buffers import LineBuffer, MeshBuffer
from btstudio.ui.gl.shaders import (
    BACKGROUND_FRAGMENT,
    BACKGROUND_VERTEX,
    LINE_FRAGMENT,
    LINE_VERTEX,
    LIT_FRAGMENT,
    LIT_VERTEX,
    PLANT_VERTEX,
    Program,
)
from btstudio.ui.gl.static_cache import StaticCache


class AquariumRenderer:
    """GL resources of the aquarium; create and use it while its context is current."""

    def __init__(self, gradient: bool = True, line_width: float = 1.0) -> None:
        """``gradient``: draw the backdrop gradient (one extra full-screen pass);
        ``line_width``: > 1 looks nicer but is ~3× slower to draw on software OpenGL."""
        self.lit = Program(LIT_VERTEX, LIT_FRAGMENT)
        self.plant = Program(PLANT_VERTEX, LIT_FRAGMENT)
        self.lines = Program(LINE_VERTEX, LINE_FRAGMENT)
        self.background = Program(BACKGROUND_VERTEX, BACKGROUND_FRAGMENT)
        self.empty_vao = int(gl.glGenVertexArrays(1))
        self.static, self.plants, self.fish = MeshBuffer(), MeshBuffer(extra=1), MeshBuffer()
        self.food, self.glass = MeshBuffer(), MeshBuffer()
        self.edges, self.overlays = LineBuffer(), LineBuffer()
        self._static_version = -1
        self.gradient = gradient
        self._fish_version = -1
        self.cache_static = False  # True: the static scenery from a StaticCache (live view)
        self.static_cache = StaticCache()
        self._pending: int | None = None  # the framebuffer a cached frame waits for (finish)
        self._last_geo: SceneGeometry | None = None
        self.cull_fish = True  # False draws the fish's inner faces too (tests compare)
        self.line_width = 1.0
        if line_width != 1.0:
            clear_errors()
            gl.glLineWidth(line_width)
            if clear_errors():  # core profiles may refuse wide lines
                gl.glLineWidth(1.0)
            else:
                self.line_width = line_width

    def upload(self, geo: SceneGeometry) -> None:
        """Send this frame's changed data to the GPU (nothing when ``geo`` was drawn last)."""
        if geo is self._last_geo:  # the same frame again (e.g. only the camera moved)
            return
        self._last_geo = geo
        if geo.static_version != self._static_version:
            s = geo.static
            self.static.upload(s.positions, s.normals, s.colours, s.indices)
            g = geo.glass
            self.glass.upload(g.positions, g.normals, g.colours, g.indices)
            self.edges.upload(geo.edges.segments, geo.edges.colours)
            p = geo.plants
            self.plants.upload(p.positions, p.normals, p.colours, p.indices, (geo.plant_sway,))
            self._static_version = geo.static_version
        if geo.fish_version != self._fish_version:
            self.fish.upload(colours=geo.fish_colours, indices=geo.fish_indices)
            self._fish_version = geo.fish_version
        self.fish.upload(positions=geo.fish_positions, normals=geo.fish_normals)
        f = geo.food
        self.food.upload(f.positions, f.normals, f.colours, f.indices)
        self.overlays.upload(geo.overlays.segments, geo.overlays.colours)

    def render(
        self,
        geo: SceneGeometry,
        camera: Camera,
        width: int,
        height: int,
        framebuffer: int = 0,
        present: bool = True,
        direct: bool = False,
    ) -> None:
        """Upload and draw one frame into ``framebuffer`` (0 = default, or the widget's FBO).

        With :attr:`cache_static` the static scenery comes from a :class:`StaticCache` and
        the frame is drawn offscreen and copied into ``framebuffer`` (colour only); a
        multisampled target, or one the copy fails on, turns the cache off. That copy
        waits for the software rasteriser to finish the frame: ``present=False`` leaves it
        to :meth:`finish`, so the live view can let the simulation step meanwhile.
        ``direct`` draws this frame without the cache (the live view while the simulation
        runs flat out: no copies, whose waits would hold back its steps).
        """
        self.upload(geo)
        light = geo.lighting
        view_projection = camera.view_projection(width, height)
        if (
            self.cache_static
            and not direct
            and self._draw_cached(geo, camera, view_projection, width, height, framebuffer)
        ):
            self._frame_uniforms(self.lit, geo, camera, view_projection)
            self._frame_uniforms(self.plant, geo, camera, view_projection)
            self._draw_moving(light)
            self._draw_translucent(light, view_projection)
            self._pending = framebuffer
            if present:
                self.finish()
            return
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffer)
        gl.glViewport(0, 0, width, height)
        self._clear(geo)
        self._frame_uniforms(self.lit, geo, camera, view_projection)
        self._frame_uniforms(self.plant, geo, camera, view_projection)
        self._draw_moving(light)  # first: in front of most scenery (early depth test)
        self._draw_static(light)
        self._draw_translucent(light, view_projection)

    def _draw_cached(
        self,
        geo: SceneGeometry,
        camera: Camera,
        view_projection: np.ndarray,
        width: int,
        height: int,
        framebuffer: int,
    ) -> bool:
        """Start the frame in the cache's frame framebuffer as a copy of the scenery (drawn
        again if stale); False to draw this frame directly: ``framebuffer`` cannot take the
        copy (the cache is then off), or the cache does not pay now (``StaticCache.plan``)."""
        cache = self.static_cache
        if not cache.checked and not cache.match(framebuffer):
            self.cache_static = False
            cache.delete()
            return False
        key = self._view_key(geo, camera, view_projection)
        t = shader_time(geo.time)
        plan = cache.plan(key, geo.lighting, t, width, height)
        if plan == "direct":
            return False
        if plan == "redraw":
            cache.begin(key, geo.lighting, t, width, height)
            self._clear(geo)
            self._frame_uniforms(self.lit, geo, camera, view_projection)
            self._draw_static(geo.lighting)
        cache.start_frame()
        gl.glViewport(0, 0, width, height)
        return True

    def _view_key(
        self, geo: SceneGeometry, camera: Camera, view_projection: np.ndarray
    ) -> tuple[object, ...]:
        """What the cached scenery's pixels depend on besides the light and the time."""
        return (
            view_projection.tobytes(),
            camera.eye().tobytes(),
            float(camera.distance),
            geo.static_version,
            float(geo.water_y),
            self.gradient,
        )

    def finish(self) -> None:
        """Copy the cached path's frame (if one waits) into its framebuffer; the first
        time, check that the copy raised no GL error (else the cache is off from the next
        frame). Nothing to do after a direct frame."""
        framebuffer, self._pending = self._pending, None
        if framebuffer is None:
            return
        cache = self.static_cache
        if cache.checked:
            cache.present(framebuffer)
            return
        clear_errors()
        cache.present(framebuffer)
        if clear_errors():
            self.cache_static = False
            cache.delete()
        else:
            cache.checked = True

    def _clear(self, geo: SceneGeometry) -> None:
        """Clear to the backdrop (its gradient too) and set the opaque-pass state."""
        light = geo.lighting
        gl.glDisable(gl.GL_CULL_FACE)
        red, green, blue = (float(c) for c in light.background)
        gl.glClearColor(red, green, blue, 1.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT)
        if self.gradient:  # a full-screen pass: ~15 ms at 1280×720 on llvmpipe, so optional
            gl.glDisable(gl.GL_DEPTH_TEST)
            gl.glDepthMask(gl.GL_FALSE)
            self.background.use()
            self.background.set_vec3("u_top", light.background * 1.6)
            self.background.set_vec3("u_bottom", light.background * 0.45)
            gl.glBindVertexArray(self.empty_vao)
            gl.glDrawArrays(gl.GL_TRIANGLES, 0, 3)
            gl.glBindVertexArray(0)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LESS)
        gl.glDepthMask(gl.GL_TRUE)
        gl.glDisable(gl.GL_BLEND)

    def _draw_moving(self, light: Lighting) -> None:
        """The fish, the food and the swaying plants (opaque)."""
        gl.glDisable(gl.GL_CULL_FACE)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDepthFunc(gl.GL_LESS)
        gl.glDepthMask(gl.GL_TRUE)
        gl.glDisable(gl.GL_BLEND)
        self.lit.use()
        self.lit.set_float("u_caustics", light.caustics * 0.5)
        self.lit.set_float("u_specular", 0.45)
        self.lit.set_float("u_alpha", 1.0)
        # the fish batch is closed, its outside clockwise on screen (the body frame forward,
        # side, up is left-handed in the world): cull the inside, half the triangles
        if self.cull_fish:
            gl.glEnable(gl.GL_CULL_FACE)
        gl.glCullFace(gl.GL_BACK)
        gl.glFrontFace(gl.GL_CW)
        self.fish.draw()
        gl.glFrontFace(gl.GL_CCW)
        gl.glDisable(gl.GL_CULL_FACE)
        self.food.draw()
        if self.plants.count:  # plants before the scenery behind them (early depth test)
            self.plant.use()
            self.plant.set_float("u_caustics", light.caustics)
            self.plant.set_float("u_specular", 0.05)
            self.plant.set_float("u_alpha", 1.0)
            self.plants.draw()

    def _draw_static(self, light: Lighting) -> None:
        """Tank, sand, rocks and roots (opaque; what :class:`StaticCache` keeps)."""
        self.lit.use()
        self.lit.set_float("u_caustics", light.caustics)
        self.lit.set_float("u_specular", 0.05)
        self.lit.set_float("u_alpha", 1.0)
        self.static.draw()

    def _draw_translucent(self, light: Lighting, view_projection: np.ndarray) -> None:
        """Glass panes, glass edges and the overlays, over everything opaque."""
        self.lit.use()
        gl.glEnable(gl.GL_BLEND)
        # keep destination alpha at 1: the widget composites its framebuffer with alpha
        gl.glBlendFuncSeparate(gl.GL_SRC_ALPHA, gl.GL_ONE_MINUS_SRC_ALPHA, gl.GL_ZERO, gl.GL_ONE)
        gl.glDepthMask(gl.GL_FALSE)
        self.lit.set_float("u_caustics", 0.0)
        self.lit.set_float("u_specular", 0.6)
        self.lit.set_float("u_alpha", 0.10)
        self.glass.draw()

        self.lines.use()
        self.lines.set_matrix("u_view_projection", view_projection)
        gl.glLineWidth(self.line_width)
        self.edges.draw()
        gl.glDisable(gl.GL_DEPTH_TEST)
        self.overlays.draw()
        gl.glBindVertexArray(0)
        gl.glDepthMask(gl.GL_TRUE)
        gl.glEnable(gl.GL_DEPTH_TEST)
        gl.glDisable(gl.GL_BLEND)
        gl.glUseProgram(0)

    @staticmethod
    def _frame_uniforms(
        program: Program, geo: SceneGeometry, camera: Camera, view_projection: np.ndarray
    ) -> None:
        """The camera, light and time of this frame (calls GL only for what changed)."""
        light = geo.lighting
        program.use()
        program.set_matrix("u_view_projection", view_projection)
        program.set_vec3("u_eye", camera.eye())
        program.set_vec3("u_light_dir", light.direction)
        program.set_vec3("u_key", light.key)
        program.set_vec3("u_ambient", light.ambient)
        program.set_vec3("u_fog", light.fog)
        program.set_float("u_fog_density", light.fog_density)
        program.set_float("u_fog_start", max(camera.distance * 0.55, 0.0))
        program.set_float("u_water_y", geo.water_y)
        program.set_float("u_time", shader_time(geo.time))

    def delete(self) -> None:
        for item in (
            self.static,
            self.plants,
            self.fish,
            self.food,
            self.glass,
            self.edges,
            self.overlays,
        ):
            item.delete()
        self.static_cache.delete()
        for program in (self.lit, self.plant, self.lines, self.background):
            program.delete()
        gl.glDeleteVertexArrays(1, [self.empty_vao])


def clear_errors() -> list[int]:
    """Drain and return pending GL errors (for diagnostics in tests)."""
    errors = []
    while (err := gl.glGetError()) != gl.GL_NO_ERROR:
        errors.append(int(err))
    return errors


__all__ = ["AquariumRenderer", "clear_errors", "np"]
