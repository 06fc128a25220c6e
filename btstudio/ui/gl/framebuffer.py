"""An offscreen framebuffer (optionally multisampled) and reading its pixels back."""

from __future__ import annotations

import numpy as np
from OpenGL import GL as gl


class Framebuffer:
    """Colour + depth renderbuffers; with ``samples`` > 1 a resolve target for read-back."""

    def __init__(
        self, width: int, height: int, samples: int = 4, colour_format: int | None = None
    ) -> None:
        """``colour_format``: the colour renderbuffer's internal format (RGBA8 by default)."""
        self.width, self.height, self.samples = width, height, samples
        self.colour_format = gl.GL_RGBA8 if colour_format is None else colour_format
        self.fbo, self._rbos = self._make(samples)
        self.resolve_fbo = None
        if samples > 1:
            self.resolve_fbo, rbos = self._make(0)
            self._rbos += rbos

    def _make(self, samples: int) -> tuple[int, list[int]]:
        fbo = int(gl.glGenFramebuffers(1))
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, fbo)
        rbos = [int(r) for r in gl.glGenRenderbuffers(2)]
        for rbo, fmt, attach in (
            (rbos[0], self.colour_format, gl.GL_COLOR_ATTACHMENT0),
            (rbos[1], gl.GL_DEPTH_COMPONENT24, gl.GL_DEPTH_ATTACHMENT),
        ):
            gl.glBindRenderbuffer(gl.GL_RENDERBUFFER, rbo)
            if samples > 1:
                gl.glRenderbufferStorageMultisample(
                    gl.GL_RENDERBUFFER, samples, fmt, self.width, self.height
                )
            else:
                gl.glRenderbufferStorage(gl.GL_RENDERBUFFER, fmt, self.width, self.height)
            gl.glFramebufferRenderbuffer(gl.GL_FRAMEBUFFER, attach, gl.GL_RENDERBUFFER, rbo)
        status = gl.glCheckFramebufferStatus(gl.GL_FRAMEBUFFER)
        if status != gl.GL_FRAMEBUFFER_COMPLETE:
            raise RuntimeError(f"incomplete framebuffer: 0x{int(status):x}")
        return fbo, rbos

    def bind(self) -> None:
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self.fbo)
        gl.glViewport(0, 0, self.width, self.height)

    def read_rgb(self) -> np.ndarray:
        """(height, width, 3) uint8 of the colour buffer, top row first."""
        source = self.fbo
        if self.resolve_fbo is not None:
            gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, self.fbo)
            gl.glBindFramebuffer(gl.GL_DRAW_FRAMEBUFFER, self.resolve_fbo)
            gl.glBlitFramebuffer(
                0,
                0,
                self.width,
                self.height,
                0,
                0,
                self.width,
                self.height,
                gl.GL_COLOR_BUFFER_BIT,
                gl.GL_NEAREST,
            )
            source = self.resolve_fbo
        gl.glBindFramebuffer(gl.GL_READ_FRAMEBUFFER, source)
        gl.glPixelStorei(gl.GL_PACK_ALIGNMENT, 1)
        data = gl.glReadPixels(0, 0, self.width, self.height, gl.GL_RGB, gl.GL_UNSIGNED_BYTE)
        image = np.frombuffer(data, np.uint8).reshape(self.height, self.width, 3)
        gl.glBindFramebuffer(gl.GL_FRAMEBUFFER, self.fbo)
        return image[::-1].copy()

    def delete(self) -> None:
        fbos = [self.fbo] + ([self.resolve_fbo] if self.resolve_fbo is not None else [])
        gl.glDeleteFramebuffers(len(fbos), fbos)
        gl.glDeleteRenderbuffers(len(self._rbos), self._rbos)
