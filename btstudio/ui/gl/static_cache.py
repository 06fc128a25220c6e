"""The static scenery (tank, sand, rocks, roots) drawn once into an offscreen framebuffer.

On software OpenGL a live frame spends about a third of its raster time clearing the
screen and drawing scenery that does not move. :class:`StaticCache` keeps that picture
(colour and depth); a frame starts as a copy of it in a second offscreen framebuffer of
the same formats (a ``glBlitFramebuffer`` that llvmpipe does as a memory copy; it also
replaces the clear), draws only what moves on top, and copies its colour into the target.
Why not copy straight into the window: its depth buffer's format is the window system's
(32-bit on Xvfb), and a depth copy between formats is a slow shader pass on llvmpipe
(measured ~6 ms at 1280×720, more than the scenery it saves); the colour copy matches the
window's format (RGB8 without alpha) and stays cheap.

When the scenery is drawn again: at once when the camera, the viewport size, the
scenery, the backdrop or the light changed; and when the caustics on the sand moved
visibly. Their phase turns at most ~1.9 rad per simulated second (``shaders.LIT_VERTEX``:
1.3 + 0.6 in the fastest term), so :data:`CAUSTIC_REFRESH_S` = 0.2 s keeps each jump below
~0.4 rad (typically ~0.26 rad, a small part of a caustic blob, on per-vertex caustics that
are coarse anyway) while a 30 fps view at speed 1 draws the scenery one frame in six; a
paused view (step debugging) never draws it again unless the camera moves.

When the cache does not pay: fast-forwarding (×16 moves the caustics 0.2 simulated
seconds in 12 ms) or an orbiting camera make most frames stale, and a redrawn cache costs
the scenery *and* two copies, each a wait for the rasteriser. :meth:`StaticCache.plan`
keeps a running share of the frames that found it stale (whether or not it was drawn);
above :data:`DIRECT_SHARE` the frames are drawn directly until the share falls again.
"""

from __future__ import annotations

import numpy as np
from OpenGL import GL as gl

from btstudio.render.lighting import Lighting
from btstudio.ui.gl.framebuffer import Framebuffer

CAUSTIC_REFRESH_S = 0.2  # simulated seconds between redraws for the moving caustics
LIGHT_TOLERANCE = 1.0 / 1024  # light colour change below a quarter of an 8-bit step
DIRECT_SHARE = 0.5  # share of stale frames above which frames are drawn directly
SHARE_WEIGHT = 0.2  # weight of the newest frame in that running share


def _light_vector(light: Lighting) -> np.ndarray:
    """Every lighting value the scenery's pixels depend on, as one vector."""
    return np.concatenate(
        [
            light.direction,
            light.key,
            light.ambient,
            light.fog,
            light.background,
            [light.fog_density, light.caustics],
        ]
    ).astype(np.float64)


def _blit(source: int, target: int, width: int, height: int, mask: int) -> None:
    gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, source)
    gl.glBindFramebuffer(gl.GL_DRAW_FRAMEBUFFER, target)
    gl.glBlitFramebuffer(0, 0, width, height, 0, 0, width, height, mask, gl.GL_NEAREST)


class StaticCache:
    """The static scenery's picture, the frame drawn on a copy of it, and what it shows."""

    def __init__(self) -> None:
        self.scenery: Framebuffer | None = None
        self.frame: Framebuffer | None = None
        self.colour_format = int(gl.GL_RGBA8)  # the target's, so the last copy is cheap
        self._key: tuple[object, ...] | None = None
        self._light: np.ndarray | None = None
        self._time = 0.0
        self.redraws = 0  # how often the scenery was drawn (tests, benchmarks)
        self.checked = False  # whether the target was looked at and a first copy worked
        self.stale_share = 0.0  # running share of the frames that found the cache stale
        self.valid = False  # whether the scenery framebuffer shows the remembered view

    def plan(
        self, key: tuple[object, ...], light: Lighting, time: float, width: int, height: int
    ) -> str:
        """How to draw this frame: ``"keep"`` the cached scenery, ``"redraw"`` it first
        (then :meth:`begin`), or ``"direct"``, without the cache (module docstring)."""
        moved = self.stale(key, light, time, width, height)  # since the remembered view
        direct = self.stale_share > DIRECT_SHARE
        self.stale_share += SHARE_WEIGHT * (float(moved) - self.stale_share)
        if direct:
            if moved:  # remember the view as if drawn: the share goes on measuring
                self._key, self._light, self._time = key, _light_vector(light), time
                self.valid = False
            return "direct"
        return "redraw" if moved or not self.valid else "keep"

    def match(self, framebuffer: int) -> bool:
        """Take the colour format of ``framebuffer``; False when the frame cannot be
        copied into it: multisampled (a copy would lose the antialiasing) or unknown."""
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffer)
        if int(gl.glGetIntegerv(gl.GL_SAMPLE_BUFFERS)) > 0:
            return False
        attachment = gl.GL_BACK_LEFT if framebuffer == 0 else gl.GL_COLOR_ATTACHMENT0
        get = gl.glGetFramebufferAttachmentParameteriv
        try:
            red = int(get(gl.GL_FRAMEBUFFER, attachment, gl.GL_FRAMEBUFFER_ATTACHMENT_RED_SIZE))
            alpha = int(get(gl.GL_FRAMEBUFFER, attachment, gl.GL_FRAMEBUFFER_ATTACHMENT_ALPHA_SIZE))
        except gl.GLError:
            return False
        if red != 8:
            return False
        fmt = int(gl.GL_RGBA8 if alpha else gl.GL_RGB8)
        if fmt != self.colour_format:
            self.delete()
            self.colour_format = fmt
        return True

    def stale(
        self, key: tuple[object, ...], light: Lighting, time: float, width: int, height: int
    ) -> bool:
        """Whether the scenery must be drawn again for this frame (see the module docstring)."""
        fb = self.scenery
        if fb is None or (fb.width, fb.height) != (width, height):
            return True
        if key != self._key or self._light is None:
            return True
        if float(np.max(np.abs(_light_vector(light) - self._light))) > LIGHT_TOLERANCE:
            return True
        return not 0.0 <= time - self._time < CAUSTIC_REFRESH_S

    def begin(
        self, key: tuple[object, ...], light: Lighting, time: float, width: int, height: int
    ) -> None:
        """Bind the scenery framebuffer (made or resized as needed) to draw the scenery."""
        fb = self.scenery
        if fb is None or (fb.width, fb.height) != (width, height):
            self.delete()
            self.scenery = Framebuffer(width, height, 0, self.colour_format)
            self.frame = Framebuffer(width, height, 0, self.colour_format)
            self.checked = False
            fb = self.scenery
        fb.bind()
        self._key, self._light, self._time = key, _light_vector(light), time
        self.redraws += 1
        self.valid = True

    def start_frame(self) -> None:
        """Copy the scenery (colour and depth) into the frame framebuffer and bind it."""
        assert self.scenery is not None and self.frame is not None
        w, h = self.scenery.width, self.scenery.height
        _blit(
            self.scenery.fbo, self.frame.fbo, w, h, gl.GL_COLOR_BUFFER_BIT | gl.GL_DEPTH_BUFFER_BIT
        )
        self.frame.bind()

    def present(self, framebuffer: int) -> None:
        """Copy the finished frame's colour into ``framebuffer`` and leave that bound."""
        assert self.frame is not None
        _blit(
            self.frame.fbo, framebuffer, self.frame.width, self.frame.height, gl.GL_COLOR_BUFFER_BIT
        )
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, framebuffer)

    def delete(self) -> None:
        for fb in (self.scenery, self.frame):
            if fb is not None:
                fb.delete()
        self.scenery = self.frame = None
        self._key = None
        self.valid = False
        self.checked = False
